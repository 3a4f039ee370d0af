// AtomicFile: an output is the old file or the complete new one,
// whatever happens during the write (a full disk, a file-size limit, a kill,
// a second writer); nothing the user had is ever removed.
#include "itaoAtomicFile.h"

#include "ITAOTestFiles.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace
{

using itaotest::Entries;
using itaotest::Put;
using itaotest::Slurp;

/// A fresh, empty directory for one test.
class AtomicFileTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/itao-atomic-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    this->Dir = pattern;
    this->Target = this->Dir + "/out.vtp";
  }
  void TearDown() override { std::system(("chmod -R u+w " + this->Dir + "; rm -rf " + this->Dir).c_str()); }
  std::string Dir, Target;
};

/// 3 MiB of a recognisable pattern: more than the write buffer.
std::string Big()
{
  std::string s(3 << 20, '\0');
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = static_cast<char>('a' + i % 23);
  return s;
}

/// Runs `body` in a child process and returns its wait status; `body` returns
/// the child's exit code.
template <typename F>
int InChild(F body)
{
  const pid_t pid = fork();
  if (pid == 0)
  {
    _exit(body());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

} // namespace

TEST_F(AtomicFileTest, WritesANewFileWithTheUsualMode)
{
  const mode_t mask = umask(022);
  itao::AtomicFile f;
  std::string error;
  ASSERT_TRUE(f.Open(this->Target, error)) << error;
  EXPECT_EQ(f.GetTemporaryPath().rfind(this->Dir + "/.out.vtp.itao-", 0), 0u) << f.GetTemporaryPath();
  EXPECT_FALSE(itao::InputFileProblem(this->Target).empty()) << "not there before Publish";
  const std::string big = Big();
  ASSERT_TRUE(f.Write("head", 4, error)) << error;
  ASSERT_TRUE(f.Write(big, error)) << error;
  ASSERT_TRUE(f.Write("tail", 4, error)) << error;
  ASSERT_TRUE(f.Finish(error)) << error;
  ASSERT_TRUE(f.Publish(error)) << error;
  umask(mask);
  EXPECT_EQ(Slurp(this->Target), "head" + big + "tail");
  struct stat st;
  ASSERT_EQ(stat(this->Target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0644u);
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

TEST_F(AtomicFileTest, ReplacesKeepingTheMode)
{
  Put(this->Target, "old");
  chmod(this->Target.c_str(), 0640);
  itao::AtomicFile f;
  std::string error;
  ASSERT_TRUE(f.Open(this->Target, error)) << error;
  ASSERT_TRUE(f.Write(std::string("new"), error));
  EXPECT_EQ(Slurp(this->Target), "old") << "the old file stays until Publish";
  ASSERT_TRUE(f.Finish(error)) << error;
  EXPECT_EQ(Slurp(this->Target), "old");
  ASSERT_TRUE(f.Publish(error)) << error;
  EXPECT_EQ(Slurp(this->Target), "new");
  struct stat st;
  ASSERT_EQ(stat(this->Target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(Entries(this->Dir).size(), 1u);
}

TEST_F(AtomicFileTest, AbandonedWriteLeavesTheOldFileAndNoTemporary)
{
  Put(this->Target, "old content\n");
  {
    itao::AtomicFile f;
    std::string error;
    ASSERT_TRUE(f.Open(this->Target, error)) << error;
    ASSERT_TRUE(f.Write(Big(), error));
    // Destroyed without Publish: a failure elsewhere.
  }
  EXPECT_EQ(Slurp(this->Target), "old content\n");
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

TEST_F(AtomicFileTest, SymbolicLinkIsFollowedAndKept)
{
  const std::string real = this->Dir + "/real.vtp", link = this->Dir + "/link.vtp";
  Put(real, "old");
  ASSERT_EQ(symlink("real.vtp", link.c_str()), 0);
  itao::AtomicFile f;
  std::string error;
  ASSERT_TRUE(f.Open(link, error)) << error;
  ASSERT_TRUE(f.Write(std::string("new"), error));
  ASSERT_TRUE(f.Finish(error) && f.Publish(error)) << error;
  struct stat st;
  ASSERT_EQ(lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(Slurp(real), "new");
}

// /dev/full through a symbolic link: the write (or the flush) fails with the
// reason, and the link is still there.
TEST_F(AtomicFileTest, DiskFullIsAnErrorAndTheLinkStays)
{
  const std::string link = this->Dir + "/full.ply";
  ASSERT_EQ(symlink("/dev/full", link.c_str()), 0);
  std::string error;
  EXPECT_TRUE(itao::CheckOutputPath(link, error)) << error;
  for (const std::size_t n : { std::size_t(10), std::size_t(3) << 20 })
  {
    itao::AtomicFile f;
    ASSERT_TRUE(f.Open(link, error)) << error;
    EXPECT_TRUE(f.GetTemporaryPath().empty()) << "a device is written in place";
    const bool ok = f.Write(std::string(n, 'x'), error) && f.Finish(error);
    EXPECT_FALSE(ok) << n;
    EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
    EXPECT_NE(error.find(link), std::string::npos) << error;
  }
  struct stat st;
  ASSERT_EQ(lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

// RLIMIT_FSIZE in a child, SIGXFSZ ignored: write(2) fails with EFBIG, the
// error says so and the old file is intact, with no temporary left.
TEST_F(AtomicFileTest, FileSizeLimitIsAnErrorAndTheOldFileStays)
{
  Put(this->Target, "old");
  const std::string target = this->Target;
  const int status = InChild([&] {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit lim = { 65536, 65536 };
    setrlimit(RLIMIT_FSIZE, &lim);
    itao::AtomicFile f;
    std::string error;
    if (!f.Open(target, error))
      return 10;
    const bool ok = f.Write(Big(), error) && f.Finish(error) && f.Publish(error);
    return ok ? 11 : error.find("File too large") != std::string::npos ? 0 : 12;
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Slurp(this->Target), "old");
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

// SIGXFSZ at its default kills the writer in the middle of write(2): the old
// file is intact, and the handler removed the temporary before dying.
TEST_F(AtomicFileTest, KilledByTheFileSizeLimitLeavesTheOldFile)
{
  Put(this->Target, "old");
  const std::string target = this->Target;
  const int status = InChild([&] {
    const rlimit core = { 0, 0 };
    setrlimit(RLIMIT_CORE, &core);
    const rlimit lim = { 65536, 65536 };
    setrlimit(RLIMIT_FSIZE, &lim);
    itao::AtomicFile f;
    std::string error;
    if (!f.Open(target, error))
      return 10;
    f.Write(Big(), error);
    return 11;
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_EQ(Slurp(this->Target), "old");
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

// A writer killed half-way (SIGTERM: the temporary is removed; SIGKILL: it
// stays, hidden) leaves the old file; one killed after Publish leaves the new.
TEST_F(AtomicFileTest, KillDuringTheWriteLeavesTheOldFile)
{
  for (const int sig : { SIGTERM, SIGKILL })
  {
    Put(this->Target, "old");
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const std::string target = this->Target;
    const pid_t pid = fork();
    if (pid == 0)
    {
      itao::AtomicFile f;
      std::string error;
      if (!f.Open(target, error) || !f.Write(Big(), error))
        _exit(10);
      if (write(ready[1], "w", 1) != 1)
        _exit(11);
      for (;;)
        pause();
    }
    char c = 0;
    ASSERT_EQ(read(ready[0], &c, 1), 1);
    close(ready[0]);
    close(ready[1]);
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(Slurp(this->Target), "old") << sig;
    const auto names = Entries(this->Dir);
    if (sig == SIGTERM)
    {
      EXPECT_EQ(names, std::vector<std::string>{ "out.vtp" });
    }
    else
    {
      ASSERT_EQ(names.size(), 2u);
      for (const auto& n : names)
        if (n != "out.vtp")
        {
          EXPECT_EQ(n.rfind(".out.vtp.itao-", 0), 0u) << n;
          std::remove((this->Dir + "/" + n).c_str());
        }
    }
  }

  // Killed right after Publish: the complete new file.
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const std::string target = this->Target;
  const pid_t pid = fork();
  if (pid == 0)
  {
    itao::AtomicFile f;
    std::string error;
    if (!f.Open(target, error) || !f.Write(Big(), error) || !f.Finish(error) || !f.Publish(error))
      _exit(10);
    if (write(ready[1], "w", 1) != 1)
      _exit(11);
    for (;;)
      pause();
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  close(ready[0]);
  close(ready[1]);
  EXPECT_EQ(Slurp(this->Target), Big());
}

// Two writers of the same output: the last to publish wins, complete; the
// other's content is not mixed in.
TEST_F(AtomicFileTest, TwoWritersGiveOneCompleteFile)
{
  itao::AtomicFile a, b;
  std::string error;
  ASSERT_TRUE(a.Open(this->Target, error) && b.Open(this->Target, error)) << error;
  EXPECT_NE(a.GetTemporaryPath(), b.GetTemporaryPath());
  const std::string big = Big();
  ASSERT_TRUE(a.Write("A", 1, error) && b.Write("B", 1, error));
  ASSERT_TRUE(a.Write(big, error) && b.Write(big, error));
  ASSERT_TRUE(b.Finish(error) && b.Publish(error)) << error;
  EXPECT_EQ(Slurp(this->Target), "B" + big);
  ASSERT_TRUE(a.Finish(error) && a.Publish(error)) << error;
  EXPECT_EQ(Slurp(this->Target), "A" + big);
  EXPECT_EQ(Entries(this->Dir).size(), 1u);
}

// What is refused before anything is written, and left exactly as it was.
TEST_F(AtomicFileTest, RefusedPlacesAreLeftAlone)
{
  std::string error;
  // A read-only output (no write bit: refused also for root).
  Put(this->Target, "precious");
  chmod(this->Target.c_str(), 0444);
  EXPECT_FALSE(itao::CheckOutputPath(this->Target, error));
  EXPECT_NE(error.find("read-only"), std::string::npos) << error;
  {
    itao::AtomicFile f;
    EXPECT_FALSE(f.Open(this->Target, error));
  }
  EXPECT_EQ(Slurp(this->Target), "precious");

  // A directory named like the output.
  const std::string dir = this->Dir + "/dir.vtp";
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  EXPECT_FALSE(itao::CheckOutputPath(dir, error));
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
  struct stat st;
  EXPECT_EQ(stat(dir.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));

  // A missing directory; a place where no file can be created (/proc, for
  // root as for anyone); a dangling link.
  EXPECT_FALSE(itao::CheckOutputPath(this->Dir + "/missing/out.vtp", error));
  EXPECT_NE(error.find("no such directory " + this->Dir + "/missing"), std::string::npos) << error;
  EXPECT_FALSE(itao::CheckOutputPath("/proc/out.vtp", error));
  EXPECT_NE(error.find("cannot create files in /proc"), std::string::npos) << error;
  const std::string dangling = this->Dir + "/dangling.vtp";
  ASSERT_EQ(symlink("nowhere/x.vtp", dangling.c_str()), 0);
  EXPECT_FALSE(itao::CheckOutputPath(dangling, error));
  EXPECT_NE(error.find("symbolic link to a missing file"), std::string::npos) << error;

  // The probe leaves nothing behind.
  EXPECT_TRUE(itao::CheckOutputPath(this->Dir + "/new.vtp", error)) << error;
  EXPECT_EQ(Entries(this->Dir).size(), 3u); // out.vtp, dir.vtp, dangling.vtp
}

TEST_F(AtomicFileTest, SameFileSeesThroughSpellingsAndLinks)
{
  const std::string a = this->Dir + "/a.vtp";
  Put(a, "x");
  EXPECT_TRUE(itao::SameFile(a, this->Dir + "/./a.vtp"));
  EXPECT_TRUE(itao::SameFile(a, this->Dir + "/../" + this->Dir.substr(5) + "/a.vtp"));
  ASSERT_EQ(symlink("a.vtp", (this->Dir + "/s.vtp").c_str()), 0);
  ASSERT_EQ(link(a.c_str(), (this->Dir + "/h.vtp").c_str()), 0);
  EXPECT_TRUE(itao::SameFile(a, this->Dir + "/s.vtp"));
  EXPECT_TRUE(itao::SameFile(a, this->Dir + "/h.vtp"));
  EXPECT_FALSE(itao::SameFile(a, this->Dir + "/b.vtp"));
  // Neither exists yet.
  EXPECT_TRUE(itao::SameFile(this->Dir + "/n.vtp", this->Dir + "//n.vtp"));
  EXPECT_FALSE(itao::SameFile(this->Dir + "/n.vtp", this->Dir + "/n.png"));
  char cwd[4096];
  ASSERT_NE(getcwd(cwd, sizeof(cwd)), nullptr);
  ASSERT_EQ(chdir(this->Dir.c_str()), 0);
  EXPECT_TRUE(itao::SameFile("n.vtp", this->Dir + "/n.vtp"));
  EXPECT_TRUE(itao::SameFile("a.vtp", this->Dir + "/s.vtp"));
  ASSERT_EQ(chdir(cwd), 0);
}

TEST_F(AtomicFileTest, InputProblemsHaveTheirOwnMessages)
{
  const std::string file = this->Dir + "/in.obj", fifo = this->Dir + "/fifo.obj";
  Put(file, "v 0 0 0\n");
  EXPECT_EQ(itao::InputFileProblem(file), "");
  EXPECT_EQ(itao::InputFileProblem(this->Dir + "/none.obj"), "no such file");
  EXPECT_EQ(itao::InputFileProblem(this->Dir), "it is a directory");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(itao::InputFileProblem(fifo), "it is a FIFO (named pipe), not a file");
  EXPECT_EQ(itao::InputFileProblem("/dev/null"), "it is not a regular file (a device or a socket)");
  ASSERT_EQ(symlink("gone.obj", (this->Dir + "/l.obj").c_str()), 0);
  EXPECT_EQ(itao::InputFileProblem(this->Dir + "/l.obj"), "a symbolic link to a missing file");

  // Unreadable (mode 000): checked as an ordinary user (root reads anything).
  chmod(this->Dir.c_str(), 0755);
  chmod(file.c_str(), 0);
  const int status = InChild([&] {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0))
      return 10;
    return itao::InputFileProblem(file) == "it is not readable (Permission denied)" ? 0 : 11;
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}
