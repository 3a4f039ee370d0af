// itao --texture / --toon: a colour picture and ColorAO in the output; bad
// textures: exit status 1, one line naming the file, nothing written.
#include "ITAOColorTestImages.h"
#include "ITAOTestUtilities.h"

#include "vtkXMLPolyDataReader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>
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
}

TEST(ColorCLI, TextureAndToonPicture)
{
  std::system(("mkdir -p " + Out).c_str());
  const std::string tex = Out + "/cli-red-blue.png", vtp = Out + "/cli-colour.vtp",
                    png = Out + "/cli-colour.png";
  ASSERT_TRUE(itaotest::WriteRedBlue(tex, 64, 32));
  std::remove(vtp.c_str());
  std::remove(png.c_str());
  std::string err;
  ASSERT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --png " + png +
                  " --png-size 160 --subdivision 1 --resolution 64 -q --toon 3 --texture " + tex,
              err),
    0)
    << err;
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(vtp.c_str());
  r->Update();
  vtkDataArray* c = r->GetOutput()->GetPointData()->GetArray("ColorAO");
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
