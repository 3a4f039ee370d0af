// itao --texture / --toon: a colour picture and ColorAO in the output; bad
// textures: exit status 1, one line naming the file, nothing written. Colours
// from a --weights file.
#include "ITAOColorTestImages.h"
#include "ITAOTestUtilities.h"

#include "vtkXMLPolyDataReader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>
#include <vector>
#include <sys/wait.h>

namespace
{
const std::string Out = ITAO_TEST_OUTPUT_DIR;

bool Exists(const std::string& f)
{
  return itaotest::FileExists(f);
}

/// Runs itao with `args`; returns its exit code and fills `err` with its stderr.
int Itao(const std::string& args, std::string& err)
{
  return itaotest::RunItao(args, err, Out + "/color-stderr.txt");
}

/// Removes `outputs`, then runs itao with `args` and expects it to succeed.
void ItaoSucceeds(const std::string& args, const std::vector<std::string>& outputs)
{
  for (const std::string& o : outputs)
  {
    std::remove(o.c_str());
  }
  std::string err;
  ASSERT_EQ(Itao(args, err), 0) << err;
}

using itaotest::ReadVTP;
}

TEST(ColorCLI, TextureAndToonPicture)
{
  std::system(("mkdir -p " + Out).c_str());
  const std::string tex = Out + "/cli-red-blue.png", vtp = Out + "/cli-colour.vtp",
                    png = Out + "/cli-colour.png";
  ASSERT_TRUE(itaotest::WriteRedBlue(tex, 64, 32));
  ItaoSucceeds(itaotest::DataFile("cup.obj") + " -o " + vtp + " --png " + png +
      " --png-size 160 --subdivision 1 --resolution 64 -q --toon 3 --texture " + tex,
    { vtp, png });
  vtkSmartPointer<vtkPolyData> result = ReadVTP(vtp);
  vtkDataArray* c = result->GetPointData()->GetArray("ColorAO");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->GetNumberOfComponents(), 3);
  // The picture is coloured: some mesh pixel has red and blue differing by
  // more than 40 levels (the background is (82, 87, 110)).
  cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 160);
  int coloured = 0;
  for (int j = 0; j < img.rows; ++j)
    for (int i = 0; i < img.cols; ++i)
    {
      const cv::Vec3b p = img.at<cv::Vec3b>(j, i); // B G R
      coloured += std::abs(int(p[2]) - int(p[0])) > 40;
    }
  EXPECT_GT(coloured, 100);
}

TEST(ColorCLI, BadTexturesFailWithOneLineAndWriteNothing)
{
  std::system(("mkdir -p " + Out).c_str());
  const auto bad = itaotest::WriteBadFiles(Out);
  const std::string vtp = Out + "/cli-bad.vtp", png = Out + "/cli-bad.png";
  for (const std::string& file : bad)
  {
    std::remove(vtp.c_str());
    std::remove(png.c_str());
    std::string err;
    EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --png " + png +
                    " --subdivision 1 --resolution 32 --texture " + file,
                err),
      1)
      << file;
    EXPECT_NE(err.find(file), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(Exists(vtp)) << file;
    EXPECT_FALSE(Exists(png)) << file;
  }
  std::string err;
  EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --texture-mapping sphere", err), 2);
}

// --weights with 'x y z w r g b' lines: the colours of the two directions +Z
// (red) and -Z (blue) give every viewpoint above the equator red and every one
// below blue (each takes its nearest point's colour), and the colour AO; a
// colour outside [0, 1] fails with the line named and nothing written.
TEST(ColorCLI, ColoursFromTheWeightsFile)
{
  std::system(("mkdir -p " + Out).c_str());
  const std::string weights = Out + "/cli-colour-weights.txt", vtp = Out + "/cli-weights.vtp",
                    views = Out + "/cli-weights-views.vtp";
  {
    std::ofstream w(weights);
    w << "# x y z importance r g b\n0 0 1  1  1 0 0\n0 0 -1  1  0 0 1\n";
  }
  ItaoSucceeds(itaotest::DataFile("cup.obj") + " -o " + vtp + " --viewpoints " + views +
      " --subdivision 1 --resolution 64 -q --weights " + weights,
    { vtp, views });
  vtkSmartPointer<vtkPolyData> result = ReadVTP(vtp);
  EXPECT_NE(result->GetPointData()->GetArray("ColorAO"), nullptr);
  vtkSmartPointer<vtkPolyData> vp = ReadVTP(views);
  vtkDataArray* c = vp->GetPointData()->GetArray("Color");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->GetNumberOfTuples(), 42);
  // The viewpoints sit at centre + distance * direction: their z against the
  // centre's (the cup's bounding-sphere centre, the mean of the 42 positions).
  double zc = 0.0;
  for (vtkIdType v = 0; v < 42; ++v)
    zc += vp->GetPoint(v)[2] / 42.0;
  int red = 0, blue = 0;
  for (vtkIdType v = 0; v < 42; ++v)
  {
    const double z = vp->GetPoint(v)[2] - zc;
    if (std::fabs(z) < 1e-6)
      continue; // on the equator: a tie, the first point (red)
    const bool up = z > 0;
    EXPECT_EQ(c->GetComponent(v, 0), up ? 1.0 : 0.0) << v;
    EXPECT_EQ(c->GetComponent(v, 1), 0.0) << v;
    EXPECT_EQ(c->GetComponent(v, 2), up ? 0.0 : 1.0) << v;
    red += up;
    blue += !up;
  }
  EXPECT_GT(red, 15);
  EXPECT_GT(blue, 15);

  {
    std::ofstream w(weights);
    w << "0 0 1  1  1 0 0\n0 0 -1  1  0 0 1.5\n";
  }
  std::remove(vtp.c_str());
  std::string err;
  EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --subdivision 1 --resolution 32 "
                "--weights " + weights, err),
    2);
  EXPECT_NE(err.find(weights + ":2:"), std::string::npos) << err;
  EXPECT_NE(err.find("[0, 1]"), std::string::npos) << err;
  EXPECT_FALSE(Exists(vtp));
}
