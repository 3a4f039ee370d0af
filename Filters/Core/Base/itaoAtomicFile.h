// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoAtomicFile.h
 * @brief Output files that are never lost or half-written: the new content goes
 *        to a temporary file beside the target, every write, the flush and the
 *        close are checked, and only a complete file is renamed into place.
 *
 * A kill at any moment leaves the target as it was or complete with the new
 * content (rename(2) within one directory is atomic); a failed write removes
 * only the temporary file, never the target. SIGINT, SIGTERM, SIGHUP, SIGQUIT
 * and SIGXFSZ (where their disposition is the default) remove the temporary
 * files before the process dies of the signal; after SIGKILL a hidden
 * temporary file `.NAME.itao-XXXXXX` may stay beside the target.
 *
 * Targets that are not regular files (a character device such as /dev/null or
 * /dev/full, a FIFO), reached directly or through a symbolic link, cannot be
 * replaced: they are written in place, with every write and the close checked.
 * A symbolic link to a regular file is followed: its target is replaced, the
 * link stays.
 *
 * VTK-free (POSIX); used by the itao program.
 */
#ifndef itaoAtomicFile_h
#define itaoAtomicFile_h

#include <cstddef>
#include <string>

namespace itao
{

/**
 * Checks, leaving nothing behind, that `path` can be written as an output: its
 * directory exists and a file can be created there (a probe file is created
 * and removed), it is not a directory, an existing file is writable (a
 * read-only output, one without any write permission bit even for root, is
 * refused, not replaced), a symbolic link leads to an existing file. Returns
 * false with a one-line `error` naming the path and the reason.
 */
bool CheckOutputPath(const std::string& path, std::string& error);

/**
 * True when `a` and `b` name the same file: the same inode when both exist
 * (hard and symbolic links included), else the same absolute path once the
 * existing directories are resolved.
 */
bool SameFile(const std::string& a, const std::string& b);

/**
 * Why `path` cannot be read as an input file ("" when it is a readable
 * regular file): no such file, a directory, a FIFO or other special file,
 * not readable (permissions), a dangling symbolic link.
 */
std::string InputFileProblem(const std::string& path);

/// One output file; see the file comment. Not copyable.
class AtomicFile
{
public:
  AtomicFile() = default;
  /// Discards the temporary file if it was not published.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /**
   * Checks `path` (CheckOutputPath) and creates the temporary file beside it
   * (mode: the existing target's, else 0666 minus the umask).
   */
  bool Open(const std::string& path, std::string& error);

  /// Appends `n` bytes (buffered); false with `error` (errno's text) on failure.
  bool Write(const void* data, std::size_t n, std::string& error);
  bool Write(const std::string& bytes, std::string& error)
  {
    return this->Write(bytes.data(), bytes.size(), error);
  }

  /// Flushes the buffer, fsyncs and closes the temporary file, all checked.
  bool Finish(std::string& error);

  /// Renames the finished temporary file onto the target (Finish first).
  bool Publish(std::string& error);

  /// Removes the temporary file (never the target); the file is closed.
  void Discard();

  /// The path as given to Open.
  const std::string& GetPath() const { return this->Path; }
  /// The temporary file ("" when writing in place or not open).
  const std::string& GetTemporaryPath() const { return this->Temporary; }

  /**
   * The size in bytes of the write buffer (1 MiB); writes larger than the
   * buffer go straight to the file.
   */
  static constexpr std::size_t BufferSize = 1 << 20;

private:
  bool Flush(std::string& error);
  bool WriteAll(const char* data, std::size_t n, std::string& error);
  bool Fail(const char* what, std::string& error);

  std::string Path;      // as given
  std::string Target;    // the file replaced (symbolic links resolved)
  std::string Temporary; // beside Target; empty when writing in place
  std::string Buffer;
  int Descriptor = -1;
  int Slot = -1; // in the signal handler's table of temporary files
  bool Finished = false;
};

} // namespace itao

#endif
