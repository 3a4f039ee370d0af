// Issue 24, the itao program's side: outputs are never lost or half-written
// (disk full, a file-size limit, a kill, two writers, --png failing), nothing
// the user had is deleted, conflicting or unwritable outputs are refused
// before any work, numbers are parsed strictly, a run that computed nothing
// exits 1 with the reason.
#include "ITAOTestUtilities.h"

#include "vtkCellArray.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPolyDataReader.h"
#include "vtkPoints.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fcntl.h>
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

const std::string Fast = " --subdivision 1 --resolution 32 -q";

std::string Slurp(const std::string& f)
{
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const std::string& f, const std::string& bytes)
{
  std::ofstream(f, std::ios::binary) << bytes;
}

std::vector<std::string> Entries(const std::string& dir)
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

struct Limits
{
  rlim_t FileSize = RLIM_INFINITY;
  rlim_t AddressSpace = RLIM_INFINITY;
  bool IgnoreXFSZ = false;
};

/**
 * Runs itao with `args` (a shell command line) in a child process under
 * `limits`; returns the wait status (not just the exit code: a death by a
 * signal is an outcome here) and fills `err` with its stderr.
 */
int RunStatus(const std::string& args, std::string& err, const std::string& dir, Limits limits = {})
{
  const std::string errFile = dir + "/../stderr-" + std::to_string(getpid()) + ".txt";
  const pid_t pid = fork();
  if (pid == 0)
  {
    if (limits.IgnoreXFSZ)
      signal(SIGXFSZ, SIG_IGN);
    const rlimit core = { 0, 0 };
    setrlimit(RLIMIT_CORE, &core);
    const rlimit fsize = { limits.FileSize, limits.FileSize };
    setrlimit(RLIMIT_FSIZE, &fsize);
    const rlimit as = { limits.AddressSpace, limits.AddressSpace };
    setrlimit(RLIMIT_AS, &as);
    // OpenBLAS (loaded with OpenCV) spins at exit when its threads cannot
    // allocate under an address-space limit: one thread, none started.
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    const std::string cmd = std::string("exec ") + ITAO_EXECUTABLE + " " + args + " 2>" + errFile;
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  err = Slurp(errFile);
  std::remove(errFile.c_str());
  return status;
}

/// The exit code of a run that exited (-1 after a signal).
int RunExit(const std::string& args, std::string& err, const std::string& dir, Limits limits = {})
{
  const int status = RunStatus(args, err, dir, limits);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool OneLine(const std::string& err)
{
  return !err.empty() && err.find('\n') == err.size() - 1;
}

vtkSmartPointer<vtkPolyData> ReadVTP(const std::string& f)
{
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(f.c_str());
  r->Update();
  return r->GetOutput();
}

void WriteVTP(vtkPolyData* pd, const std::string& f)
{
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(pd);
  w->SetFileName(f.c_str());
  ASSERT_EQ(w->Write(), 1);
}

class CLIOutputs : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::system(("mkdir -p " + std::string(ITAO_TEST_OUTPUT_DIR)).c_str());
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    this->Dir = std::string(ITAO_TEST_OUTPUT_DIR) + "/outputs-" + name;
    std::system(("chmod -R u+w " + this->Dir + " 2>/dev/null; rm -rf " + this->Dir).c_str());
    ASSERT_EQ(mkdir(this->Dir.c_str(), 0755), 0);
    this->Cup = itaotest::DataFile("cup.obj");
    this->Old = "an old result the user wants to keep\n";
  }
  std::string Dir, Cup, Old;
  std::string P(const std::string& name) const { return this->Dir + "/" + name; }
  int Itao(const std::string& args, std::string& err, Limits limits = {})
  {
    return RunExit(args, err, this->Dir, limits);
  }
};

} // namespace

// Disk full through a link to /dev/full, for each output format and for the
// picture: exit 1 with the reason, the link still there, and (all or
// nothing) none of the other outputs written.
TEST_F(CLIOutputs, DiskFullIsAnErrorAndNothingIsWritten)
{
  for (const std::string full : { "full.ply", "full.vtp", "full.vtk", "full.png" })
  {
    const std::string link = P(full);
    ASSERT_EQ(symlink("/dev/full", link.c_str()), 0);
    const bool picture = full == "full.png";
    const std::string out = picture ? P("out.vtp") : link;
    std::string err;
    EXPECT_EQ(Itao(Cup + " -o " + out + " --viewpoints " + P("views.vtp") +
                    (picture ? " --png " + link : " --png " + P("pic.png")) + Fast,
                err),
      1)
      << full;
    EXPECT_TRUE(OneLine(err)) << err;
    EXPECT_NE(err.find("cannot write " + link + ": No space left on device"), std::string::npos)
      << err;
    struct stat st;
    ASSERT_EQ(lstat(link.c_str(), &st), 0);
    EXPECT_TRUE(S_ISLNK(st.st_mode));
    std::remove(link.c_str());
    EXPECT_TRUE(Entries(this->Dir).empty()) << full << ": " << Entries(this->Dir).size();
  }
}

// A file-size limit (RLIMIT_FSIZE) with SIGXFSZ ignored: write(2) fails with
// EFBIG, exit 1 with the reason; the old output is byte for byte intact and
// no temporary file stays. The VTK PLY reader double-freed on the truncated
// file the old writer left.
TEST_F(CLIOutputs, FileSizeLimitLeavesTheOldOutput)
{
  for (const std::string name : { "out.ply", "out.vtp", "out.vtk" })
  {
    Put(P(name), this->Old);
    Limits limits;
    limits.FileSize = 8192; // the cup's output is 150 kB and more
    limits.IgnoreXFSZ = true;
    std::string err;
    EXPECT_EQ(Itao(Cup + " -o " + P(name) + Fast, err, limits), 1) << name;
    EXPECT_TRUE(OneLine(err)) << err;
    EXPECT_NE(err.find("cannot write " + P(name) + ": File too large"), std::string::npos) << err;
    EXPECT_EQ(Slurp(P(name)), this->Old) << name;
    EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ name });
    std::remove(P(name).c_str());
  }
}

// A kill in the middle of the write: SIGXFSZ at its default disposition
// kills itao inside write(2) once the file passes the limit. The old output
// is intact, and the signal handler removed the temporary file.
TEST_F(CLIOutputs, KillDuringTheWriteLeavesTheOldOutput)
{
  Put(P("out.vtp"), this->Old);
  Limits limits;
  limits.FileSize = 8192;
  std::string err;
  const int status = RunStatus(Cup + " -o " + P("out.vtp") + Fast, err, this->Dir, limits);
  ASSERT_TRUE(WIFSIGNALED(status)) << status << " " << err;
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_EQ(Slurp(P("out.vtp")), this->Old);
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

// Two runs writing the same output at once: both succeed and the file is one
// complete, readable result (it was unreadable in 6 of 6 rounds before).
TEST_F(CLIOutputs, TwoWritersGiveOneCompleteFile)
{
  for (int round = 0; round < 3; ++round)
  {
    std::vector<pid_t> pids;
    for (int w = 0; w < 2; ++w)
    {
      const pid_t pid = fork();
      if (pid == 0)
      {
        const std::string cmd = std::string("exec ") + ITAO_EXECUTABLE + " " + Cup + " -o " +
          P("out.vtp") + " --png " + P("out.png") + " --png-size 64" + Fast;
        execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      pids.push_back(pid);
    }
    for (pid_t pid : pids)
    {
      int status = 0;
      waitpid(pid, &status, 0);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    }
    vtkSmartPointer<vtkPolyData> pd = ReadVTP(P("out.vtp"));
    EXPECT_EQ(pd->GetNumberOfCells(), 6144) << round;
    EXPECT_EQ(itaotest::CellArray(pd, "InformationAO").size(), 6144u);
    EXPECT_EQ(Entries(this->Dir), (std::vector<std::string>{ "out.png", "out.vtp" }));
  }
}

// Nothing the user had is deleted, and what cannot be written is refused
// before the computation: a read-only output (defect 3 deleted it), an input
// given as the output (deleted when read-only), a directory named like the
// output (removed), a missing directory, a place where no file can be made.
TEST_F(CLIOutputs, RefusedOutputsAreLeftAlone)
{
  std::string err;
  Put(P("ro.vtp"), this->Old);
  chmod(P("ro.vtp").c_str(), 0444);
  EXPECT_EQ(Itao(Cup + " -o " + P("ro.vtp") + Fast, err), 1);
  EXPECT_TRUE(OneLine(err)) << err;
  EXPECT_NE(err.find("ro.vtp: it is read-only (not replaced)"), std::string::npos) << err;
  EXPECT_EQ(Slurp(P("ro.vtp")), this->Old);

  // The input as the output, spelt differently, through a link; read-only or not.
  ASSERT_EQ(Itao(Cup + " -o " + P("in.vtp") + Fast, err), 0) << err;
  const std::string input = Slurp(P("in.vtp"));
  ASSERT_EQ(symlink("in.vtp", P("link.vtp").c_str()), 0);
  for (const std::string out : { P("in.vtp"), Dir + "/./in.vtp", P("link.vtp") })
  {
    for (const mode_t mode : { 0644, 0444 })
    {
      chmod(P("in.vtp").c_str(), mode);
      EXPECT_EQ(Itao(P("in.vtp") + " -o " + out + Fast, err), 2) << out;
      EXPECT_NE(err.find("-o " + out + " is the input file"), std::string::npos) << err;
      EXPECT_EQ(Slurp(P("in.vtp")), input);
    }
  }
  chmod(P("in.vtp").c_str(), 0644);

  ASSERT_EQ(mkdir(P("dir.vtp").c_str(), 0755), 0);
  EXPECT_EQ(Itao(Cup + " -o " + P("dir.vtp") + Fast, err), 1);
  EXPECT_NE(err.find("dir.vtp: it is a directory"), std::string::npos) << err;
  struct stat st;
  EXPECT_TRUE(stat(P("dir.vtp").c_str(), &st) == 0 && S_ISDIR(st.st_mode));

  EXPECT_EQ(Itao(Cup + " -o " + P("none/out.vtp") + Fast, err), 1);
  EXPECT_NE(err.find("no such directory " + P("none")), std::string::npos) << err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --png /proc/out.png" + Fast, err), 1);
  EXPECT_NE(err.find("cannot write /proc/out.png: cannot create files in /proc"), std::string::npos)
    << err;
  EXPECT_EQ(Entries(this->Dir),
    (std::vector<std::string>{ "dir.vtp", "in.vtp", "link.vtp", "ro.vtp" }));
}

// Outputs that name the same file (--viewpoints as -o; --png as -o through a
// hard link; the weights file as an output) are refused with exit 2 before
// any work, the file untouched.
TEST_F(CLIOutputs, OutputsThatCollideAreRefused)
{
  std::string err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --viewpoints " + Dir + "//out.vtp" + Fast, err), 2);
  EXPECT_TRUE(OneLine(err)) << err;
  EXPECT_NE(err.find("--viewpoints and -o name the same file"), std::string::npos) << err;
  EXPECT_TRUE(Entries(this->Dir).empty());

  Put(P("out.vtp"), this->Old);
  ASSERT_EQ(link(P("out.vtp").c_str(), P("out.png").c_str()), 0);
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --png " + P("out.png") + Fast, err), 2);
  EXPECT_NE(err.find("--png and -o name the same file"), std::string::npos) << err;
  EXPECT_EQ(Slurp(P("out.vtp")), this->Old);

  Put(P("w.vtp"), "1\n");
  EXPECT_EQ(Itao(Cup + " -o " + P("w.vtp") + " --weights " + P("w.vtp") + Fast, err), 2);
  EXPECT_NE(err.find("is the --weights file"), std::string::npos) << err;
  EXPECT_EQ(Slurp(P("w.vtp")), "1\n");
}

// --png failing after the computation (no such array to shade by; a picture
// whose place vanished is covered by DiskFull): exit 1 and no output at all,
// the old -o intact (it stayed, new, with exit 1 before).
TEST_F(CLIOutputs, FailingPictureWritesNothing)
{
  Put(P("out.vtp"), this->Old);
  std::string err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --viewpoints " + P("v.vtp") + " --png " +
                P("out.png") + " --png-array Nope" + Fast,
              err),
    1);
  EXPECT_TRUE(OneLine(err)) << err;
  EXPECT_NE(err.find("no point array 'Nope'"), std::string::npos) << err;
  EXPECT_EQ(Slurp(P("out.vtp")), this->Old);
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "out.vtp" });
}

// The outputs go through memory now (VTK writers to a string, the PLY
// encoder, cv::imencode): each format reads back as the same result, bit for
// bit (.vtk binary doubles; PLY's grey colour is the point AO).
TEST_F(CLIOutputs, EveryFormatReadsBack)
{
  std::string err;
  ASSERT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --viewpoints " + P("views.vtp") + Fast, err), 0)
    << err;
  ASSERT_EQ(Itao(Cup + " -o " + P("out.vtk") + Fast, err), 0) << err;
  ASSERT_EQ(Itao(Cup + " -o " + P("out.ply") + Fast, err), 0) << err;
  vtkSmartPointer<vtkPolyData> vtp = ReadVTP(P("out.vtp"));
  vtkNew<vtkPolyDataReader> legacy;
  legacy->SetFileName(P("out.vtk").c_str());
  legacy->Update();
  const auto a = itaotest::CellArray(vtp, "PMI");
  const auto b = itaotest::CellArray(legacy->GetOutput(), "PMI");
  ASSERT_EQ(a.size(), 6144u);
  ASSERT_EQ(b.size(), 6144u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  vtkNew<vtkPLYReader> ply;
  ply->SetFileName(P("out.ply").c_str());
  ply->Update();
  const auto ao = itaotest::PointArray(vtp, "InformationAO");
  ASSERT_EQ(ply->GetOutput()->GetNumberOfPoints(), vtp->GetNumberOfPoints());
  EXPECT_EQ(ply->GetOutput()->GetNumberOfCells(), 6144);
  // VTK's PLY reader gives the colour, not the quality: the grey of the AO.
  vtkDataArray* rgb = ply->GetOutput()->GetPointData()->GetArray("RGB");
  ASSERT_NE(rgb, nullptr);
  for (vtkIdType p = 0; p < rgb->GetNumberOfTuples(); ++p)
    ASSERT_EQ(rgb->GetComponent(p, 1), std::lround(static_cast<float>(ao[p]) * 255.0f)) << p;
  EXPECT_EQ(ReadVTP(P("views.vtp"))->GetNumberOfPoints(), 42);
}

// --compression: the .vtp outputs (mesh and viewpoints) say in their header
// which compressor wrote them (LZ4 by default), read back as the same arrays
// bit for bit whatever the compressor, and an unknown name is exit 2 with the
// names, nothing written.
TEST_F(CLIOutputs, CompressionOfTheVTPOutputs)
{
  const std::vector<std::pair<std::string, std::string>> cases = { { "", "vtkLZ4DataCompressor" },
    { " --compression lz4", "vtkLZ4DataCompressor" },
    { " --compression ZLIB", "vtkZLibDataCompressor" }, { " --compression none", "" } };
  std::vector<double> first, firstViews;
  for (const auto& c : cases)
  {
    std::string err;
    ASSERT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --viewpoints " + P("views.vtp") + Fast + c.first,
                err),
      0)
      << c.first << ": " << err;
    for (const std::string& f : { P("out.vtp"), P("views.vtp") })
    {
      const std::string head = Slurp(f).substr(0, 300);
      if (c.second.empty())
        EXPECT_EQ(head.find("compressor="), std::string::npos) << c.first << ": " << head;
      else
        EXPECT_NE(head.find("compressor=\"" + c.second + "\""), std::string::npos)
          << c.first << ": " << head;
    }
    const auto pmi = itaotest::CellArray(ReadVTP(P("out.vtp")), "PMI");
    const auto vmi = itaotest::PointArray(ReadVTP(P("views.vtp")), "VMI");
    ASSERT_EQ(pmi.size(), 6144u) << c.first;
    ASSERT_EQ(vmi.size(), 42u) << c.first;
    if (first.empty())
    {
      first = pmi;
      firstViews = vmi;
    }
    EXPECT_EQ(std::memcmp(pmi.data(), first.data(), pmi.size() * sizeof(double)), 0) << c.first;
    EXPECT_EQ(std::memcmp(vmi.data(), firstViews.data(), vmi.size() * sizeof(double)), 0)
      << c.first;
  }
  std::remove(P("out.vtp").c_str());
  std::remove(P("views.vtp").c_str());
  std::string err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + Fast + " --compression lzma", err), 2);
  EXPECT_NE(err.find("itao: unknown compression 'lzma' (lz4, none, zlib)"), std::string::npos)
    << err;
  EXPECT_TRUE(Entries(this->Dir).empty());
}

// A polygon of 300 vertices (a regular 300-gon) is no longer dropped from the
// PLY output: it is written as its 298 triangles (VTK's PLY reader keeps a
// face's count in a uchar), which cover its area exactly.
TEST_F(CLIOutputs, PLYKeepsLargePolygons)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  std::vector<vtkIdType> ids;
  const int n = 300;
  for (int k = 0; k < n; ++k)
  {
    const double a = 2 * M_PI * k / n;
    ids.push_back(pts->InsertNextPoint(std::cos(a), std::sin(a), 0));
  }
  polys->InsertNextCell(n, ids.data());
  const vtkIdType tri[3] = { pts->InsertNextPoint(0, 0, 1), pts->InsertNextPoint(1, 0, 1),
    pts->InsertNextPoint(0, 1, 1) };
  polys->InsertNextCell(3, tri);
  vtkNew<vtkPolyData> disc;
  disc->SetPoints(pts);
  disc->SetPolys(polys);
  WriteVTP(disc, P("disc.vtp"));
  std::string err;
  ASSERT_EQ(Itao(P("disc.vtp") + " -o " + P("disc.ply") + Fast, err), 0) << err;
  vtkNew<vtkPLYReader> r;
  r->SetFileName(P("disc.ply").c_str());
  r->Update();
  vtkPolyData* ply = r->GetOutput();
  ASSERT_EQ(ply->GetNumberOfCells(), n - 2 + 1);
  EXPECT_EQ(ply->GetNumberOfPoints(), n + 3);
  double area = 0.0;
  for (vtkIdType c = 0; c < n - 2; ++c)
  {
    vtkCell* t = ply->GetCell(c);
    ASSERT_EQ(t->GetNumberOfPoints(), 3);
    double p[3][3];
    for (int k = 0; k < 3; ++k)
      ply->GetPoint(t->GetPointId(k), p[k]);
    EXPECT_EQ(p[0][2] + p[1][2] + p[2][2], 0.0) << "a triangle of the disc";
    area += 0.5 * std::fabs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) -
                (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]));
  }
  EXPECT_NEAR(area, 0.5 * n * std::sin(2 * M_PI / n), 1e-5); // float coordinates
  EXPECT_EQ(ply->GetCell(n - 2)->GetNumberOfPoints(), 3);
}

// Numbers are whole tokens, finite, integers where an integer is expected and
// within the option's range; anything else is exit 2 with one line naming the
// option and its range, and nothing is written.
TEST_F(CLIOutputs, NumbersAreParsedStrictly)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "--resolution 3e9", "--resolution needs an integer in 16..4096, got '3e9'" },
    { "--resolution 99999", "--resolution needs an integer in 16..4096, got '99999'" },
    { "--resolution ''", "--resolution needs an integer in 16..4096, got ''" },
    { "--resolution 64.5", "--resolution needs an integer in 16..4096, got '64.5'" },
    { "--resolution ' 64'", "--resolution needs an integer in 16..4096, got ' 64'" },
    { "--resolution 99999999999999999999",
      "--resolution needs an integer in 16..4096, got '99999999999999999999'" },
    { "--subdivision 6", "--subdivision needs an integer in 0..5, got '6'" },
    { "--threads 0x10", "--threads needs an integer in 0..1024, got '0x10'" },
    { "--png-size 8", "--png-size needs an integer in 16..4096, got '8'" },
    { "--toon 65", "--toon needs an integer in 1..64, got '65'" },
    { "--best-views 0", "--best-views needs an integer in 1..64, got '0'" },
    { "--classic-ao-samples 70000", "--classic-ao-samples needs an integer in 1..65536" },
    { "--distance nan", "--distance needs a number in 1.001..1000, got 'nan'" },
    { "--distance 1", "--distance needs a number in 1.001..1000, got '1'" },
    { "--importance-floor 1.5", "--importance-floor needs a number in 0..1, got '1.5'" },
    { "--selection-threshold -0.1", "--selection-threshold needs a number in 0..1" },
    { "--clip 49.5", "--clip needs a number in 0..49, got '49.5'" },
    { "--entropic-index inf", "--entropic-index needs a number in 0.1..3, got 'inf'" },
    { "--classic-ao-max-distance nan", "--classic-ao-max-distance needs a number in 0..1e+30" },
    { "--classic-ao-max-distance 1e31",
      "--classic-ao-max-distance needs a number in 0..1e+30, got '1e31'" },
    { "--distance 3x", "--distance needs a number in 1.001..1000, got '3x'" },
  };
  for (const auto& c : cases)
  {
    std::string err;
    EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " " + c.first, err), 2) << c.first;
    EXPECT_TRUE(OneLine(err)) << err;
    EXPECT_NE(err.find("itao: " + c.second), std::string::npos) << c.first << ": " << err;
  }
  EXPECT_TRUE(Entries(this->Dir).empty());
  // The ends of a range are in it.
  std::string err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --subdivision 0 --resolution 16 --distance 1.001 "
                 "--clip 49 --importance-floor 1 -q",
              err),
    0)
    << err;
}

// --weights implies --importance custom (the same result as saying so); with
// another --importance a file of weights only is refused (they would be
// ignored).
TEST_F(CLIOutputs, WeightsImplyCustomImportance)
{
  {
    std::ofstream w(P("w.txt"));
    for (int v = 0; v < 42; ++v)
      w << (v == 0 ? 1.0 : 0.0) << "\n";
  }
  std::string err;
  ASSERT_EQ(Itao(Cup + " -o " + P("implied.vtp") + " --weights " + P("w.txt") + Fast, err), 0)
    << err;
  ASSERT_EQ(Itao(Cup + " -o " + P("custom.vtp") + " --importance custom --weights " + P("w.txt") +
                Fast,
              err),
    0)
    << err;
  ASSERT_EQ(Itao(Cup + " -o " + P("default.vtp") + Fast, err), 0) << err;
  const auto implied = itaotest::CellArray(ReadVTP(P("implied.vtp")), "PMI");
  const auto custom = itaotest::CellArray(ReadVTP(P("custom.vtp")), "PMI");
  const auto projected = itaotest::CellArray(ReadVTP(P("default.vtp")), "PMI");
  ASSERT_EQ(implied.size(), 6144u);
  EXPECT_EQ(std::memcmp(implied.data(), custom.data(), 6144 * sizeof(double)), 0);
  EXPECT_NE(std::memcmp(implied.data(), projected.data(), 6144 * sizeof(double)), 0);

  EXPECT_EQ(Itao(Cup + " -o " + P("u.vtp") + " --importance uniform --weights " + P("w.txt") +
                Fast,
              err),
    2);
  EXPECT_TRUE(OneLine(err)) << err;
  EXPECT_NE(err.find("only --importance custom uses"), std::string::npos) << err;
  EXPECT_FALSE(itaotest::FileExists(P("u.vtp")));
}

// A run that computed nothing (every polygon degenerate, NaN or 1e200
// coordinates) exits 1 with the filter's reason, and writes nothing.
TEST_F(CLIOutputs, NothingComputedIsAnError)
{
  const double nan = std::nan("");
  const double corners[3][9] = { { 0, 0, 0, 1, 0, 0, 2, 0, 0 },
    { nan, 0, 0, 0, nan, 0, 0, 0, nan }, { 1e200, 0, 0, 0, 1e200, 0, 0, 0, 1e200 } };
  for (const auto& c : corners)
  {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (int k = 0; k < 3; ++k)
      pts->InsertNextPoint(c + 3 * k);
    vtkNew<vtkCellArray> polys;
    const vtkIdType tri[3] = { 0, 1, 2 };
    polys->InsertNextCell(3, tri);
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    WriteVTP(pd, P("bad.vtp"));
    std::string err;
    EXPECT_EQ(Itao(P("bad.vtp") + " -o " + P("out.vtp") + " --png " + P("out.png") + Fast, err), 1)
      << c[0];
    EXPECT_TRUE(OneLine(err)) << err;
    EXPECT_NE(err.find("itao: nothing computed for " + P("bad.vtp") + ": "), std::string::npos)
      << err;
    EXPECT_NE(err.find("nothing to occlude"), std::string::npos) << err;
    EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "bad.vtp" });
  }
}

// Inputs that are not readable files have their own messages (they were all
// "no such file"); a FIFO is refused without being opened (which would block).
TEST_F(CLIOutputs, UnreadableInputsSayWhy)
{
  ASSERT_EQ(mkfifo(P("fifo.obj").c_str(), 0644), 0);
  ASSERT_EQ(mkdir(P("dir.obj").c_str(), 0755), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
    { P("none.obj"), "no such file" },
    { P("dir.obj"), "it is a directory" },
    { P("fifo.obj"), "it is a FIFO (named pipe), not a file" },
  };
  for (const auto& c : cases)
  {
    std::string err;
    EXPECT_EQ(Itao(c.first + " -o " + P("out.vtp") + Fast, err), 1) << c.first;
    EXPECT_EQ(err, "itao: cannot read " + c.first + ": " + c.second + "\n");
    EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --weights " + c.first + Fast, err), 2);
    EXPECT_EQ(err, "itao: cannot read the weights file " + c.first + ": " + c.second + "\n");
    EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --texture " + c.first + Fast, err), 1);
    EXPECT_EQ(err, "itao: cannot read the texture " + c.first + ": " + c.second + "\n");
  }
  EXPECT_EQ(Entries(this->Dir), (std::vector<std::string>{ "dir.obj", "fifo.obj" }));
}

// std::bad_alloc is one line and exit 1, not an abort: a weights file of 20
// million lines under a 700 MB address-space limit (itao itself maps about
// 350 MB; the file's rows need over 1 GB).
TEST_F(CLIOutputs, OutOfMemoryIsACleanError)
{
  {
    std::string lines;
    for (int k = 0; k < 1000000; ++k)
      lines += "1\n";
    std::ofstream w(P("huge.txt"));
    for (int k = 0; k < 20; ++k)
      w << lines;
  }
  Limits limits;
  limits.AddressSpace = 700u << 20;
  std::string err;
  EXPECT_EQ(Itao(Cup + " -o " + P("out.vtp") + " --weights " + P("huge.txt") + Fast, err, limits), 1)
    << err;
  EXPECT_EQ(err, "itao: out of memory\n");
  EXPECT_EQ(Entries(this->Dir), std::vector<std::string>{ "huge.txt" });
}
