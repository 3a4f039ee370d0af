// Helpers shared by the tests that write and inspect files (VTK-free, so that
// the core tests can use them too).
#ifndef ITAOTestFiles_h
#define ITAOTestFiles_h

#include <algorithm>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace itaotest
{

/// The bytes of file `f` (empty when it cannot be read).
inline std::string Slurp(const std::string& f)
{
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `bytes` to file `f`, replacing it.
inline void Put(const std::string& f, const std::string& bytes)
{
  std::ofstream(f, std::ios::binary) << bytes;
}

/// The names in `dir` other than . and .., sorted.
inline std::vector<std::string> Entries(const std::string& dir)
{
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str()))
  {
    while (dirent* e = readdir(d))
    {
      const std::string n = e->d_name;
      if (n != "." && n != "..")
        names.push_back(n);
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

} // namespace itaotest

#endif
