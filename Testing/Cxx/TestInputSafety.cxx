// Issue 24, the reading side: every input path of itao ends in a result or
// in exit 1 with one line; the filter refuses broken cell offsets itself;
// the pictures survive point ids out of range; textures are refused by their
// declared size before decoding, and a truncated JPEG is refused.
#include "ITAOTestUtilities.h"

#include "itaoTexture.h"

#include "vtkCellArray.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkPointData.h"
#include "vtkTypeInt64Array.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
const std::string Out = std::string(ITAO_TEST_OUTPUT_DIR) + "/inputsafety";
const std::string Fast = " --subdivision 0 --resolution 32 -q";

void Write(const std::string& name, const std::string& text)
{
  std::ofstream(Out + "/" + name, std::ios::binary) << text;
}

std::string Path(const std::string& name)
{
  return Out + "/" + name;
}

/// itao's exit status; `err` is its stderr.
int Itao(const std::string& args, std::string& err)
{
  return itaotest::RunItao(args, err, Out + "/stderr.txt");
}

bool OneLine(const std::string& s)
{
  return !s.empty() && s.back() == '\n' && s.find('\n') == s.size() - 1;
}

class InputSafety : public ::testing::Test
{
protected:
  void SetUp() override { mkdir(ITAO_TEST_OUTPUT_DIR, 0755), mkdir(Out.c_str(), 0755); }
};

std::string Polygons(const std::string& cells, int count, int size)
{
  return "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n"
         "0 0 0 1 0 0 0 1 0 0 0 1\nPOLYGONS " +
    std::to_string(count) + " " + std::to_string(size) + "\n" + cells;
}

TEST_F(InputSafety, IssueReproducersExitOneWithAReason)
{
  std::string stl(80, 'x');
  const uint32_t twelve = 12;
  stl.append(reinterpret_cast<const char*>(&twelve), 4);
  stl.append(4 * 50, '\0'); // 4 of the 12 triangles
  const struct
  {
    const char* Name;
    std::string Text;
    const char* Reason;
  } cases[] = {
    { "a.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n",
      "declares 3 items" },
    { "c.vtk",
      "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
      "0 0 0 1 0 0 0 1 0\nPOLYGONS 3 12\n3 0 1 2\n-2147483648 0 1 2\n3 0 1 2\n",
      "broken offsets" },
    { "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 0\n", "vertex 0 of 4" },
    { "partial.stl", stl, "declares 12 triangles" },
    { "p31.vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 2147483648 float\n0 0 0\n",
      "VTK's reader" },
    { "nonmonotonic.vtk",
      "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
      "0 0 0 1 0 0 0 1 0\nPOLYGONS 3 6\nOFFSETS vtktypeint64\n0 3 1\n"
      "CONNECTIVITY vtktypeint64\n0 1 2 0 1 2\n",
      "broken offsets" },
    { "vtidx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/5 2/1 3/1\n", "texture coordinate 5 of 1" },
    { "big.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 999999999\nproperty float x\n"
      "property float y\nproperty float z\nelement tristrips 1\n"
      "property list int int vertex_indices\nend_header\n" + std::string(277, '\0'),
      "declares 999999999 items" },
    { "hexagon.vtk",
      "# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n"
      "0 0 0 1 0 0 0 1 0\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n",
      "refers to point 3 of 3" },
    // Found by the long fuzz run: VTK reads this without the X coordinates.
    { "nocoords.vtr",
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"RectilinearGrid\" version=\"0.1\" byte_order=\"LittleEndian\" header_type=\"UInt32\" compressor=\"vtkZLibDataCompressor\">\n"
      "  <RectilinearGrid WholeExtent=\"0 1 0 1 0 1\">\n"
      "    <Piece Extent=\"0 1 0 1 0 1\"                                                       >\n"
      "      <PointData>\n"
      "      </PointData>\n"
      "      <CellData>\n"
      "      </CellData>\n"
      "      <Coordinates>\n"
      "        <DataArray type=\"Floatnan\" Name=\"Array 0x560d9aee39d0\" format=\"appended\" RangeMin=\"\"                     RangeMax=\"\"                     offset=\"0\"                   />\n"
      "        <DataArray type=\"Float32\" Name=\"Array 0x560d9aee39d0\" format=\"appended\" RangeMin=\"\"                     RangeMax=\"\"                     offset=\"44\"                  />\n"
      "        <DataArray type=\"Float32\" Name=\"Array 0x560d9aee39d0\" format=\"appended\" RangeMin=\"\"                     RangeMax=\"\"                     offset=\"88\"                  />\n"
      "      </Coordinates>\n"
      "    </Piece>\n"
      "  </RectilinearGrid>\n"
      "  <AppendedData encoding=\"base64\">\n"
      "   _AQAAAACAAAAIAAAADQAAAA==eJxjYACBBnsAAUcAwA==AQAAAACAAAAIAAAADQAAAA==eJxjYACBBnsAAUcAwA==AQAAAACAAAAIAAAADQAAAA==eJxjYACBBnsAAUcAwA==\n"
      "  </AppendedData>\n"
      "</VTKFile>\n"
      "",
      "coordinates do not match" },
    { "sg.vtk",
      "# vtk DataFile Version 4.2\nx\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 10 10 10\n"
      "POINTS 8 float\n0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1\n",
      "do not match its 8 points" },
  };
  for (const auto& c : cases)
  {
    Write(c.Name, c.Text);
    std::string err;
    const std::string out = Path(std::string(c.Name) + ".vtp");
    std::remove(out.c_str());
    EXPECT_EQ(Itao(Path(c.Name) + " -o " + out + Fast, err), 1) << c.Name << ": " << err;
    EXPECT_TRUE(OneLine(err)) << err;
    EXPECT_NE(err.find(c.Reason), std::string::npos) << c.Name << ": " << err;
    EXPECT_FALSE(itaotest::FileExists(out)) << out;
  }
}

TEST_F(InputSafety, ChildMemoryLimitEndsARunawayRead)
{
  // 60 million points declared: VTK's legacy reader allocates 720 MB first,
  // past a limit of 200 MB above the child's size.
  Write("runaway.vtk", "# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n"
                       "POINTS 60000000 float\n0 0 0 1 0 0 0 1 0\n");
  std::string err;
  setenv("ITAO_MEMORY_LIMIT_MB", "200", 1);
  EXPECT_EQ(Itao(Path("runaway.vtk") + " -o " + Path("runaway.vtp") + Fast, err), 1) << err;
  unsetenv("ITAO_MEMORY_LIMIT_MB");
  EXPECT_TRUE(OneLine(err)) << err;
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer the child has no address-space limit (ASan
  // reserves terabytes): the allocation succeeds and VTK reads 3 of the 60
  // million points, which itao refuses as a mesh without polygons.
  EXPECT_NE(err.find("holds no polygons"), std::string::npos) << err;
#else
  EXPECT_NE(err.find("cannot read"), std::string::npos) << err;
  EXPECT_NE(err.find("memory limit"), std::string::npos) << err;
#endif
}

TEST_F(InputSafety, FilterRefusesBrokenOffsets)
{
  vtkSmartPointer<vtkPolyData> box = itaotest::Box(
    std::vector<double>{ -1, -1, -1 }.data(), std::vector<double>{ 1, 1, 1 }.data(), 2);
  const vtkIdType n = box->GetPolys()->GetNumberOfCells();
  const vtkIdType size = box->GetPolys()->GetNumberOfConnectivityIds();
  for (vtkTypeInt64 bad : { vtkTypeInt64(-2147483648LL), vtkTypeInt64(-1),
         vtkTypeInt64(size + 5), vtkTypeInt64(2) })
  {
    vtkNew<vtkTypeInt64Array> offsets, conn;
    for (vtkIdType i = 0; i <= n; ++i)
      offsets->InsertNextValue(box->GetPolys()->GetOffsetsArray()->GetComponent(i, 0));
    for (vtkIdType i = 0; i < size; ++i)
      conn->InsertNextValue(box->GetPolys()->GetConnectivityArray()->GetComponent(i, 0));
    offsets->SetValue(n / 2, bad); // 2: below the offset before it
    vtkNew<vtkCellArray> broken;
    broken->SetData(offsets, conn);
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(box->GetPoints());
    pd->SetPolys(broken);
    auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 0, 32);
    std::string first;
    vtkNew<vtkCallbackCommand> cb;
    cb->SetClientData(&first);
    cb->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* s = static_cast<std::string*>(cd);
      if (s->empty())
        *s = static_cast<const char*>(data);
    });
    f->AddObserver(vtkCommand::ErrorEvent, cb);
    f->SetInputData(pd);
    f->Update();
    EXPECT_NE(first.find("broken offsets"), std::string::npos) << bad << ": " << first;
    EXPECT_EQ(f->GetOutput()->GetCellData()->GetArray("PMI"), nullptr);
  }
}

TEST_F(InputSafety, FilterRefusesArraysOfTheWrongSize)
{
  vtkSmartPointer<vtkPolyData> box = itaotest::Box(
    std::vector<double>{ -1, -1, -1 }.data(), std::vector<double>{ 1, 1, 1 }.data(), 2);
  vtkNew<vtkFloatArray> shortArray;
  shortArray->SetName("Short");
  shortArray->SetNumberOfTuples(box->GetNumberOfPoints() - 1);
  shortArray->FillValue(1.0f);
  box->GetPointData()->AddArray(shortArray);
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 0, 32);
  std::string first;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&first);
  cb->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
    auto* s = static_cast<std::string*>(cd);
    if (s->empty())
      *s = static_cast<const char*>(data);
  });
  f->AddObserver(vtkCommand::ErrorEvent, cb);
  f->SetInputData(box);
  f->Update();
  EXPECT_NE(first.find("point array 'Short' has " + std::to_string(box->GetNumberOfPoints() - 1)),
    std::string::npos) << first;
}

TEST_F(InputSafety, PicturesOfAMeshWithABadPointId)
{
  // Three triangles and a quad whose last id is past the points: the filter
  // skips the quad; every picture mode pictures the rest.
  Write("badid.vtk", Polygons("3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3 9\n", 4, 17));
  for (const std::string mode : { "", "--toon 3", "--png-cells", "--png-wireframe" })
  {
    const std::string png = Path("badid" + std::to_string(mode.size()) + ".png");
    std::remove(png.c_str());
    std::string err;
    EXPECT_EQ(Itao(Path("badid.vtk") + " -o " + Path("badid.vtp") + " --png " + png +
                  " --png-size 64 " + mode + Fast,
                err),
      0)
      << mode << ": " << err;
    cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << png;
    // The background is (82, 87, 110) in RGB; the mesh covers some pixels.
    int mesh = 0;
    for (int j = 0; j < img.rows; ++j)
      for (int i = 0; i < img.cols; ++i)
      {
        const cv::Vec3b p = img.at<cv::Vec3b>(j, i);
        mesh += std::abs(p[2] - 82) + std::abs(p[1] - 87) + std::abs(p[0] - 110) > 6;
      }
    EXPECT_GT(mesh, 64) << mode;
  }
}

std::vector<unsigned char> Encode(const char* ext, int w, int h)
{
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(40, 120, 200));
  std::vector<unsigned char> buf;
  cv::imencode(ext, img, buf);
  return buf;
}

TEST_F(InputSafety, TextureSizeLimitBeforeDecoding)
{
  // A PNG header that declares 32768 x 32768 (1 GB of pixels) in 57 bytes.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR\0\0\x80\0\0\0\x80\0\x08\x02\0\0\0\0\0\0\0", 25);
  png += std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  Write("huge.png", png);
  itao::EnvironmentTexture t;
  std::string why;
  EXPECT_FALSE(t.Load(Path("huge.png"), itao::TextureMapping::Equirectangular, 4, why));
  EXPECT_NE(why.find("32768 x 32768"), std::string::npos) << why;
  EXPECT_NE(why.find("ITAO_MAX_IMAGE_PIXELS"), std::string::npos) << why;
  // Every format's header is read: 64 x 32 passes the default limit and
  // fails a limit of 1000 pixels.
  for (const char* ext : { ".png", ".jpg", ".bmp", ".tif" })
  {
    const std::vector<unsigned char> b = Encode(ext, 64, 32);
    const std::string f = Path(std::string("small") + ext);
    std::ofstream(f, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
    EXPECT_TRUE(t.Load(f, itao::TextureMapping::Equirectangular, 4, why)) << ext << ": " << why;
    setenv("ITAO_MAX_IMAGE_PIXELS", "1000", 1);
    EXPECT_FALSE(t.Load(f, itao::TextureMapping::Equirectangular, 4, why)) << ext;
    EXPECT_NE(why.find("declares 64 x 32"), std::string::npos) << ext << ": " << why;
    unsetenv("ITAO_MAX_IMAGE_PIXELS");
  }
  // Through itao: one line, exit 1.
  Write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  std::string err;
  EXPECT_EQ(Itao(Path("tet.obj") + " -o " + Path("tet.vtp") + " --texture " + Path("huge.png") + Fast, err), 1);
  EXPECT_TRUE(OneLine(err)) << err;
  EXPECT_NE(err.find("ITAO_MAX_IMAGE_PIXELS"), std::string::npos) << err;
}

TEST_F(InputSafety, TruncatedJPEGWithEndMarkerIsRefused)
{
  cv::Mat img(128, 256, CV_8UC3);
  cv::randu(img, cv::Scalar(0, 0, 0), cv::Scalar(255, 255, 255));
  std::vector<unsigned char> b;
  cv::imencode(".jpg", img, b);
  const std::string whole = Path("whole.jpg"), cut = Path("cut.jpg");
  std::ofstream(whole, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  b.resize(b.size() / 2);
  b.push_back(0xff);
  b.push_back(0xd9);
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  itao::EnvironmentTexture t;
  std::string why;
  EXPECT_TRUE(t.Load(whole, itao::TextureMapping::Equirectangular, 4, why)) << why;
  EXPECT_FALSE(t.Load(cut, itao::TextureMapping::Equirectangular, 4, why));
  EXPECT_NE(why.find("corrupt or truncated JPEG"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
}

} // namespace
