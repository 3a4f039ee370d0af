// SPDX-License-Identifier: BSD-3-Clause
#include "itaoAtomicFile.h"

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace itao
{
namespace
{

std::string Reason(int error)
{
  return std::strerror(error);
}

/// The directory part of `path` ("." when it has none).
std::string DirectoryOf(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos)
  {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string BaseNameOf(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/**
 * Whether files can be created in `dir`; else `error` says why. With `probe`,
 * a file is created and removed there (permissions for root, read-only mounts
 * and ACLs are not all visible to access(2)).
 */
bool CheckDirectory(const std::string& dir, bool probe, std::string& error)
{
  struct stat st;
  if (stat(dir.c_str(), &st) != 0)
  {
    error = errno == ENOENT ? "no such directory " + dir : dir + ": " + Reason(errno);
    return false;
  }
  if (!S_ISDIR(st.st_mode))
  {
    error = dir + " is not a directory";
    return false;
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0)
  {
    error = "cannot create files in " + dir + " (" + Reason(errno) + ")";
    return false;
  }
  if (probe)
  {
    std::string name = dir + "/.itao-probe-XXXXXX";
    const int fd = mkostemp(&name[0], O_CLOEXEC);
    if (fd < 0)
    {
      error = "cannot create files in " + dir + " (" + Reason(errno) + ")";
      return false;
    }
    close(fd);
    unlink(name.c_str());
  }
  return true;
}

/**
 * Where `path` is written: `target` (symbolic links resolved), and whether it
 * is replaced by a rename (`replace`) or written in place (a device, a FIFO).
 */
bool ResolveOutput(
  const std::string& path, bool probe, std::string& target, bool& replace, std::string& error)
{
  const std::string prefix = "cannot write " + path + ": ";
  if (path.empty())
  {
    error = "cannot write an output with an empty name";
    return false;
  }
  struct stat st;
  if (lstat(path.c_str(), &st) != 0)
  {
    if (errno != ENOENT)
    {
      error = prefix + Reason(errno);
      return false;
    }
    target = path;
    replace = true;
    if (!CheckDirectory(DirectoryOf(path), probe, error))
    {
      error = prefix + error;
      return false;
    }
    return true;
  }
  target = path;
  if (S_ISLNK(st.st_mode))
  {
    char* resolved = realpath(path.c_str(), nullptr);
    if (!resolved)
    {
      error = prefix + "a symbolic link to a missing file";
      return false;
    }
    target = resolved;
    std::free(resolved);
    if (stat(target.c_str(), &st) != 0)
    {
      error = prefix + Reason(errno);
      return false;
    }
  }
  if (S_ISDIR(st.st_mode))
  {
    error = prefix + "it is a directory";
    return false;
  }
  if (S_ISSOCK(st.st_mode))
  {
    error = prefix + "it is a socket";
    return false;
  }
  // Read-only: the user may not write it, or nobody may (no write bit: also
  // for root, who access(2) lets write anything).
  if (access(target.c_str(), W_OK) != 0 || (st.st_mode & 0222) == 0)
  {
    error = prefix +
      (errno == EACCES || (st.st_mode & 0222) == 0 ? std::string("it is read-only (not replaced)")
                                                   : Reason(errno));
    return false;
  }
  replace = S_ISREG(st.st_mode);
  if (replace && !CheckDirectory(DirectoryOf(target), probe, error))
  {
    error = prefix + error;
    return false;
  }
  return true;
}

// The temporary files that a fatal signal removes (async-signal-safe table).
constexpr int MaxTemporaries = 16;
char TemporaryNames[MaxTemporaries][PATH_MAX];
volatile sig_atomic_t TemporaryUsed[MaxTemporaries];
const int CleanedSignals[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGXFSZ };

extern "C" void RemoveTemporariesAndDie(int sig)
{
  for (int i = 0; i < MaxTemporaries; ++i)
  {
    if (TemporaryUsed[i])
    {
      unlink(TemporaryNames[i]);
    }
  }
  signal(sig, SIG_DFL);
  raise(sig); // delivered when the handler returns: the process dies of `sig`
}

/// Installs the handler for the signals whose disposition is the default (an
/// ignored SIGXFSZ or a SIGINT ignored by nohup stays ignored).
void InstallHandlers()
{
  static bool installed = false;
  if (installed)
  {
    return;
  }
  installed = true;
  for (int sig : CleanedSignals)
  {
    struct sigaction old;
    if (sigaction(sig, nullptr, &old) == 0 && !(old.sa_flags & SA_SIGINFO) &&
      old.sa_handler == SIG_DFL)
    {
      struct sigaction sa;
      std::memset(&sa, 0, sizeof(sa));
      sa.sa_handler = RemoveTemporariesAndDie;
      sigemptyset(&sa.sa_mask);
      sigaction(sig, &sa, nullptr);
    }
  }
}

int RegisterTemporary(const std::string& name)
{
  if (name.size() >= PATH_MAX)
  {
    return -1;
  }
  for (int i = 0; i < MaxTemporaries; ++i)
  {
    if (!TemporaryUsed[i])
    {
      std::memcpy(TemporaryNames[i], name.c_str(), name.size() + 1);
      TemporaryUsed[i] = 1;
      return i;
    }
  }
  return -1; // more open outputs than slots: this one is not cleaned on a signal
}

void UnregisterTemporary(int& slot)
{
  if (slot >= 0)
  {
    TemporaryUsed[slot] = 0;
    slot = -1;
  }
}

/// `path` made absolute with its existing directory resolved.
std::string CanonicalPath(const std::string& path)
{
  const std::string dir = DirectoryOf(path);
  char* resolved = realpath(dir.c_str(), nullptr);
  std::string out;
  if (resolved)
  {
    out = resolved;
    std::free(resolved);
  }
  else if (!path.empty() && path[0] == '/')
  {
    out = dir;
  }
  else
  {
    char cwd[PATH_MAX];
    out = (getcwd(cwd, sizeof(cwd)) ? std::string(cwd) : std::string()) + "/" + dir;
  }
  return out + "/" + BaseNameOf(path);
}

} // namespace

bool CheckOutputPath(const std::string& path, std::string& error)
{
  std::string target;
  bool replace = false;
  return ResolveOutput(path, true, target, replace, error);
}

bool SameFile(const std::string& a, const std::string& b)
{
  struct stat sa, sb;
  const bool ea = stat(a.c_str(), &sa) == 0, eb = stat(b.c_str(), &sb) == 0;
  if (ea && eb)
  {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  if (ea != eb)
  {
    return false;
  }
  return CanonicalPath(a) == CanonicalPath(b);
}

std::string InputFileProblem(const std::string& path)
{
  struct stat st;
  if (lstat(path.c_str(), &st) != 0)
  {
    return errno == ENOENT || errno == ENOTDIR ? "no such file" : Reason(errno);
  }
  if (stat(path.c_str(), &st) != 0)
  {
    return errno == ENOENT ? "a symbolic link to a missing file" : Reason(errno);
  }
  if (S_ISDIR(st.st_mode))
  {
    return "it is a directory";
  }
  if (S_ISFIFO(st.st_mode))
  {
    return "it is a FIFO (named pipe), not a file";
  }
  if (!S_ISREG(st.st_mode))
  {
    return "it is not a regular file (a device or a socket)";
  }
  if (access(path.c_str(), R_OK) != 0)
  {
    return "it is not readable (" + Reason(errno) + ")";
  }
  return "";
}

AtomicFile::~AtomicFile()
{
  this->Discard();
}

bool AtomicFile::Fail(const char* what, std::string& error)
{
  const int saved = errno;
  error = "cannot write " + this->Path + ": " + what + (what[0] ? ": " : "") + Reason(saved);
  this->Discard();
  return false;
}

bool AtomicFile::Open(const std::string& path, std::string& error)
{
  this->Discard();
  this->Path = path;
  this->Finished = false;
  bool replace = false;
  if (!ResolveOutput(path, false, this->Target, replace, error))
  {
    return false;
  }
  if (!replace)
  {
    this->Descriptor = open(this->Target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    return this->Descriptor >= 0 || this->Fail("", error);
  }
  struct stat st;
  mode_t mode;
  if (stat(this->Target.c_str(), &st) == 0)
  {
    mode = st.st_mode & 07777;
  }
  else
  {
    const mode_t mask = umask(0);
    umask(mask);
    mode = 0666 & ~mask;
  }
  std::string base = BaseNameOf(this->Target).substr(0, 200);
  std::string name = DirectoryOf(this->Target) + "/." + base + ".itao-XXXXXX";
  InstallHandlers();
  std::string pattern = name;
  this->Descriptor = mkostemp(&pattern[0], O_CLOEXEC);
  if (this->Descriptor < 0)
  {
    return this->Fail("cannot create a temporary file beside it", error);
  }
  this->Temporary = pattern;
  this->Slot = RegisterTemporary(this->Temporary);
  if (fchmod(this->Descriptor, mode) != 0)
  {
    return this->Fail("", error);
  }
  return true;
}

bool AtomicFile::Write(const void* data, std::size_t n, std::string& error)
{
  if (this->Descriptor < 0)
  {
    error = "cannot write " + this->Path + ": not open";
    return false;
  }
  if (this->Buffer.size() + n > BufferSize)
  {
    if (!this->Flush(error))
    {
      return false;
    }
  }
  if (n < BufferSize)
  {
    this->Buffer.append(static_cast<const char*>(data), n);
    return true;
  }
  return this->WriteAll(static_cast<const char*>(data), n, error);
}

bool AtomicFile::Flush(std::string& error)
{
  if (!this->WriteAll(this->Buffer.data(), this->Buffer.size(), error))
  {
    return false;
  }
  this->Buffer.clear();
  return true;
}

bool AtomicFile::WriteAll(const char* p, std::size_t left, std::string& error)
{
  while (left > 0)
  {
    const ssize_t w = ::write(this->Descriptor, p, left);
    if (w < 0 && errno == EINTR)
    {
      continue;
    }
    if (w <= 0)
    {
      if (w == 0)
      {
        errno = ENOSPC;
      }
      return this->Fail("", error);
    }
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  return true;
}

bool AtomicFile::Finish(std::string& error)
{
  if (this->Descriptor < 0)
  {
    error = "cannot write " + this->Path + ": not open";
    return false;
  }
  if (!this->Flush(error))
  {
    return false;
  }
  // In place (a device, a FIFO) fsync may not apply: EINVAL/EROFS are not errors there.
  if (fsync(this->Descriptor) != 0 &&
    (!this->Temporary.empty() || (errno != EINVAL && errno != EROFS)))
  {
    return this->Fail("", error);
  }
  const int fd = this->Descriptor;
  this->Descriptor = -1;
  if (close(fd) != 0)
  {
    return this->Fail("", error);
  }
  this->Finished = true;
  return true;
}

bool AtomicFile::Publish(std::string& error)
{
  if (!this->Finished)
  {
    error = "cannot write " + this->Path + ": not finished";
    return false;
  }
  if (!this->Temporary.empty())
  {
    if (rename(this->Temporary.c_str(), this->Target.c_str()) != 0)
    {
      return this->Fail("", error);
    }
    // The new directory entry on disk too (best effort: some file systems refuse).
    const int dir = open(DirectoryOf(this->Target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0)
    {
      fsync(dir);
      close(dir);
    }
  }
  UnregisterTemporary(this->Slot);
  this->Temporary.clear();
  this->Finished = false;
  return true;
}

void AtomicFile::Discard()
{
  if (this->Descriptor >= 0)
  {
    close(this->Descriptor);
    this->Descriptor = -1;
  }
  if (!this->Temporary.empty())
  {
    unlink(this->Temporary.c_str());
    this->Temporary.clear();
  }
  UnregisterTemporary(this->Slot);
  this->Buffer.clear();
  this->Finished = false;
}

} // namespace itao
