// The itao program's shading options: --shade ARRAY (point or cell),
// --colormap, --shade-range, --model-texture, and --png showing the shaded
// colours; bad values and inputs are refused with a message and no output.
#include "ITAOTestUtilities.h"

#include "itaoShading.h"

#include "vtkDoubleArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

namespace
{
const std::string Out = ITAO_TEST_OUTPUT_DIR;
const std::string Fast = " --backend embree --subdivision 1 --resolution 64 -q";

class ShadingCLI : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::system(("mkdir -p " + Out).c_str());
    // The cup with a point array Temperature = 20 + 10 z and a cell array
    // Pressure = cell id mod 5.
    vtkSmartPointer<vtkPolyData> cup = itaotest::CupWithTemperature();
    vtkNew<vtkDoubleArray> pressure;
    pressure->SetName("Pressure");
    for (vtkIdType c = 0; c < cup->GetNumberOfCells(); ++c)
    {
      pressure->InsertNextValue(static_cast<double>(c % 5));
    }
    cup->GetCellData()->AddArray(pressure);
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(cup);
    w->SetFileName(this->Cup.c_str());
    ASSERT_EQ(w->Write(), 1);
  }

  int Run(const std::string& args, std::string& err)
  {
    return itaotest::RunItao(args, err, Out + "/shading-cli.err");
  }

  const std::string Cup = Out + "/shading-cup.vtp";
};

/// The share of the picture's pixels that are clearly coloured (not grey).
double ColouredShare(const std::string& png)
{
  cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  if (img.empty())
  {
    return -1;
  }
  int coloured = 0;
  for (int j = 0; j < img.rows; ++j)
  {
    for (int i = 0; i < img.cols; ++i)
    {
      const cv::Vec3b p = img.at<cv::Vec3b>(j, i);
      const int b = p[0], g = p[1], r = p[2];
      const bool background = std::abs(r - 82) <= 2 && std::abs(g - 87) <= 2 && std::abs(b - 110) <= 2;
      coloured += !background && std::max(r, std::max(g, b)) - std::min(r, std::min(g, b)) > 60;
    }
  }
  return double(coloured) / (img.rows * img.cols);
}
}

// --shade Temperature --colormap viridis --shade-range 20,30: ShadedScalar is
// viridis((T - 20) / 10, clamped) x AO per point, and --png shows colours.
TEST_F(ShadingCLI, PointArrayAndPicture)
{
  const std::string out = Out + "/shading-cli.vtp", png = Out + "/shading-cli.png";
  std::remove(png.c_str());
  std::string err;
  ASSERT_EQ(this->Run(this->Cup + " -o " + out + " --shade Temperature --colormap viridis "
                "--shade-range 20,30 --png " + png + " --png-size 200" + Fast, err), 0)
    << err;
  vtkSmartPointer<vtkPolyData> result = itaotest::ReadVTP(out);
  vtkUnsignedCharArray* rgb =
    vtkUnsignedCharArray::SafeDownCast(result->GetPointData()->GetArray("ShadedScalar"));
  ASSERT_NE(rgb, nullptr);
  vtkDataArray* ao = result->GetPointData()->GetArray("InformationAO");
  vtkDataArray* t = result->GetPointData()->GetArray("Temperature");
  ASSERT_NE(ao, nullptr);
  int maxDiff = 0;
  for (vtkIdType p = 0; p < result->GetNumberOfPoints(); ++p)
  {
    double c[3];
    itao::MapColor(itao::ColorMap::Viridis, (t->GetComponent(p, 0) - 20.0) / 10.0, c);
    for (int k = 0; k < 3; ++k)
    {
      const long expected = std::lround(255.0 * std::min(1.0, c[k] * ao->GetComponent(p, 0)));
      maxDiff = std::max(maxDiff, static_cast<int>(std::labs(expected - rgb->GetValue(3 * p + k))));
    }
  }
  EXPECT_EQ(maxDiff, 0);
  // The picture is the shaded colours (viridis: purple to yellow), not grey AO.
  EXPECT_GT(ColouredShare(png), 0.05);
}

// A cell array is found as a cell array (no point array of that name).
TEST_F(ShadingCLI, CellArray)
{
  const std::string out = Out + "/shading-cli-cells.vtp";
  std::string err;
  ASSERT_EQ(this->Run(this->Cup + " -o " + out + " --shade Pressure --colormap inferno" + Fast, err), 0)
    << err;
  vtkSmartPointer<vtkPolyData> result = itaotest::ReadVTP(out);
  vtkDataArray* rgb = result->GetPointData()->GetArray("ShadedScalar");
  ASSERT_NE(rgb, nullptr);
  EXPECT_EQ(rgb->GetNumberOfTuples(), result->GetNumberOfPoints());
  EXPECT_EQ(rgb->GetNumberOfComponents(), 3);
}

// --model-texture on Spot (OBJ texture coordinates): ShadedTexture, and the
// picture shows it.
TEST_F(ShadingCLI, ModelTexture)
{
  const std::string out = Out + "/shading-cli-spot.vtp", png = Out + "/shading-cli-spot.png";
  std::string err;
  ASSERT_EQ(this->Run(itaotest::DataFile("spot.obj") + " -o " + out + " --model-texture " +
                itaotest::DataFile("spot-texture.png") + " --png " + png + " --png-size 200" + Fast,
              err),
    0)
    << err;
  vtkSmartPointer<vtkPolyData> result = itaotest::ReadVTP(out);
  vtkUnsignedCharArray* rgb =
    vtkUnsignedCharArray::SafeDownCast(result->GetPointData()->GetArray("ShadedTexture"));
  ASSERT_NE(rgb, nullptr);
  // Cow patches: both dark and light points among the well exposed ones.
  vtkDataArray* ao = result->GetPointData()->GetArray("InformationAO");
  int dark = 0, light = 0;
  for (vtkIdType p = 0; p < result->GetNumberOfPoints(); ++p)
  {
    if (ao->GetComponent(p, 0) > 0.8)
    {
      dark += rgb->GetValue(3 * p) < 60;
      light += rgb->GetValue(3 * p) > 180;
    }
  }
  EXPECT_GT(dark, 100);
  EXPECT_GT(light, 100);
  EXPECT_TRUE(itaotest::FileExists(png));
}

// Bad options: an unknown array (the message lists the arrays there are), an
// unknown colour map, a bad range, --colormap without --shade, a missing
// texture, an input without texture coordinates. None writes the output.
TEST_F(ShadingCLI, Refusals)
{
  const std::string out = Out + "/shading-cli-refused.vtp";
  const struct
  {
    std::string Args;
    int Status;
    std::string Message;
  } cases[] = {
    { this->Cup + " --shade Humidity", 1,
      "no point or cell array 'Humidity' in the input (it has Temperature, GroupIds, Pressure)" },
    { this->Cup + " --shade Temperature --colormap jet", 2, "unknown colour map 'jet'" },
    { this->Cup + " --shade Temperature --shade-range 5", 2, "--shade-range needs LO,HI" },
    { this->Cup + " --shade Temperature --shade-range 3,1", 2, "--shade-range needs LO,HI" },
    { this->Cup + " --colormap viridis", 1, "--colormap and --shade-range need --shade ARRAY" },
    { this->Cup + " --model-texture /nonexistent/cow.png", 1,
      "'/nonexistent/cow.png': no such file" },
    { this->Cup + " --model-texture " + itaotest::DataFile("spot-texture.png"), 1,
      "the input has no texture coordinates" },
  };
  for (const auto& c : cases)
  {
    std::remove(out.c_str());
    std::string err;
    EXPECT_EQ(this->Run(c.Args + " -o " + out + Fast, err), c.Status) << c.Args << "\n" << err;
    EXPECT_NE(err.find(c.Message), std::string::npos) << c.Args << "\n" << err;
    EXPECT_FALSE(itaotest::FileExists(out)) << c.Args;
  }
}
