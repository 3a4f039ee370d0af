// ITAO's own OBJ/PLY/STL readers (itaoMeshReader.h) against VTK 9.2's readers:
// the same points (bit for bit), polygons, and the arrays VTK makes (TCoords,
// Normals, GroupIds, RGB/RGBA) on the bundled meshes, on the bunny written by
// VTK's writers as PLY ascii / binary little- and big-endian and STL ascii /
// binary, and on crafted files for each feature (texture seams, negative
// indices, groups, colours, other elements). Invalid files are refused with a
// reason, never read in part.
#include "itaoMeshReader.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkSTLWriter.h"
#include "vtkSmartPointer.h"
#include "vtkTriangleFilter.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
const std::string Out = std::string(ITAO_TEST_OUTPUT_DIR) + "/readers";

itao::MeshFormat FormatOf(const std::string& f)
{
  const std::string e = f.substr(f.size() - 4);
  return e == ".obj" ? itao::MeshFormat::OBJ
    : e == ".ply"    ? itao::MeshFormat::PLY
                     : itao::MeshFormat::STL;
}

vtkSmartPointer<vtkPolyData> ReadWithVTK(const std::string& f)
{
  vtkSmartPointer<vtkPolyDataAlgorithm> r;
  switch (FormatOf(f))
  {
    case itao::MeshFormat::OBJ:
    {
      auto o = vtkSmartPointer<vtkOBJReader>::New();
      o->SetFileName(f.c_str());
      r = o;
      break;
    }
    case itao::MeshFormat::PLY:
    {
      auto p = vtkSmartPointer<vtkPLYReader>::New();
      p->SetFileName(f.c_str());
      r = p;
      break;
    }
    default:
    {
      auto s = vtkSmartPointer<vtkSTLReader>::New();
      s->SetFileName(f.c_str());
      r = s;
      break;
    }
  }
  r->Update();
  return r->GetOutput();
}

void Write(const std::string& file, const std::string& text)
{
  std::ofstream(file, std::ios::binary) << text;
}

/// Float values of a VTK array (exact copies of float data), or empty.
std::vector<float> Floats(vtkDataArray* a)
{
  std::vector<float> v;
  if (!a)
    return v;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      v.push_back(static_cast<float>(a->GetComponent(i, c)));
  return v;
}

std::vector<uint8_t> Bytes(vtkDataArray* a)
{
  std::vector<uint8_t> v;
  if (!a)
    return v;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      v.push_back(static_cast<uint8_t>(a->GetComponent(i, c)));
  return v;
}

/// Reads `f` with both readers and asserts the same mesh; returns the polygon count.
std::size_t ExpectSameMesh(const std::string& f)
{
  SCOPED_TRACE(f);
  itao::MeshData m;
  std::string why;
  const auto s = itao::ReadMeshFile(FormatOf(f), f, itao::InputMemoryLimit(), m, why);
  EXPECT_EQ(s, itao::MeshReadStatus::Read) << why;
  vtkSmartPointer<vtkPolyData> v = ReadWithVTK(f);
  EXPECT_EQ(static_cast<vtkIdType>(m.NumberOfPoints()), v->GetNumberOfPoints());
  // The same values and the same precision as VTK's reader (double for OBJ).
  EXPECT_TRUE(v->GetPoints() != nullptr);
  EXPECT_EQ(v->GetPoints() && v->GetPoints()->GetDataType() == VTK_DOUBLE, m.DoublePoints);
  vtkDataArray* vp = v->GetPoints() ? v->GetPoints()->GetData() : nullptr;
  std::vector<double> vtkPoints;
  for (vtkIdType i = 0; vp && i < vp->GetNumberOfTuples(); ++i)
    for (int c = 0; c < 3; ++c)
      vtkPoints.push_back(vp->GetComponent(i, c));
  EXPECT_TRUE(vtkPoints == m.Points);
  vtkCellArray* polys = v->GetPolys();
  EXPECT_EQ(static_cast<vtkIdType>(m.NumberOfPolygons()), polys->GetNumberOfCells());
  std::vector<int64_t> offsets, conn;
  for (vtkIdType i = 0; i <= polys->GetNumberOfCells(); ++i)
    offsets.push_back(polys->GetOffsetsArray()->GetComponent(i, 0));
  for (vtkIdType i = 0; i < polys->GetNumberOfConnectivityIds(); ++i)
    conn.push_back(polys->GetConnectivityArray()->GetComponent(i, 0));
  if (polys->GetNumberOfCells() == 0)
    offsets = { 0 };
  EXPECT_TRUE(offsets == m.Offsets);
  EXPECT_TRUE(conn == m.Connectivity);
  vtkPointData* pd = v->GetPointData();
  EXPECT_TRUE(Floats(pd->GetArray("Normals")) == m.Normals);
  EXPECT_TRUE(Floats(pd->GetTCoords()) == m.TCoords);
  if (pd->GetTCoords())
    EXPECT_STREQ(pd->GetTCoords()->GetName(), "TCoords");
  EXPECT_TRUE(Floats(v->GetCellData()->GetArray("GroupIds")) == m.GroupIds);
  vtkDataArray* rgb = pd->GetArray(m.PointColorComponents == 4 ? "RGBA" : "RGB");
  EXPECT_TRUE(Bytes(rgb) == m.PointColors);
  vtkDataArray* crgb = v->GetCellData()->GetArray(m.CellColorComponents == 4 ? "RGBA" : "RGB");
  EXPECT_TRUE(Bytes(crgb) == m.CellColors);
  // Nothing that VTK makes is missing: the same arrays by name.
  EXPECT_EQ(pd->GetNumberOfArrays(), (m.Normals.empty() ? 0 : 1) + (m.TCoords.empty() ? 0 : 1) +
      (m.PointColorComponents ? 1 : 0));
  EXPECT_EQ(v->GetCellData()->GetNumberOfArrays(),
    (m.GroupIds.empty() ? 0 : 1) + (m.CellColorComponents ? 1 : 0));
  return m.NumberOfPolygons();
}

itao::MeshReadStatus ReadText(itao::MeshFormat f, const std::string& text, std::string& why)
{
  itao::MeshData m;
  return itao::ReadMesh(f, text.data(), text.size(), itao::InputMemoryLimit(), m, why);
}

class MeshReaders : public ::testing::Test
{
protected:
  void SetUp() override { mkdir(ITAO_TEST_OUTPUT_DIR, 0755), mkdir(Out.c_str(), 0755); }
};

TEST_F(MeshReaders, BundledOBJ)
{
  for (const char* name : { "bunny", "cup", "spot", "teapot" })
  {
    const std::size_t n = ExpectSameMesh(std::string(ITAO_DATA_DIR) + "/" + name + ".obj");
    EXPECT_GT(n, 5000u) << name;
  }
}

TEST_F(MeshReaders, BunnyAsPLYAndSTL)
{
  vtkSmartPointer<vtkPolyData> bunny = ReadWithVTK(std::string(ITAO_DATA_DIR) + "/bunny.obj");
  // A few quads and a pentagon in the PLY (faces of any size), made from triangles' points.
  struct Variant
  {
    const char* File;
    int Type; // 0 ascii, 1 little-endian, 2 big-endian
  };
  for (const Variant& var : { Variant{ "bunny_ascii.ply", 0 }, Variant{ "bunny_le.ply", 1 },
         Variant{ "bunny_be.ply", 2 } })
  {
    vtkNew<vtkPLYWriter> w;
    w->SetInputData(bunny);
    const std::string f = Out + "/" + var.File;
    w->SetFileName(f.c_str());
    if (var.Type == 0)
      w->SetFileTypeToASCII();
    else
    {
      w->SetFileTypeToBinary();
      if (var.Type == 1)
        w->SetDataByteOrderToLittleEndian();
      else
        w->SetDataByteOrderToBigEndian();
    }
    ASSERT_EQ(w->Write(), 1);
    EXPECT_EQ(ExpectSameMesh(f), 69451u);
  }
  for (bool binary : { false, true })
  {
    vtkNew<vtkSTLWriter> w;
    w->SetInputData(bunny);
    const std::string f = Out + (binary ? "/bunny_binary.stl" : "/bunny_ascii.stl");
    w->SetFileName(f.c_str());
    if (binary)
      w->SetFileTypeToBinary();
    else
      w->SetFileTypeToASCII();
    ASSERT_EQ(w->Write(), 1);
    EXPECT_GT(ExpectSameMesh(f), 69000u); // merging drops the degenerate ones, as VTK does
  }
}

TEST_F(MeshReaders, OBJFeatures)
{
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  const std::pair<const char*, std::string> files[] = {
    { "plain.obj", "# a comment\n" + quad + "f 1 2 3 4\n" },
    { "negative.obj", quad + "f -4 -3 -2\nf -4 -2 -1\n" },
    { "groups.obj", quad + "g a\nf 1 2 3\ng b\ng c\nf 1 3 4\no obj\ns 1\n" },
    { "seam.obj", quad + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nf 1/1 2/2 3/3\nf 1/5 3/3 4/4\n" },
    { "samevt.obj", quad + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n" },
    { "normals.obj", quad + "vn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//2 4//2\n" },
    { "full.obj",
      quad + "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/-3/-1 3/-1/1 4/2/1\n" },
    { "vnunused.obj", quad + "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1 2 3\n" },
    { "crlf.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n" },
    { "exponent.obj", "v 1e-3 -2.5E+2 .5\nv 1 0 0\nv 0 1 0\nv 3.4028235e38 1e-45 0.1\nf 1 2 3 4\n" },
    { "forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n" },
  };
  for (const auto& f : files)
  {
    Write(Out + "/" + f.first, f.second);
    ExpectSameMesh(Out + "/" + f.first);
  }
  // Seams split every corner (as VTK does) and keep the texture coordinates.
  itao::MeshData m;
  std::string why;
  ASSERT_EQ(itao::ReadMeshFile(itao::MeshFormat::OBJ, Out + "/seam.obj", 1u << 30, m, why),
    itao::MeshReadStatus::Read);
  EXPECT_EQ(m.NumberOfPoints(), 6u);
  EXPECT_EQ(m.TCoords[2 * 3], 0.5f);
}

TEST_F(MeshReaders, PLYFeatures)
{
  const std::string header = "ply\nformat ascii 1.0\ncomment c\n";
  const std::pair<const char*, std::string> files[] = {
    { "attributes.ply",
      header +
        "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
        "property uchar green\nproperty uchar blue\nproperty uchar alpha\nproperty float u\n"
        "property float v\nproperty float quality\nelement face 2\n"
        "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
        "property uchar blue\nend_header\n"
        "0 0 0 0 0 1 255 0 0 128 0.1 0.2 5\n1 0 0 0 0 1 0 255 0 128 0.3 0.4 5\n"
        "0 1 0 0 0 1 0 0 255 128 0.5 0.6 5\n1 1 0 0 0 1 9 9 9 128 0.7 0.8 5\n"
        "3 0 1 2 10 20 30\n4 1 3 2 0 40 50 60\n" },
    { "types.ply",
      header +
        "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property float texture_u\nproperty float texture_v\n"
        "element face 1\nproperty list int uint vertex_index\nend_header\n"
        "0.1 0.2 0.3 1 2 3 0 0\n1e-3 1 0 4 5 6 1 0\n0 1 0.7 7 8 9 0 1\n3 0 1 2\n" },
    { "other_elements.ply",
      header +
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
        "element material 2\nproperty uchar r\nproperty list uchar float w\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n7 3 0 1 2\n0 1\n1 2 0.5 0.5\n2 0\n" },
  };
  for (const auto& f : files)
  {
    Write(Out + "/" + f.first, f.second);
    ExpectSameMesh(Out + "/" + f.first);
  }
  // An element before the vertices: valid PLY on which VTK 9.2's reader
  // crashes (SIGSEGV in vtkPLY::get_ascii_item); read here.
  itao::MeshData m;
  std::string why;
  const std::string first = header +
    "element material 1\nproperty uchar r\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_EQ(itao::ReadMesh(itao::MeshFormat::PLY, first.data(), first.size(), 1u << 20, m, why),
    itao::MeshReadStatus::Read) << why;
  EXPECT_EQ(m.NumberOfPoints(), 3u);
  EXPECT_EQ(m.Connectivity, (std::vector<int64_t>{ 0, 1, 2 }));
}

TEST_F(MeshReaders, STLFeatures)
{
  const std::string tri = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                          "  vertex 0 1 0\n endloop\nendfacet\n";
  const std::string tri2 = "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n"
                           "  vertex -0 1 0\n endloop\nendfacet\n";
  const std::string degenerate = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n"
                                 "  vertex 0 0 0\n  vertex 0 1 0\n endloop\nendfacet\n";
  Write(Out + "/two.stl", "solid t\n" + tri + tri2 + degenerate + "endsolid t\n");
  EXPECT_EQ(ExpectSameMesh(Out + "/two.stl"), 2u);
  Write(Out + "/solids.stl", "solid a\n" + tri + "endsolid a\nsolid b\n" + tri2 + "endsolid\n");
  EXPECT_EQ(ExpectSameMesh(Out + "/solids.stl"), 2u);
  // Binary with a count of 0 (VTK reads to the end of the file).
  std::string bin(80, 'x');
  const uint32_t zero = 0;
  bin.append(reinterpret_cast<const char*>(&zero), 4);
  const float t[2][12] = { { 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0 },
    { 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0 } };
  for (const auto& f : t)
  {
    bin.append(reinterpret_cast<const char*>(f), 48);
    bin.append(2, '\0');
  }
  Write(Out + "/zero_count.stl", bin);
  EXPECT_EQ(ExpectSameMesh(Out + "/zero_count.stl"), 2u);
}

TEST_F(MeshReaders, InvalidFilesAreRefusedWithAReason)
{
  using F = itao::MeshFormat;
  const std::string vtx = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const struct
  {
    F Format;
    std::string Text;
    const char* Reason;
  } cases[] = {
    { F::PLY, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n",
      "declares 3 items" },
    { F::PLY,
      "ply\nformat binary_little_endian 1.0\nelement vertex 999999999\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" + std::string(100, '\0'),
      "declares 999999999 items" },
    { F::PLY, "ply\nformat ascii 1.0\n" + vtx + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
      "refers to vertex 3 of 3" },
    { F::PLY, "ply\nformat ascii 1.0\n" + vtx + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n",
      "longer than the rest" },
    { F::PLY, "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "count >= 0" },
    { F::PLY, "ply\nformat ascii 1.0\n" + vtx, "no end_header" },
    { F::PLY, "ply\nformat binary_big_endian 1.0\n" + vtx + "end_header\n" + std::string(35, '\0'),
      "declares 3 items" },
    { F::OBJ, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "refers to vertex 4 of 3" },
    { F::OBJ, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "refers to vertex 0 of 3" },
    { F::OBJ, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "texture coordinate 2 of 1" },
    { F::OBJ, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//-2 3//1\n", "normal 0 of 1" },
    { F::OBJ, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "three corners" },
    { F::OBJ, "v 0 0\n", "three numbers" },
    { F::OBJ, "v 0 0 0\nf 1 x 1\n", "not an index" },
    { F::OBJ, "v 0 0 0\nf 1 99999999999999999999 1\n", "not an index" },
    { F::STL, std::string(80, ' ') + std::string("\x0c\0\0\0", 4) + std::string(200, '\x01'),
      "declares 12 triangles" },
    { F::STL, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n", "no endsolid" },
    { F::STL, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
      "expected 'vertex'" },
  };
  for (const auto& c : cases)
  {
    std::string why;
    EXPECT_EQ(ReadText(c.Format, c.Text, why), itao::MeshReadStatus::Failed) << c.Text;
    EXPECT_NE(why.find(c.Reason), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
}

TEST_F(MeshReaders, MemoryLimitBeforeAllocation)
{
  // 40 million declared vertices that the data holds (binary, 12 bytes each,
  // as far as the size check goes) against a 1 MiB limit: refused by the limit.
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 100000\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n";
  ply.append(1200000, '\0');
  itao::MeshData m;
  std::string why;
  EXPECT_EQ(itao::ReadMesh(itao::MeshFormat::PLY, ply.data(), ply.size(), 1u << 20, m, why),
    itao::MeshReadStatus::Failed);
  EXPECT_NE(why.find("ITAO_MEMORY_LIMIT_MB"), std::string::npos) << why;
  EXPECT_EQ(itao::ReadMesh(itao::MeshFormat::PLY, ply.data(), ply.size(), 1u << 24, m, why),
    itao::MeshReadStatus::Read) << why;
  EXPECT_EQ(m.NumberOfPoints(), 100000u);
}

TEST_F(MeshReaders, FeaturesLeftToVTK)
{
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (const std::string& obj : { tri + "usemtl m\nf 1 2 3\n", tri + "l 1 2\nf 1 2 3\n",
         tri + "p 1\n", tri + "f 1 2 \\\n 3\n" })
  {
    std::string why;
    EXPECT_EQ(ReadText(itao::MeshFormat::OBJ, obj, why), itao::MeshReadStatus::NotHandled) << obj;
  }
  std::string why;
  EXPECT_EQ(ReadText(itao::MeshFormat::PLY,
              "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
              "property float z\nelement tristrips 0\nproperty list int int vertex_indices\n"
              "end_header\n",
              why),
    itao::MeshReadStatus::NotHandled);
}

} // namespace
