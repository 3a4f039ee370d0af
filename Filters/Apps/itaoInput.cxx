// SPDX-License-Identifier: BSD-3-Clause
#include "itaoInput.h"

#include "itaoCellArrays.h"
#include "itaoMessageTrap.h"
#include "itaoMeshReader.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataSetReader.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkSTLReader.h"
#include "vtkStructuredGrid.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLDataSetWriter.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLRectilinearGridReader.h"
#include "vtkXMLStructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLWriter.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <exception>
#include <fcntl.h>
#include <new>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace itao
{

const char* const InputExtensions = ".obj .ply .stl .vtp .vtu .vts .vtr .vti .vtk";

namespace
{

/// VTK's reader for the extension, or null.
vtkSmartPointer<vtkAlgorithm> MakeVTKReader(const std::string& ext, const std::string& file)
{
  auto make = [&file](auto reader) -> vtkSmartPointer<vtkAlgorithm> {
    reader->SetFileName(file.c_str());
    return reader;
  };
  if (ext == ".obj")
    return make(vtkSmartPointer<vtkOBJReader>::New());
  if (ext == ".ply")
    return make(vtkSmartPointer<vtkPLYReader>::New());
  if (ext == ".stl")
    return make(vtkSmartPointer<vtkSTLReader>::New());
  if (ext == ".vtp")
    return make(vtkSmartPointer<vtkXMLPolyDataReader>::New());
  if (ext == ".vtu")
    return make(vtkSmartPointer<vtkXMLUnstructuredGridReader>::New());
  if (ext == ".vts")
    return make(vtkSmartPointer<vtkXMLStructuredGridReader>::New());
  if (ext == ".vtr")
    return make(vtkSmartPointer<vtkXMLRectilinearGridReader>::New());
  if (ext == ".vti")
    return make(vtkSmartPointer<vtkXMLImageDataReader>::New());
  if (ext == ".vtk")
    return make(vtkSmartPointer<vtkDataSetReader>::New());
  return nullptr;
}

/// The XML extension VTK's writer gives the data set's type.
const char* XMLExtension(vtkDataSet* d)
{
  if (vtkPolyData::SafeDownCast(d))
    return ".vtp";
  if (vtkUnstructuredGrid::SafeDownCast(d))
    return ".vtu";
  if (vtkStructuredGrid::SafeDownCast(d))
    return ".vts";
  if (vtkRectilinearGrid::SafeDownCast(d))
    return ".vtr";
  if (vtkImageData::SafeDownCast(d))
    return ".vti";
  return nullptr;
}

/// The polydata of one of ITAO's readers.
vtkSmartPointer<vtkPolyData> ToPolyData(MeshData& m)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  const vtkIdType np = static_cast<vtkIdType>(m.NumberOfPoints());
  // The precision of the format's VTK reader: double for OBJ, float for PLY and STL.
  vtkSmartPointer<vtkDataArray> xyz = m.DoublePoints
    ? vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkDoubleArray>::New())
    : vtkSmartPointer<vtkDataArray>(vtkSmartPointer<vtkFloatArray>::New());
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(np);
  for (vtkIdType k = 0; k < 3 * np; ++k)
  {
    xyz->SetComponent(k / 3, static_cast<int>(k % 3), m.Points[static_cast<std::size_t>(k)]);
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  pd->SetPoints(points);
  vtkNew<vtkTypeInt64Array> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(m.Offsets.size()));
  std::copy(m.Offsets.begin(), m.Offsets.end(), offsets->GetPointer(0));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(m.Connectivity.size()));
  std::copy(m.Connectivity.begin(), m.Connectivity.end(), connectivity->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  if (m.NumberOfPolygons() > 0)
  {
    pd->SetPolys(polys);
  }
  auto floats = [](const std::vector<float>& v, int comps, const char* name) {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(comps);
    a->SetNumberOfTuples(static_cast<vtkIdType>(v.size() / comps));
    std::copy(v.begin(), v.end(), a->GetPointer(0));
    return a;
  };
  auto bytes = [](const std::vector<uint8_t>& v, int comps) {
    auto a = vtkSmartPointer<vtkUnsignedCharArray>::New();
    a->SetName(comps == 4 ? "RGBA" : "RGB");
    a->SetNumberOfComponents(comps);
    a->SetNumberOfTuples(static_cast<vtkIdType>(v.size() / comps));
    std::copy(v.begin(), v.end(), a->GetPointer(0));
    return a;
  };
  if (m.PointColorComponents)
  {
    pd->GetPointData()->SetScalars(bytes(m.PointColors, m.PointColorComponents));
  }
  if (!m.Normals.empty())
  {
    pd->GetPointData()->SetNormals(floats(m.Normals, 3, "Normals"));
  }
  if (!m.TCoords.empty())
  {
    pd->GetPointData()->SetTCoords(floats(m.TCoords, 2, "TCoords"));
  }
  if (m.CellColorComponents)
  {
    pd->GetCellData()->AddArray(bytes(m.CellColors, m.CellColorComponents));
  }
  if (!m.GroupIds.empty())
  {
    pd->GetCellData()->AddArray(floats(m.GroupIds, 1, "GroupIds"));
  }
  m = MeshData();
  return pd;
}

/// Tells the parent `status` (0 read, 1 error) and a line of text, then ends the child.
[[noreturn]] void ChildExit(int fd, int status, const std::string& text)
{
  const std::string line = std::to_string(status) + " " + text;
  ssize_t ignored = write(fd, line.data(), line.size());
  (void)ignored;
  _exit(status);
}

/// Sends the child's stdout and stderr to /dev/null: what the child has to
/// say goes through the pipe; whatever VTK or a sanitizer prints on its way
/// down is not the user's one line.
void SilenceOutput()
{
  const int devnull = open("/dev/null", O_WRONLY);
  if (devnull >= 0)
  {
    dup2(devnull, 1);
    dup2(devnull, 2);
    close(devnull);
  }
}

/// Limits the process's address space to what it is now plus `memoryLimit`
/// bytes (not under AddressSanitizer, whose shadow memory needs more).
void LimitAddressSpace(std::size_t memoryLimit)
{
#if !defined(__SANITIZE_ADDRESS__)
  long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r"))
  {
    if (std::fscanf(f, "%ld", &pages) != 1)
      pages = 0;
    std::fclose(f);
  }
  const rlim_t now = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGE_SIZE));
  struct rlimit lim;
  lim.rlim_cur = lim.rlim_max = now + memoryLimit;
  setrlimit(RLIMIT_AS, &lim);
#else
  (void)memoryLimit;
#endif
}

/// What the child runs: VTK's reader, the checks, the XML file in `dir`.
[[noreturn]] void ChildRead(const std::string& fileName, const std::string& ext,
  const std::string& dir, int fd, std::size_t memoryLimit, unsigned timeLimit)
{
  alarm(timeLimit);
  SilenceOutput();
  LimitAddressSpace(memoryLimit);
  try
  {
    vtkSmartPointer<vtkAlgorithm> reader = MakeVTKReader(ext, fileName);
    MessageTrap errors;
    errors.Watch(reader);
    reader->Update();
    if (!errors.GetFirstError().empty())
    {
      ChildExit(fd, 1, errors.GetFirstError());
    }
    vtkDataSet* data = vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
    const char* xml = data ? XMLExtension(data) : nullptr;
    if (!xml)
    {
      ChildExit(fd, 1, "holds no data set (not a mesh file)");
    }
    std::string why;
    if (!CheckCellArrays(data, why))
    {
      ChildExit(fd, 1, why);
    }
    vtkNew<vtkXMLDataSetWriter> writer;
    MessageTrap writeErrors;
    writeErrors.Watch(writer);
    writer->SetInputData(data);
    writer->SetFileName((dir + "/data" + xml).c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToNone();
    if (!writer->Write() || !writeErrors.GetFirstError().empty())
    {
      ChildExit(fd, 1, "cannot pass the data on through " + dir + " (" + writeErrors.GetFirstError() + ")");
    }
    ChildExit(fd, 0, xml);
  }
  catch (const std::bad_alloc&)
  {
    ChildExit(fd, 1, "VTK's reader needs more than the memory limit (raise it with ITAO_MEMORY_LIMIT_MB)");
  }
  catch (const std::exception& e)
  {
    ChildExit(fd, 1, std::string("VTK's reader failed: ") + e.what());
  }
  catch (...)
  {
    ChildExit(fd, 1, "VTK's reader failed with an exception");
  }
}

unsigned ReadTimeLimit()
{
  if (const char* env = std::getenv("ITAO_READ_TIME_LIMIT"))
  {
    char* end = nullptr;
    const double s = std::strtod(env, &end);
    if (end != env && *end == 0 && s >= 1 && s < 1e7)
    {
      return static_cast<unsigned>(s);
    }
  }
  return 300;
}

/// Removes the temporary directory and what the child left in it.
void RemoveDirectory(const std::string& dir)
{
  if (DIR* d = opendir(dir.c_str()))
  {
    while (dirent* e = readdir(d))
    {
      const std::string name = e->d_name;
      if (name != "." && name != "..")
      {
        unlink((dir + "/" + name).c_str());
      }
    }
    closedir(d);
  }
  rmdir(dir.c_str());
}

/// A new private directory in $TMPDIR (else /tmp); false and `error` on failure.
bool MakeTemporaryDirectory(std::string& dir, std::string& error)
{
  const char* tmp = std::getenv("TMPDIR");
  const std::string base = tmp && *tmp ? tmp : "/tmp";
  std::string pattern = base + "/itao-read-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back(0);
  if (!mkdtemp(buf.data()))
  {
    error = "cannot make a temporary directory in " + base + ": " + std::strerror(errno);
    return false;
  }
  dir = buf.data();
  return true;
}

/// What the child writes to `fd` until it closes it (the first 64 KiB or so).
std::string ReadMessage(int fd)
{
  std::string message;
  char chunk[4096];
  for (;;)
  {
    const ssize_t n = read(fd, chunk, sizeof(chunk));
    if (n > 0 && message.size() < 65536)
      message.append(chunk, n);
    else if (n == 0 || (n < 0 && errno != EINTR))
      break;
  }
  return message;
}

/// The child's exit status.
int WaitForChild(pid_t pid)
{
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
  {
  }
  return status;
}

/// Why the child failed, from its exit `status` and `message`; empty when it succeeded.
std::string ChildFailure(int status, const std::string& message, unsigned timeLimit)
{
  if (WIFSIGNALED(status))
  {
    const int sig = WTERMSIG(status);
    return sig == SIGALRM
      ? "VTK's reader ran past the time limit of " + std::to_string(timeLimit) +
        " s (raise it with ITAO_READ_TIME_LIMIT)"
      : std::string("VTK's reader crashed on this file (") + strsignal(sig) +
        "; a corrupt file, or one past the memory limit, ITAO_MEMORY_LIMIT_MB)";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || message.size() < 3 || message[0] != '0')
  {
    return message.size() > 2 ? message.substr(2) : "VTK's reader failed";
  }
  return std::string();
}

/// The data set the child wrote as `dir`/data`xml` (a VTK XML extension),
/// read back; `dir` is removed once the file is open, so that nothing is left
/// behind in $TMPDIR whatever happens to this process later.
vtkSmartPointer<vtkDataSet> ReadBack(
  const std::string& dir, const std::string& xml, std::string& error)
{
  const int fd = open((dir + "/data" + xml).c_str(), O_RDONLY);
  RemoveDirectory(dir);
  vtkSmartPointer<vtkAlgorithm> back =
    fd >= 0 ? MakeVTKReader(xml, "/proc/self/fd/" + std::to_string(fd)) : nullptr;
  MessageTrap errors;
  vtkSmartPointer<vtkDataSet> result;
  if (back)
  {
    errors.Watch(back);
    back->Update();
    result = vtkDataSet::SafeDownCast(back->GetOutputDataObject(0));
  }
  if (fd >= 0)
  {
    close(fd);
  }
  if (!back || !result || !errors.GetFirstError().empty())
  {
    error = "cannot read back what VTK's reader passed on (" + errors.GetFirstError() + ")";
    result = nullptr;
  }
  return result;
}

/// VTK's reader for `ext`, run in a child process; the data it passes back.
vtkSmartPointer<vtkDataSet> ReadInChild(
  const std::string& fileName, const std::string& ext, std::string& error)
{
  std::string dir;
  if (!MakeTemporaryDirectory(dir, error))
  {
    return nullptr;
  }
  int fds[2];
  if (pipe(fds) != 0)
  {
    RemoveDirectory(dir);
    error = std::string("cannot make a pipe: ") + std::strerror(errno);
    return nullptr;
  }
  const std::size_t memoryLimit = InputMemoryLimit();
  const unsigned timeLimit = ReadTimeLimit();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0)
  {
    close(fds[0]);
    close(fds[1]);
    RemoveDirectory(dir);
    error = std::string("cannot start the reading process: ") + std::strerror(errno);
    return nullptr;
  }
  if (pid == 0)
  {
    close(fds[0]);
    ChildRead(fileName, ext, dir, fds[1], memoryLimit, timeLimit);
  }
  close(fds[1]);
  const std::string message = ReadMessage(fds[0]);
  close(fds[0]);
  const int status = WaitForChild(pid);
  const std::string failure = ChildFailure(status, message, timeLimit);
  if (!failure.empty())
  {
    error = failure;
    RemoveDirectory(dir);
    return nullptr;
  }
  return ReadBack(dir, message.substr(2), error);
}

} // namespace

vtkSmartPointer<vtkPolyData> WithValidPolygonsOnly(vtkPolyData* mesh)
{
  const vtkIdType np = mesh->GetNumberOfPoints();
  auto valid = [np](vtkCellArray* cells, std::vector<char>& keep) {
    bool all = true;
    vtkSmartPointer<vtkCellArrayIterator> it;
    it.TakeReference(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n = 0;
      const vtkIdType* ids = nullptr;
      it->GetCurrentCell(n, ids);
      bool ok = true;
      for (vtkIdType k = 0; k < n && ok; ++k)
      {
        ok = ids[k] >= 0 && ids[k] < np;
      }
      keep.push_back(ok);
      all = all && ok;
    }
    return all;
  };
  std::vector<char> keepPolys, keepStrips;
  const bool allValid = valid(mesh->GetPolys(), keepPolys) & valid(mesh->GetStrips(), keepStrips);
  if (allValid && mesh->GetNumberOfVerts() + mesh->GetNumberOfLines() == 0)
  {
    return mesh;
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(mesh->GetPoints());
  out->GetPointData()->ShallowCopy(mesh->GetPointData());
  vtkCellData* in = mesh->GetCellData();
  vtkCellData* cd = out->GetCellData();
  cd->CopyAllocate(in);
  vtkIdType source = mesh->GetNumberOfVerts() + mesh->GetNumberOfLines(), kept = 0;
  vtkNew<vtkCellArray> polys, strips;
  for (int s = 0; s < 2; ++s)
  {
    vtkCellArray* cells = s ? mesh->GetStrips() : mesh->GetPolys();
    vtkCellArray* to = s ? strips.Get() : polys.Get();
    const std::vector<char>& keep = s ? keepStrips : keepPolys;
    vtkSmartPointer<vtkCellArrayIterator> it;
    it.TakeReference(cells->NewIterator());
    std::size_t k = 0;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++k, ++source)
    {
      if (keep[k])
      {
        vtkIdType n = 0;
        const vtkIdType* ids = nullptr;
        it->GetCurrentCell(n, ids);
        to->InsertNextCell(n, ids);
        cd->CopyData(in, source, kept++);
      }
    }
  }
  out->SetPolys(polys);
  out->SetStrips(strips);
  return out;
}

vtkSmartPointer<vtkDataSet> ReadInputFile(
  const std::string& fileName, const std::string& ext, std::string& error)
{
  const MeshFormat* format = nullptr;
  static const MeshFormat obj = MeshFormat::OBJ, ply = MeshFormat::PLY, stl = MeshFormat::STL;
  if (ext == ".obj")
    format = &obj;
  else if (ext == ".ply")
    format = &ply;
  else if (ext == ".stl")
    format = &stl;
  if (format)
  {
    MeshData mesh;
    const MeshReadStatus s = ReadMeshFile(*format, fileName, InputMemoryLimit(), mesh, error);
    if (s == MeshReadStatus::Failed)
    {
      return nullptr;
    }
    if (s == MeshReadStatus::Read)
    {
      try
      {
        return ToPolyData(mesh);
      }
      catch (const std::bad_alloc&)
      {
        error = "out of memory";
        return nullptr;
      }
    }
    error.clear(); // NotHandled: VTK's reader, below
  }
  if (!MakeVTKReader(ext, fileName))
  {
    error = "unknown input format '" + ext + "' (" + InputExtensions + ")";
    return nullptr;
  }
  return ReadInChild(fileName, ext, error);
}

} // namespace itao
