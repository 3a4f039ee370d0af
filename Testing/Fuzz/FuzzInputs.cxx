// SPDX-License-Identifier: BSD-3-Clause
// Fuzz driver for everything that itao reads (see Documentation/Reliability.md,
// "Fuzzing the input side").
//
// A generator of hostile files of our own: valid seeds of every input format
// itao accepts (OBJ; PLY ascii, binary LE and BE; STL ascii and binary; legacy
// .vtk ascii and binary, polydata and unstructured grid; .vtp ascii, raw,
// zlib and LZ4; .vtu .vts .vtr .vti), of every texture format (PNG, JPEG, BMP,
// TIFF) and of weights files, then mutated: truncated at a random offset, bit
// flipped, a number replaced by an extreme value (-1, 2^31, 2^63, 1e308, nan,
// inf...), a chunk duplicated or deleted, random bytes inserted; plus the
// hand-crafted files of issue 24's table (huge declared counts, negative
// counts, out-of-range indices, deep XML nesting, an LZ4 header with a huge
// block count, a 32768^2 PNG header).
//
// Two checks:
// - in process, for OBJ/PLY/STL: ITAO's readers (itao::ReadMesh) on the bytes:
//   either a reason, or a mesh whose offsets and ids are valid and whose
//   arrays have the right sizes (run under the sanitizers for memory errors);
// - through the program: `itao FILE -o OUT` (textures: --texture, weights:
//   --weights, one case in four with --png and --toon/--png-cells/
//   --png-wireframe) must exit 0 with its output, or 1 (2 for a bad weights
//   file, a usage error) with exactly one line on stderr; never a signal,
//   never past the time limit.
//
//   itao_fuzz_inputs --itao PATH [--seed S] [--runs N] [--in-process M]
//                    [--seconds T] [--keep DIR] [--verbose]
// prints the counts per format and exits 1 if any case broke an invariant
// (the case's file is kept in --keep DIR, default ./fuzz-failures).
#include "itaoMeshReader.h"

#include "vtkCellArray.h"
#include "vtkDataSetWriter.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkSTLWriter.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLDataSetWriter.h"
#include "vtkXMLWriter.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace
{

using Bytes = std::string;

struct Seed
{
  std::string Format; ///< for the counts: obj, ply-ascii, ..., png, weights
  std::string Ext;    ///< the file's extension
  Bytes Data;
  enum Role
  {
    Mesh,
    Texture,
    Weights
  } Kind = Mesh;
};

std::string Temp;          ///< working directory of this run
std::string Itao;          ///< the program
std::string Keep = "fuzz-failures";
bool Verbose = false;

Bytes ReadFile(const std::string& f)
{
  std::ifstream in(f, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteFile(const std::string& f, const Bytes& b)
{
  std::ofstream(f, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

// ------------------------------------------------------------ valid seeds

/// An octahedron with a quad split into two triangles: 6 points, 8 faces, tcoords and normals.
vtkSmartPointer<vtkPolyData> Octahedron()
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  const double x[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  vtkNew<vtkFloatArray> tc;
  tc->SetName("TCoords");
  tc->SetNumberOfComponents(2);
  for (auto& v : x)
  {
    p->InsertNextPoint(v);
    tc->InsertNextTuple2(0.5 + 0.5 * v[0], 0.5 + 0.5 * v[1]);
  }
  pd->SetPoints(p);
  vtkNew<vtkCellArray> c;
  const vtkIdType f[8][3] = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 },
    { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  for (auto& t : f)
    c->InsertNextCell(3, t);
  pd->SetPolys(c);
  pd->GetPointData()->SetTCoords(tc);
  return pd;
}

Bytes WriteWith(vtkAlgorithm* writer, const std::string& name)
{
  const std::string f = Temp + "/seed-" + name;
  if (auto* x = vtkXMLWriter::SafeDownCast(writer))
    x->SetFileName(f.c_str());
  else if (auto* l = vtkDataSetWriter::SafeDownCast(writer))
    l->SetFileName(f.c_str());
  else if (auto* p = vtkPLYWriter::SafeDownCast(writer))
    p->SetFileName(f.c_str());
  else if (auto* s = vtkSTLWriter::SafeDownCast(writer))
    s->SetFileName(f.c_str());
  writer->Update();
  Bytes b = ReadFile(f);
  std::remove(f.c_str());
  return b;
}

std::vector<Seed> MakeSeeds()
{
  std::vector<Seed> seeds;
  vtkSmartPointer<vtkPolyData> oct = Octahedron();
  seeds.push_back({ "obj", ".obj",
    "# octahedron\nv 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\ng top\nf 1/1/1 3/2/1 5/3/1\nf 3/1 2/2 5/3\n"
    "f 2//1 4//1 5//1\nf 4 1 5\ng bottom\nf -3 -6 -1\nf 2 3 6\nf 4 2 6\nf 1 4 6\n" });
  for (int mode = 0; mode < 3; ++mode)
  {
    vtkNew<vtkPLYWriter> w;
    w->SetInputData(oct);
    w->SetTextureCoordinatesNameToUV();
    if (mode == 0)
      w->SetFileTypeToASCII();
    else
    {
      w->SetFileTypeToBinary();
      if (mode == 1)
        w->SetDataByteOrderToLittleEndian();
      else
        w->SetDataByteOrderToBigEndian();
    }
    const char* names[] = { "ply-ascii", "ply-le", "ply-be" };
    seeds.push_back({ names[mode], ".ply", WriteWith(w, std::string(names[mode]) + ".ply") });
  }
  for (int binary = 0; binary < 2; ++binary)
  {
    vtkNew<vtkSTLWriter> w;
    w->SetInputData(oct);
    if (binary)
      w->SetFileTypeToBinary();
    else
      w->SetFileTypeToASCII();
    const char* name = binary ? "stl-binary" : "stl-ascii";
    seeds.push_back({ name, ".stl", WriteWith(w, std::string(name) + ".stl") });
  }
  // An unstructured grid of two tetrahedra and a hexahedron.
  vtkNew<vtkUnstructuredGrid> ug;
  {
    vtkNew<vtkPoints> p;
    for (int i = 0; i < 8; ++i)
      p->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    p->InsertNextPoint(0.5, 0.5, 2);
    ug->SetPoints(p);
    const vtkIdType hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    ug->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    const vtkIdType tet[4] = { 4, 5, 6, 8 };
    ug->InsertNextCell(VTK_TETRA, 4, tet);
    const vtkIdType tet2[4] = { 5, 7, 6, 8 };
    ug->InsertNextCell(VTK_TETRA, 4, tet2);
  }
  for (int binary = 0; binary < 2; ++binary)
  {
    for (int grid = 0; grid < 2; ++grid)
    {
      vtkNew<vtkDataSetWriter> w;
      w->SetInputData(grid ? static_cast<vtkDataSet*>(ug) : oct.Get());
      if (binary)
        w->SetFileTypeToBinary();
      else
        w->SetFileTypeToASCII();
      const std::string name = std::string("vtk-") + (binary ? "binary" : "ascii") + (grid ? "-ug" : "");
      seeds.push_back({ name, ".vtk", WriteWith(w, name + ".vtk") });
    }
  }
  // XML: ascii, raw appended, zlib, LZ4 (the polydata); .vtu .vts .vtr .vti.
  for (int mode = 0; mode < 4; ++mode)
  {
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetInputData(oct);
    if (mode == 0)
      w->SetDataModeToAscii();
    else if (mode == 1)
    {
      w->SetDataModeToAppended();
      w->EncodeAppendedDataOff();
      w->SetCompressorTypeToNone();
    }
    else if (mode == 2)
      w->SetCompressorTypeToZLib();
    else
    {
      w->SetDataModeToBinary();
      w->SetCompressorTypeToLZ4();
    }
    const char* names[] = { "vtp-ascii", "vtp-raw", "vtp-zlib", "vtp-lz4" };
    seeds.push_back({ names[mode], ".vtp", WriteWith(w, std::string(names[mode]) + ".vtp") });
  }
  {
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetInputData(ug);
    seeds.push_back({ "vtu", ".vtu", WriteWith(w, "g.vtu") });
  }
  {
    vtkNew<vtkImageData> im;
    im->SetDimensions(3, 3, 2);
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetInputData(im);
    seeds.push_back({ "vti", ".vti", WriteWith(w, "g.vti") });
    vtkNew<vtkStructuredGrid> sg;
    sg->SetDimensions(2, 2, 2);
    vtkNew<vtkPoints> p;
    for (int i = 0; i < 8; ++i)
      p->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    sg->SetPoints(p);
    vtkNew<vtkXMLDataSetWriter> w2;
    w2->SetInputData(sg);
    seeds.push_back({ "vts", ".vts", WriteWith(w2, "g.vts") });
    vtkNew<vtkRectilinearGrid> rg;
    rg->SetDimensions(2, 2, 2);
    vtkNew<vtkFloatArray> c;
    c->InsertNextValue(0);
    c->InsertNextValue(1);
    rg->SetXCoordinates(c);
    rg->SetYCoordinates(c);
    rg->SetZCoordinates(c);
    vtkNew<vtkXMLDataSetWriter> w3;
    w3->SetInputData(rg);
    seeds.push_back({ "vtr", ".vtr", WriteWith(w3, "g.vtr") });
  }
  // Textures: a small colour gradient in each format.
  cv::Mat img(16, 32, CV_8UC3);
  for (int j = 0; j < img.rows; ++j)
    for (int i = 0; i < img.cols; ++i)
      img.at<cv::Vec3b>(j, i) = cv::Vec3b(i * 8, j * 16, 128);
  for (const char* ext : { ".png", ".jpg", ".bmp", ".tif" })
  {
    std::vector<unsigned char> buf;
    cv::imencode(ext, img, buf);
    Seed s{ std::string(ext + 1), ext, Bytes(buf.begin(), buf.end()) };
    s.Kind = Seed::Texture;
    seeds.push_back(s);
  }
  Seed w1{ "weights", ".txt", "# weights\n1\n2\n0.5\n1\n" };
  w1.Kind = Seed::Weights;
  seeds.push_back(w1);
  Seed w4{ "weights", ".txt", "0 0 1 2\n1 0 0 1\n0 1 0 0.5\n" };
  w4.Kind = Seed::Weights;
  seeds.push_back(w4);
  return seeds;
}

/// Issue 24's crafted files (and more of the same kind), each a case of its own.
std::vector<Seed> CraftedFiles()
{
  const std::string vtx = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string pts = "0 0 0\n1 0 0\n0 1 0\n";
  std::string stl80(80, 'x');
  auto u32 = [](uint32_t v) { return Bytes(reinterpret_cast<const char*>(&v), 4); };
  std::string nest;
  for (int i = 0; i < 20000; ++i)
    nest += "<a>";
  std::vector<Seed> c = {
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n" },
    { "ply-le", ".ply", "ply\nformat binary_little_endian 1.0\nelement vertex 999999999\n"
                        "property float x\nproperty float y\nproperty float z\n" + face +
                        "end_header\n" + Bytes(200, '\0') },
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\n" + vtx + face + "end_header\n" + pts + "3 0 1 7\n" },
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\n" + vtx + face + "end_header\n" + pts + "3 0 1 -1\n" },
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\n" + vtx + face + "end_header\n" + pts + "255 0 1 2\n" },
    { "ply-be", ".ply", "ply\nformat binary_big_endian 1.0\nelement vertex 2147483648\nproperty float x\nend_header\n" },
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list int int x\nend_header\n2147483647 1\n" },
    { "ply-ascii", ".ply", "ply\nformat ascii 1.0\nend_header\n" },
    { "stl-binary", ".stl", stl80 + u32(1u << 30) + Bytes(50, '\0') },
    { "stl-binary", ".stl", stl80 + u32(1u << 31) + Bytes(50, '\0') },
    { "stl-binary", ".stl", stl80 + u32(12) + Bytes(200, '\1') },
    { "obj", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/5 2/1 3/1\n" },
    { "obj", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//-7 2//1 3//1\n" },
    { "obj", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/-9 2/1 3/1\n" },
    { "obj", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483648\n" },
    { "vtk-ascii", ".vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                           "0 0 0 1 0 0 0 1 0\nPOLYGONS 3 12\n3 0 1 2\n-2147483648 0 1 2\n3 0 1 2\n" },
    { "vtk-ascii", ".vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 2147483648 float\n0 0 0\n" },
    { "vtk-binary", ".vtk", "# vtk DataFile Version 4.2\nx\nBINARY\nDATASET POLYDATA\nPOINTS 900000000 double\n" },
    { "vtk-ascii", ".vtk", "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                           "0 0 0 1 0 0 0 1 0\nPOLYGONS 3 6\nOFFSETS vtktypeint64\n0 3 1\n"
                           "CONNECTIVITY vtktypeint64\n0 1 2 0 1 2\n" },
    { "vtk-ascii-ug", ".vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n"
                              "0 0 0 1 0 0 0 1 0\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n" },
    { "vtk-ascii-ug", ".vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n"
                              "0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n" },
    { "vtp-ascii", ".vtp", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">" + nest },
    { "vtp-ascii", ".vtp", "<VTKFile type=\"PolyData\" version=\"0.1\"><PolyData><Piece NumberOfPoints=\"1000000000000\" NumberOfPolys=\"1\">"
                           "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0</DataArray></Points>"
                           "</Piece></PolyData></VTKFile>\n" },
    { "vtp-lz4", ".vtp", "<VTKFile type=\"PolyData\" version=\"1.0\" header_type=\"UInt64\" compressor=\"vtkLZ4DataCompressor\">"
                         "<PolyData><Piece NumberOfPoints=\"3\" NumberOfPolys=\"0\"><Points>"
                         "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"binary\">"
                         "//////////8AAAAAAAAAAP//////////</DataArray></Points></Piece></PolyData></VTKFile>\n" },
  };
  // A PNG header of 32768 x 32768 (its IHDR chunk whole, no image data).
  Bytes png = "\x89PNG\r\n\x1a\n";
  png += Bytes("\0\0\0\x0dIHDR", 8);
  png += Bytes("\0\0\x80\0\0\0\x80\0\x08\x02\0\0\0", 13);
  png += Bytes("\0\0\0\0", 4);
  png += Bytes("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  Seed t{ "png", ".png", png };
  t.Kind = Seed::Texture;
  c.push_back(t);
  return c;
}

// ------------------------------------------------------------ mutations

Bytes Mutate(const Bytes& in, std::mt19937_64& rng, std::string& how)
{
  Bytes b = in;
  auto pick = [&](std::size_t n) { return n ? static_cast<std::size_t>(rng() % n) : 0; };
  static const char* const extremes[] = { "-1", "0", "2147483647", "2147483648", "-2147483648",
    "4294967296", "9223372036854775807", "18446744073709551616", "999999999", "1e308", "-1e308",
    "1e-320", "nan", "inf", "-inf", "3.4e39", "65535", "256" };
  const int kinds = 1 + static_cast<int>(rng() % 3); // 1 to 3 mutations
  for (int k = 0; k < kinds && !b.empty(); ++k)
  {
    switch (rng() % 6)
    {
      case 0: // truncate
      {
        const std::size_t at = pick(b.size());
        b.resize(at);
        how += " truncate@" + std::to_string(at);
        break;
      }
      case 1: // bit flips
      {
        const int n = 1 + static_cast<int>(rng() % 8);
        for (int i = 0; i < n; ++i)
          b[pick(b.size())] ^= static_cast<char>(1u << (rng() % 8));
        how += " flip" + std::to_string(n);
        break;
      }
      case 2: // a number replaced by an extreme value
      {
        std::vector<std::size_t> starts;
        for (std::size_t i = 0; i < b.size(); ++i)
          if ((b[i] >= '0' && b[i] <= '9') && (i == 0 || !(b[i - 1] >= '0' && b[i - 1] <= '9')))
            starts.push_back(i);
        if (starts.empty())
          break;
        const std::size_t s = starts[pick(starts.size())];
        std::size_t e = s;
        while (e < b.size() && ((b[e] >= '0' && b[e] <= '9') || b[e] == '.' || b[e] == 'e'))
          ++e;
        const char* x = extremes[pick(sizeof(extremes) / sizeof(*extremes))];
        b.replace(s, e - s, x);
        how += std::string(" number@") + std::to_string(s) + "=" + x;
        break;
      }
      case 3: // duplicate a chunk
      {
        const std::size_t s = pick(b.size()), n = 1 + pick(std::min<std::size_t>(b.size() - s, 256));
        b.insert(s, b.substr(s, n));
        how += " dup@" + std::to_string(s);
        break;
      }
      case 4: // delete a chunk
      {
        const std::size_t s = pick(b.size()), n = 1 + pick(std::min<std::size_t>(b.size() - s, 64));
        b.erase(s, n);
        how += " del@" + std::to_string(s);
        break;
      }
      default: // random bytes
      {
        const std::size_t s = pick(b.size() + 1);
        Bytes r(1 + pick(16), '\0');
        for (char& c : r)
          c = static_cast<char>(rng());
        b.insert(s, r);
        how += " insert@" + std::to_string(s);
        break;
      }
    }
  }
  return b;
}

// ------------------------------------------------------------ checks

/// ITAO's readers on the bytes: a reason, or a valid mesh. Empty if fine.
std::string CheckReader(const std::string& ext, const Bytes& b)
{
  const itao::MeshFormat f = ext == ".obj" ? itao::MeshFormat::OBJ
    : ext == ".ply"                        ? itao::MeshFormat::PLY
                                           : itao::MeshFormat::STL;
  itao::MeshData m;
  std::string why;
  const auto s = itao::ReadMesh(f, b.data(), b.size(), std::size_t(512) << 20, m, why);
  if (s == itao::MeshReadStatus::Failed)
    return why.empty() || why.find('\n') != std::string::npos ? "a failure without a one-line reason" : "";
  if (s == itao::MeshReadStatus::NotHandled)
    return "";
  const std::size_t np = m.NumberOfPoints(), nc = m.NumberOfPolygons();
  if (m.Points.size() != 3 * np || m.Offsets.empty() || m.Offsets[0] != 0 ||
    m.Offsets.back() != static_cast<int64_t>(m.Connectivity.size()))
    return "bad points or offsets";
  for (std::size_t i = 0; i < nc; ++i)
    if (m.Offsets[i + 1] < m.Offsets[i])
      return "decreasing offsets";
  for (int64_t id : m.Connectivity)
    if (id < 0 || id >= static_cast<int64_t>(np))
      return "a point id out of range";
  if ((!m.Normals.empty() && m.Normals.size() != 3 * np) ||
    (!m.TCoords.empty() && m.TCoords.size() != 2 * np) ||
    (!m.GroupIds.empty() && m.GroupIds.size() != nc) ||
    m.PointColors.size() != np * m.PointColorComponents ||
    m.CellColors.size() != nc * m.CellColorComponents)
    return "an array of the wrong size";
  return "";
}

struct Outcome
{
  int Status = -1;  ///< exit status, or -1
  int Signal = 0;   ///< the signal that ended it, or 0
  bool TimedOut = false;
  std::string Stderr;
};

Outcome Run(const std::vector<std::string>& args, double seconds)
{
  Outcome o;
  const std::string err = Temp + "/stderr.txt";
  const pid_t pid = fork();
  if (pid == 0)
  {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(fd, 2);
    dup2(devnull, 1);
    std::vector<char*> argv;
    for (const auto& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;)
  {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid)
      break;
    if (std::chrono::steady_clock::now() > deadline)
    {
      o.TimedOut = true;
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status))
    o.Status = WEXITSTATUS(status);
  if (WIFSIGNALED(status))
    o.Signal = WTERMSIG(status);
  o.Stderr = ReadFile(err);
  return o;
}

struct Counts
{
  long Cases = 0, Ok = 0, Refused = 0, Usage = 0, Broken = 0, InProcess = 0;
};
std::map<std::string, Counts> Tally;
long Failures = 0;

void Broken(const Seed& s, const Bytes& data, const std::string& what, const std::string& how)
{
  ++Failures;
  ++Tally[s.Format].Broken;
  mkdir(Keep.c_str(), 0755);
  const std::string f = Keep + "/case" + std::to_string(Failures) + s.Ext;
  WriteFile(f, data);
  std::fprintf(stderr, "itao_fuzz_inputs: %s (%s%s) kept as %s\n", what.c_str(), s.Format.c_str(),
    how.c_str(), f.c_str());
}

/// One case through itao; the file is `data` with the seed's extension.
void RunItao(const Seed& s, const Bytes& data, const std::string& how, std::mt19937_64& rng,
  const std::string& mesh)
{
  Counts& c = Tally[s.Format];
  ++c.Cases;
  const std::string file = Temp + "/case" + s.Ext;
  const std::string out = Temp + "/out.vtp";
  std::remove(out.c_str());
  WriteFile(file, data);
  std::vector<std::string> args = { Itao };
  if (s.Kind == Seed::Mesh)
    args.push_back(file);
  else
    args.push_back(mesh);
  for (const char* a : { "-o", "", "--resolution", "16", "--subdivision", "0", "-q" })
    args.push_back(*a ? a : out);
  if (s.Kind == Seed::Texture)
  {
    args.push_back("--texture");
    args.push_back(file);
  }
  if (s.Kind == Seed::Weights)
  {
    for (const char* a : { "--weights", "", "--importance", "custom" })
      args.push_back(*a ? a : file);
  }
  if (s.Kind == Seed::Mesh && rng() % 4 == 0)
  {
    args.push_back("--png");
    args.push_back(Temp + "/out.png");
    args.push_back("--png-size");
    args.push_back("32");
    const char* const extra[] = { "--toon", "--png-cells", "--png-wireframe", "" };
    const char* e = extra[rng() % 4];
    if (*e)
      args.push_back(e);
    if (std::string(e) == "--toon")
      args.push_back("3");
  }
  const Outcome o = Run(args, 120);
  std::string line = o.Stderr;
  const bool oneLine = !line.empty() && line.back() == '\n' &&
    line.find('\n') == line.size() - 1;
  struct stat st;
  if (o.TimedOut)
    Broken(s, data, "ran past 120 s", how);
  else if (o.Signal)
    Broken(s, data, std::string("killed by ") + strsignal(o.Signal), how);
  else if (o.Status == 0 && stat(out.c_str(), &st) != 0)
    Broken(s, data, "exit 0 without an output", how);
  else if (o.Status == 1 && !oneLine)
    Broken(s, data, "exit 1 without a one-line reason: " + line.substr(0, 300), how);
  else if (o.Status == 2 && s.Kind != Seed::Weights)
    Broken(s, data, "exit 2 (a usage error) on a file", how);
  else if (o.Status != 0 && o.Status != 1 && o.Status != 2)
    Broken(s, data, "exit status " + std::to_string(o.Status), how);
  else
  {
    (o.Status == 0 ? c.Ok : o.Status == 1 ? c.Refused : c.Usage)++;
    if (Verbose)
      std::fprintf(stderr, "%s%s: exit %d %s", s.Format.c_str(), how.c_str(), o.Status,
        line.c_str());
  }
}

} // namespace

int main(int argc, char** argv)
{
  uint64_t seed = 1;
  long runs = 100, inProcess = 1000;
  double seconds = 0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--itao")
      Itao = next();
    else if (a == "--seed")
      seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--runs")
      runs = std::atol(next().c_str());
    else if (a == "--in-process")
      inProcess = std::atol(next().c_str());
    else if (a == "--seconds")
      seconds = std::atof(next().c_str());
    else if (a == "--keep")
      Keep = next();
    else if (a == "--verbose")
      Verbose = true;
    else
    {
      std::fprintf(stderr, "usage: itao_fuzz_inputs --itao PATH [--seed S] [--runs N] "
                           "[--in-process M] [--seconds T] [--keep DIR] [--verbose]\n");
      return 2;
    }
  }
  if (Itao.empty() || access(Itao.c_str(), X_OK) != 0)
  {
    std::fprintf(stderr, "itao_fuzz_inputs: --itao PATH (the itao program) is needed\n");
    return 2;
  }
  char dir[] = "/tmp/itao-fuzz-XXXXXX";
  if (!mkdtemp(dir))
    return 2;
  Temp = dir;
  // Bounded children: the limits itao documents, lowered so that a runaway case ends soon.
  setenv("ITAO_MEMORY_LIMIT_MB", "2048", 0);
  setenv("ITAO_READ_TIME_LIMIT", "30", 0);
  const std::vector<Seed> seeds = MakeSeeds();
  const std::vector<Seed> crafted = CraftedFiles();
  const std::string mesh = Temp + "/mesh.obj";
  WriteFile(mesh, seeds[0].Data);

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // The valid seeds and the crafted files once each, then mutations.
  std::mt19937_64 first(seed);
  for (const Seed& s : seeds)
    RunItao(s, s.Data, " (seed)", first, mesh);
  for (const Seed& s : crafted)
    RunItao(s, s.Data, " (crafted)", first, mesh);
  std::vector<const Seed*> readers;
  for (const Seed& s : seeds)
    if (s.Ext == ".obj" || s.Ext == ".ply" || s.Ext == ".stl")
      readers.push_back(&s);
  for (long i = 0; seconds > 0 ? elapsed() < seconds : i < runs; ++i)
  {
    std::mt19937_64 rng(seed * 1000003u + static_cast<uint64_t>(i));
    const Seed& s = seeds[rng() % seeds.size()];
    std::string how = " case " + std::to_string(i) + ":";
    const Bytes b = Mutate(s.Data, rng, how);
    RunItao(s, b, how, rng, mesh);
    // In process, many more: the readers alone are fast.
    const long perCase = seconds > 0 ? 50 : std::max(1L, inProcess / std::max(1L, runs));
    for (long k = 0; k < perCase; ++k)
    {
      const Seed& r = *readers[rng() % readers.size()];
      std::string h = " in-process " + std::to_string(i) + "." + std::to_string(k) + ":";
      const Bytes m = Mutate(r.Data, rng, h);
      ++Tally[r.Format].InProcess;
      const std::string why = CheckReader(r.Ext, m);
      if (!why.empty())
        Broken(r, m, "reader: " + why, h);
    }
  }
  std::printf("%-14s %8s %8s %8s %8s %8s %10s\n", "format", "itao", "exit 0", "exit 1",
    "exit 2", "broken", "in-process");
  Counts total;
  for (const auto& [name, c] : Tally)
  {
    std::printf("%-14s %8ld %8ld %8ld %8ld %8ld %10ld\n", name.c_str(), c.Cases, c.Ok, c.Refused,
      c.Usage, c.Broken, c.InProcess);
    total.Cases += c.Cases, total.Ok += c.Ok, total.Refused += c.Refused, total.Usage += c.Usage,
      total.Broken += c.Broken, total.InProcess += c.InProcess;
  }
  std::printf("%-14s %8ld %8ld %8ld %8ld %8ld %10ld\n", "total", total.Cases, total.Ok,
    total.Refused, total.Usage, total.Broken, total.InProcess);
  std::printf("itao_fuzz_inputs: %.0f s, seed %llu\n", elapsed(),
    static_cast<unsigned long long>(seed));
  std::string rm = "rm -rf '" + Temp + "'";
  if (std::system(rm.c_str()) != 0)
    std::fprintf(stderr, "itao_fuzz_inputs: could not remove %s\n", Temp.c_str());
  return Failures ? 1 : 0;
}
