// Test 8: the itao program: files and exit codes, good and bad input.
#include "ITAOTestUtilities.h"
#include "itaoStatistics.h"
#include "itaoGPUProbe.h"

#include "vtkFieldData.h"
#include "vtkStringArray.h"
#include "vtkXMLPolyDataReader.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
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
  return itaotest::RunItao(args, err, Out + "/stderr.txt");
}

using itaotest::ReadVTP;

class CLI : public ::testing::Test
{
protected:
  void SetUp() override { std::system(("mkdir -p " + Out).c_str()); }
};
}

TEST_F(CLI, WritesTheResultAndAPicture)
{
  const std::string vtp = Out + "/cup.vtp", png = Out + "/cup.png", ply = Out + "/cup.ply";
  std::remove(vtp.c_str());
  std::remove(png.c_str());
  std::string err;
  ASSERT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --png " + png +
                  " --png-size 200 --subdivision 2 --resolution 128",
              err),
    0)
    << err;
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(vtp.c_str());
  r->Update();
  vtkPolyData* pd = r->GetOutput();
  EXPECT_EQ(pd->GetNumberOfCells(), 6144);
  const auto ao = itaotest::CellArray(pd, "InformationAO");
  ASSERT_EQ(ao.size(), 6144u);
  EXPECT_EQ(itaotest::PointArray(pd, "InformationAO").size(),
    static_cast<std::size_t>(pd->GetNumberOfPoints()));
  EXPECT_GT(itaotest::FieldValue(pd, "MutualInformation"), 0.0);

  // The picture shows the mesh: background (ParaView's 0.32, 0.34, 0.43) at the
  // corner, grey shades (r = g = b) from white to dark inside.
  cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 200);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(110, 87, 82)); // BGR
  double minV, maxV;
  cv::Mat grey;
  cv::extractChannel(img, grey, 1);
  cv::minMaxLoc(grey, &minV, &maxV);
  EXPECT_LT(minV, 150) << "no dark (occluded) pixels";
  EXPECT_GT(maxV, 240) << "no bright (exposed) pixels";
  cv::Mat channels[3];
  cv::split(img, channels);
  const cv::Mat mesh = (channels[0] == channels[1]) & (channels[1] == channels[2]);
  const double covered = cv::countNonZero(mesh) / double(mesh.total());
  EXPECT_GT(covered, 0.1);

  // PLY: grey per-vertex colour and quality, readable back.
  ASSERT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + ply + " -q --subdivision 1 --resolution 64",
              err),
    0)
    << err;
  std::ifstream in(ply, std::ios::binary);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "ply");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("property float quality"), std::string::npos);
  EXPECT_NE(all.find("element face 6144"), std::string::npos);
}

TEST_F(CLI, BadInputExitsNonZeroAndWritesNothing)
{
  const std::string vtp = Out + "/bad.vtp";
  const std::string empty = Out + "/empty.obj", text = Out + "/notamesh.obj",
                    nopoly = Out + "/points.obj";
  std::ofstream(empty).close();
  std::ofstream(text) << "This is a shopping list, not a mesh.\nmilk\neggs\n";
  std::ofstream(nopoly) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case
  {
    std::string input, expect;
  };
  const Case cases[] = { { Out + "/missing.obj", "no such file" }, { empty, "empty" },
    { text, "no polygons" }, { nopoly, "no polygons" } };
  for (const auto& c : cases)
  {
    std::remove(vtp.c_str());
    std::string err;
    const int code = Itao(c.input + " -o " + vtp, err);
    EXPECT_NE(code, 0) << c.input;
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.input << ": " << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "one-line reason expected: " << err;
    EXPECT_FALSE(Exists(vtp)) << c.input;
  }
  std::string err;
  EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + Out + "/x.stl", err), 1);
  EXPECT_NE(err.find(".vtp, .vtk or .ply"), std::string::npos);
  EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + vtp + " --backend nonsense", err), 2);
  // An output that cannot be written (its folder does not exist).
  EXPECT_EQ(Itao(itaotest::DataFile("cup.obj") + " -o " + Out + "/no/such/folder/x.vtp --subdivision 0 --resolution 32", err), 1);
  EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
  EXPECT_FALSE(Exists(vtp));
}

// The options added with importance, saliency, classic AO and the viewpoint output.
TEST_F(CLI, ImportanceClassicAOAndViewpointOptions)
{
  const std::string vtp = Out + "/opts.vtp", views = Out + "/opts-views.vtp",
                    weights = Out + "/weights.txt";
  const std::string base = itaotest::DataFile("cup.obj") + " -q --subdivision 1 --resolution 64 -o " + vtp;
  std::string err;

  // Best views + saliency + classic AO + the viewpoint sphere.
  ASSERT_EQ(Itao(base + " --importance best-views --best-views 2 --saliency --classic-ao "
                  "--classic-ao-samples 16 --viewpoints " + views,
              err),
    0)
    << err;
  auto out = ReadVTP(vtp);
  auto sphere = ReadVTP(views);
  EXPECT_EQ(itaotest::CellArray(out, "Saliency").size(), 6144u);
  const auto classic = itaotest::CellArray(out, "ClassicAO");
  ASSERT_EQ(classic.size(), 6144u);
  for (double c : classic)
  {
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
  }
  ASSERT_EQ(sphere->GetNumberOfPoints(), 42);
  const auto rank = itaotest::PointArray(sphere, "BestViewRank");
  ASSERT_EQ(rank.size(), 42u);
  EXPECT_EQ(std::count(rank.begin(), rank.end(), 1.0), 1);
  EXPECT_EQ(std::count(rank.begin(), rank.end(), 2.0), 1);
  const auto pv = itaotest::PointArray(sphere, "ViewpointProbability");
  double sum = 0.0;
  for (double p : pv)
  {
    sum += p;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);

  // Custom weights from a file: all on viewpoint 0.
  {
    std::ofstream w(weights);
    for (int v = 0; v < 42; ++v)
    {
      w << (v == 0 ? 1.0 : 0.0) << "\n";
    }
  }
  ASSERT_EQ(Itao(base + " --importance custom --weights " + weights + " --viewpoints " + views, err), 0)
    << err;
  const auto pv1 = itaotest::PointArray(ReadVTP(views), "ViewpointProbability");
  EXPECT_DOUBLE_EQ(pv1[0], 1.0);
  // A wrong number of weights is an error with the reason, and nothing is written.
  std::ofstream(weights) << "1\n2\n";
  std::remove(vtp.c_str());
  EXPECT_EQ(Itao(base + " --importance custom --weights " + weights, err), 1);
  EXPECT_NE(err.find("42"), std::string::npos) << err;
  EXPECT_FALSE(Exists(vtp));
}

// --area-estimator: both estimators run and agree on the cup's PMI; a wrong
// name is a usage error that writes nothing.
TEST_F(CLI, AreaEstimatorOption)
{
  const std::string analytic = Out + "/est-analytic.vtp", pixels = Out + "/est-pixels.vtp";
  const std::string base =
    itaotest::DataFile("cup.obj") + " -q --subdivision 2 --resolution 128 --backend embree -o ";
  std::string err;
  ASSERT_EQ(Itao(base + analytic, err), 0) << err;
  ASSERT_EQ(Itao(base + pixels + " --area-estimator pixels", err), 0) << err;
  const auto pa = itaotest::CellArray(ReadVTP(analytic), "PMI");
  const auto pp = itaotest::CellArray(ReadVTP(pixels), "PMI");
  ASSERT_EQ(pa.size(), 6144u);
  ASSERT_EQ(pp.size(), 6144u);
  EXPECT_NE(pa, pp) << "the option changed nothing";
  const double r = itao::PearsonCorrelation(pa, pp);
  std::printf("cup PMI, analytic vs pixels at 128^2: r = %.4f\n", r);
  EXPECT_GT(r, 0.9);
  // The explicit default gives the default's result.
  ASSERT_EQ(Itao(base + pixels + " --area-estimator analytic", err), 0) << err;
  const auto again = itaotest::CellArray(ReadVTP(pixels), "PMI");
  ASSERT_EQ(again.size(), pa.size());
  for (std::size_t c = 0; c < pa.size(); ++c)
  {
    EXPECT_TRUE(again[c] == pa[c] || (std::isnan(again[c]) && std::isnan(pa[c]))) << c;
  }

  std::remove(pixels.c_str());
  EXPECT_EQ(Itao(base + pixels + " --area-estimator exact", err), 2);
  EXPECT_NE(err.find("unknown area estimator 'exact' (analytic, pixels)"), std::string::npos)
    << err;
  EXPECT_FALSE(Exists(pixels));
}

// --backend auto (the default) runs EGL on a hardware GPU, Embree otherwise:
// the summary line and the field data name the backend that ran, never
// "Auto"; --backend osmesa stays OSMesa.
TEST_F(CLI, AutoBackendNamesTheBackendThatRan)
{
  const itao::GPUProbeResult& probe = itao::CachedGPUProbe();
  const std::string expected = probe.HardwareGPU ? "EGL" : "Embree";
  if (probe.Renderer.empty() || itao::IsSoftwareRenderer(probe.Renderer))
  {
    EXPECT_EQ(expected, "Embree") << "no hardware GPU here: auto must be Embree";
  }
  const std::string vtp = Out + "/auto.vtp", summary = Out + "/auto-stdout.txt";
  const std::string base = itaotest::DataFile("cup.obj") + " --subdivision 1 --resolution 64 -o " +
    vtp + " >" + summary;
  auto ran = [&](const std::string& options, std::string& line) {
    std::remove(vtp.c_str());
    std::string err;
    EXPECT_EQ(Itao(base + options, err), 0) << err;
    std::ifstream in(summary);
    std::getline(in, line);
    auto pd = ReadVTP(vtp);
    auto* names = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("Backend"));
    return names && names->GetNumberOfValues() > 0 ? names->GetValue(0) : std::string();
  };
  std::string line;
  EXPECT_EQ(ran("", line), expected);
  EXPECT_NE(line.find(" views, " + expected + ", "), std::string::npos) << line;
  EXPECT_EQ(ran(" --backend auto", line), expected);
  EXPECT_NE(line.find(" views, " + expected + ", "), std::string::npos) << line;
  EXPECT_EQ(ran(" --backend osmesa", line), "OSMesa");
  EXPECT_NE(line.find(" views, OSMesa, "), std::string::npos) << line;
}
