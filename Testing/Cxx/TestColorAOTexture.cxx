// Colour AO, VTK-free part: the environment texture (both mappings, every up
// axis, file formats and bad files), the per-channel sums of the channel, and
// the viewpoint colours from coloured points.
#include "ITAOColorTestImages.h"

#include "itaoChannel.h"
#include "itaoColorAO.h"
#include "itaoTexture.h"
#include "itaoTypes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace
{
const std::string Out = ITAO_TEST_OUTPUT_DIR;

class Texture : public ::testing::Test
{
protected:
  void SetUp() override { std::system(("mkdir -p " + Out).c_str()); }
};
}

// Equirectangular and CubeMap images of the same analytic environment give the
// same c(v) to 1/255 at the 642 viewpoints (and at 2000 random directions), and
// both match the environment itself to 1/255, for every up axis. 16-bit PNGs,
// so that the comparison measures the mappings, not 8-bit rounding.
TEST_F(Texture, EquirectangularAndCubeMapAgree)
{
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(3, dirs, tris);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int n = 0; n < 2000; ++n)
  {
    const double x = g(rng), y = g(rng), z = g(rng), r = std::sqrt(x * x + y * y + z * z);
    dirs.insert(dirs.end(), { x / r, y / r, z / r });
  }
  for (int up = 0; up < 6; ++up)
  {
    const std::string eq = Out + "/env-equirect-" + std::to_string(up) + ".png";
    const std::string cube = Out + "/env-cube-" + std::to_string(up) + ".png";
    ASSERT_TRUE(itaotest::Write16(eq, itaotest::EquirectangularImage(up, 256, 128)));
    ASSERT_TRUE(itaotest::Write16(cube, itaotest::CubeCrossImage(up, 64)));
    itao::EnvironmentTexture te, tc;
    std::string error;
    ASSERT_TRUE(te.Load(eq, itao::TextureMapping::Equirectangular, up, error)) << error;
    ASSERT_TRUE(tc.Load(cube, itao::TextureMapping::CubeMap, up, error)) << error;
    const std::vector<double> ce = te.SampleDirections(dirs), cc = tc.SampleDirections(dirs);
    ASSERT_EQ(ce.size(), dirs.size());
    double maxCross = 0, maxTruth = 0;
    for (std::size_t v = 0; v < dirs.size(); v += 3)
    {
      double truth[3];
      itaotest::Environment(&dirs[v], truth);
      for (int k = 0; k < 3; ++k)
      {
        maxCross = std::max(maxCross, std::fabs(ce[v + k] - cc[v + k]));
        maxTruth = std::max(maxTruth, std::max(std::fabs(ce[v + k] - truth[k]), std::fabs(cc[v + k] - truth[k])));
      }
    }
    std::printf("up axis %d: max |equirect - cube| = %.2e, max |map - environment| = %.2e\n", up,
      maxCross, maxTruth);
    EXPECT_LE(maxCross, 1.0 / 255.0) << "up axis " << up;
    EXPECT_LE(maxTruth, 1.0 / 255.0) << "up axis " << up;
  }
}

// The frame and orientation: with the red-over-blue map, up axis +Z makes +Z
// red and -Z blue; up axis -Y makes -Y red. Longitude 0 (the centre column)
// is direction A (+X for up +Z).
TEST_F(Texture, UpAxisAndLongitude)
{
  const std::string f = Out + "/red-blue.png";
  ASSERT_TRUE(itaotest::WriteRedBlue(f, 64, 32));
  itao::EnvironmentTexture t;
  std::string error;
  ASSERT_TRUE(t.Load(f, itao::TextureMapping::Equirectangular, 4, error)) << error;
  double c[3];
  const double pz[3] = { 0, 0, 1 }, mz[3] = { 0, 0, -1 }, my[3] = { 0, -1, 0 };
  t.Sample(pz, c);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  EXPECT_DOUBLE_EQ(c[2], 0.0);
  t.Sample(mz, c);
  EXPECT_DOUBLE_EQ(c[0], 0.0);
  EXPECT_DOUBLE_EQ(c[2], 1.0);
  ASSERT_TRUE(t.Load(f, itao::TextureMapping::Equirectangular, 3, error)) << error;
  t.Sample(my, c);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  t.Sample(pz, c); // on the horizon of -Y: half way between the two rows
  EXPECT_NEAR(c[0], 0.5, 1e-12);
  EXPECT_NEAR(c[2], 0.5, 1e-12);

  // A map whose left half is black and right half white: longitude > 0 (towards
  // +B = +Y for up +Z) is white.
  const std::string lr = Out + "/left-right.png";
  cv::Mat img(32, 64, CV_8UC1, cv::Scalar(0));
  img(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(255));
  ASSERT_TRUE(cv::imwrite(lr, img));
  ASSERT_TRUE(t.Load(lr, itao::TextureMapping::Equirectangular, 4, error)) << error;
  const double py[3] = { 0, 1, 0 };
  t.Sample(py, c);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  t.Sample(my, c);
  EXPECT_DOUBLE_EQ(c[1], 0.0);
}

// Formats: 8-bit grey BMP, 8-bit RGBA PNG (alpha ignored), 16-bit grey TIFF,
// JPEG; the values are the pixel values over the type's maximum.
TEST_F(Texture, FormatsAndDepths)
{
  itao::EnvironmentTexture t;
  std::string error;
  double c[3];
  const double d[3] = { 0.3, -0.2, 0.9 };

  const std::string bmp = Out + "/grey.bmp";
  ASSERT_TRUE(cv::imwrite(bmp, cv::Mat(16, 32, CV_8UC1, cv::Scalar(51))));
  ASSERT_TRUE(t.Load(bmp, itao::TextureMapping::Equirectangular, 4, error)) << error;
  t.Sample(d, c);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(c[k], 51.0 / 255.0, 1e-7);

  const std::string rgba = Out + "/rgba.png";
  ASSERT_TRUE(cv::imwrite(rgba, cv::Mat(16, 32, CV_8UC4, cv::Scalar(30, 20, 10, 0)))); // B G R A
  ASSERT_TRUE(t.Load(rgba, itao::TextureMapping::Equirectangular, 4, error)) << error;
  t.Sample(d, c);
  EXPECT_NEAR(c[0], 10.0 / 255.0, 1e-7);
  EXPECT_NEAR(c[1], 20.0 / 255.0, 1e-7);
  EXPECT_NEAR(c[2], 30.0 / 255.0, 1e-7);

  const std::string tif = Out + "/grey16.tif";
  ASSERT_TRUE(cv::imwrite(tif, cv::Mat(16, 32, CV_16UC1, cv::Scalar(40000))));
  ASSERT_TRUE(t.Load(tif, itao::TextureMapping::Equirectangular, 4, error)) << error;
  t.Sample(d, c);
  EXPECT_NEAR(c[1], 40000.0 / 65535.0, 1e-7);

  const std::string jpg = Out + "/uniform.jpg";
  ASSERT_TRUE(itaotest::WriteUniform(jpg, 32, 16, 200, 100, 50));
  ASSERT_TRUE(t.Load(jpg, itao::TextureMapping::Equirectangular, 4, error)) << error;
  t.Sample(d, c);
  EXPECT_NEAR(c[0], 200.0 / 255.0, 3.0 / 255.0); // JPEG is lossy
  EXPECT_NEAR(c[2], 50.0 / 255.0, 3.0 / 255.0);
}

// Bad files: false, an error naming the file and the reason, an empty texture.
TEST_F(Texture, BadFiles)
{
  const auto bad = itaotest::WriteBadFiles(Out);
  const char* reasons[4] = { "no such file", "empty", "truncated", "not a PNG, JPEG, TIFF or BMP" };
  for (int i = 0; i < 4; ++i)
  {
    itao::EnvironmentTexture t;
    std::string error;
    EXPECT_FALSE(t.Load(bad[i], itao::TextureMapping::Equirectangular, 4, error)) << bad[i];
    EXPECT_NE(error.find(bad[i]), std::string::npos) << error;
    EXPECT_NE(error.find(reasons[i]), std::string::npos) << error;
    EXPECT_FALSE(t.IsValid());
  }
  // A PNG cut inside its last chunk (the IEND), and one with garbage image data.
  const std::string good = Out + "/good.png";
  ASSERT_TRUE(itaotest::WriteUniform(good, 64, 32, 1, 2, 3));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = Out + "/cut.png", garbage = Out + "/garbage.png";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 4);
  std::string g = bytes;
  for (std::size_t k = 41; k + 16 < g.size(); ++k)
    g[k] = static_cast<char>(0x5a); // IDAT contents (after the 33-byte header and IDAT's 8)
  std::ofstream(garbage, std::ios::binary) << g;
  itao::EnvironmentTexture t;
  std::string error;
  EXPECT_FALSE(t.Load(cut, itao::TextureMapping::Equirectangular, 4, error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  EXPECT_FALSE(t.Load(garbage, itao::TextureMapping::Equirectangular, 4, error));
  EXPECT_NE(error.find(garbage), std::string::npos) << error;
  EXPECT_NE(error.find("corrupt"), std::string::npos) << error;
  std::printf("garbage PNG: %s\n", error.c_str());
  // A cube map that is not a 4:3 cross.
  EXPECT_FALSE(t.Load(good, itao::TextureMapping::CubeMap, 4, error));
  EXPECT_NE(error.find("4 faces wide and 3 high"), std::string::npos) << error;
}

namespace
{
/// A random sparse channel: `nv` views over `nc` cells.
std::vector<itao::ViewHistogram> RandomViews(std::size_t nc, std::size_t nv, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<itao::ViewHistogram> views(nv);
  for (auto& h : views)
  {
    for (uint32_t o = 0; o < nc; ++o)
    {
      if (u(rng) < 0.6)
      {
        h.Cells.push_back(o);
        h.Areas.push_back(0.01 + u(rng));
        h.Total += h.Areas.back();
      }
    }
  }
  return views;
}
}

// The channel's colour sums against a direct evaluation of
// I_a(o) = sum_v p(v|o) log2(p(v|o)/p(v)) (1 - c_a(v)), and the two identities:
// c = 0 gives PMI in every channel, and a uniform colour gives (1 - c_a) PMI.
TEST(ColorChannel, SumsMatchTheDefinition)
{
  const std::size_t nc = 40, nv = 30;
  const auto views = RandomViews(nc, nv, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> colors(3 * nv), weights(nv);
  for (auto& c : colors)
    c = u(rng);
  for (auto& w : weights)
    w = 0.1 + u(rng);

  itao::InformationChannel ch;
  ch.Initialize(nc, nv);
  ASSERT_FALSE(ch.SetViewColors(std::vector<double>(3 * nv - 1, 0.0)));
  ASSERT_TRUE(ch.SetViewColors(colors));
  for (std::size_t v = 0; v < nv; ++v)
    ch.AddView(v, weights[v], views[v]);
  ch.FinishCells();
  const auto& info = ch.GetColorInformation();
  ASSERT_EQ(info.size(), 3 * nc);

  // Direct: dense p(o|v), p(v), p(o), then the sum over v.
  double W = 0;
  for (double w : weights)
    W += w;
  std::vector<double> pov(nc * nv, 0.0), po(nc, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
    for (std::size_t k = 0; k < views[v].Cells.size(); ++k)
      pov[views[v].Cells[k] * nv + v] = views[v].Areas[k] / views[v].Total;
  for (std::size_t o = 0; o < nc; ++o)
    for (std::size_t v = 0; v < nv; ++v)
      po[o] += weights[v] / W * pov[o * nv + v];
  for (std::size_t o = 0; o < nc; ++o)
  {
    for (int a = 0; a < 3; ++a)
    {
      double direct = 0;
      for (std::size_t v = 0; v < nv; ++v)
      {
        const double pv = weights[v] / W, p = pov[o * nv + v];
        if (p > 0)
        {
          const double pvo = pv * p / po[o];
          direct += pvo * std::log2(pvo / pv) * (1.0 - colors[3 * v + a]);
        }
      }
      EXPECT_NEAR(info[3 * o + a], direct, 1e-12) << "cell " << o << " channel " << a;
    }
  }

  // c = 0: PMI in every channel; uniform c: (1 - c_a) PMI.
  const double uc[3] = { 0.25, 0.6, 1.0 };
  for (int mode = 0; mode < 2; ++mode)
  {
    std::vector<double> cv(3 * nv);
    for (std::size_t v = 0; v < nv; ++v)
      for (int a = 0; a < 3; ++a)
        cv[3 * v + a] = mode == 0 ? 0.0 : uc[a];
    itao::InformationChannel c2;
    c2.Initialize(nc, nv);
    ASSERT_TRUE(c2.SetViewColors(cv));
    for (std::size_t v = 0; v < nv; ++v)
      c2.AddView(v, weights[v], views[v]);
    c2.FinishCells();
    for (std::size_t o = 0; o < nc; ++o)
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(c2.GetColorInformation()[3 * o + a],
          (mode == 0 ? 1.0 : 1.0 - uc[a]) * c2.GetPMI()[o], 1e-12);
    // Initialize drops the colours: a rebuilt channel has none until set again.
    c2.Initialize(nc, nv);
    EXPECT_FALSE(c2.HasViewColors());
  }
}

// The common scale: grey input gives NormalizeToAmbientOcclusion in every
// channel exactly (any clip); a flat channel is flat; one affine map for all.
TEST(ColorChannel, CommonScale)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  const std::size_t nc = 500;
  std::vector<double> pmi(nc), grey(3 * nc), tinted(3 * nc);
  for (std::size_t o = 0; o < nc; ++o)
  {
    pmi[o] = o == 7 ? std::nan("") : u(rng);
    for (int a = 0; a < 3; ++a)
    {
      grey[3 * o + a] = pmi[o];
      tinted[3 * o + a] = pmi[o] * (a == 0 ? 0.5 : a == 1 ? 1.0 : 0.0);
    }
  }
  for (double clip : { 0.0, 2.0, 10.0 })
  {
    const auto ao = itao::NormalizeToAmbientOcclusion(pmi, clip);
    const auto cao = itao::NormalizeColorToAmbientOcclusion(grey, clip);
    for (std::size_t o = 0; o < nc; ++o)
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(cao[3 * o + a], ao[o]) << "clip " << clip;
  }
  // Tinted, clip 0: lo = min(0.5 min, min, 0) = 0, hi = max PMI: G is InformationAO,
  // B (I = 0) is 1, R = 1 - (1 - G)/2.
  const auto ao = itao::NormalizeToAmbientOcclusion(pmi, 0.0);
  const auto cao = itao::NormalizeColorToAmbientOcclusion(tinted, 0.0);
  double lo = 1e300, hi = -1e300;
  for (double x : pmi)
    if (std::isfinite(x))
      lo = std::min(lo, x), hi = std::max(hi, x);
  for (std::size_t o = 0; o < nc; ++o)
  {
    if (!std::isfinite(pmi[o]))
    {
      EXPECT_EQ(cao[3 * o], 0.0f);
      continue;
    }
    EXPECT_NEAR(cao[3 * o + 1], 1.0 - pmi[o] / hi, 1e-6);
    EXPECT_NEAR(cao[3 * o + 0], 1.0 - 0.5 * pmi[o] / hi, 1e-6);
    EXPECT_EQ(cao[3 * o + 2], 1.0f);
  }
  (void)ao;
  (void)lo;
}

// Viewpoint colours from coloured points: a point goes to its nearest
// viewpoint (whatever its distance from the centre), a viewpoint takes the
// mean of its points, and one without points the colour of the nearest point.
TEST(ViewColors, FromPoints)
{
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(2, dirs, tris);
  const std::size_t nv = dirs.size() / 3;
  ASSERT_EQ(nv, 162u);

  // One point at every viewpoint, at distances 0.5..5: c(v) is its colour exactly.
  std::vector<double> points, rgb, c;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const double r = 0.5 + 4.5 * double(v) / double(nv);
    for (int k = 0; k < 3; ++k)
    {
      points.push_back(r * dirs[3 * v + k]);
      rgb.push_back(double((v * 7 + 3 * k) % 11) / 10.0);
    }
  }
  std::string error;
  ASSERT_TRUE(itao::ViewColorsFromPoints(dirs, points, rgb, c, error)) << error;
  EXPECT_EQ(c, rgb);

  // Two points near viewpoint 5 (tilted a little towards different
  // neighbours): their mean there. Every other viewpoint takes the colour of
  // the nearer of the two, by the angle (checked by brute force).
  auto tilted = [&](std::size_t v, std::size_t towards, double t) {
    std::vector<double> p(3);
    for (int k = 0; k < 3; ++k)
    {
      p[k] = 2.0 * ((1.0 - t) * dirs[3 * v + k] + t * dirs[3 * towards + k]);
    }
    return p;
  };
  const std::vector<double> a = tilted(5, 0, 0.05), b = tilted(5, 100, 0.05);
  points = a;
  points.insert(points.end(), b.begin(), b.end());
  rgb = { 1.0, 0.0, 0.25, 0.0, 1.0, 0.75 };
  ASSERT_EQ(itao::NearestDirection(dirs, a.data()), 5u);
  ASSERT_EQ(itao::NearestDirection(dirs, b.data()), 5u);
  ASSERT_TRUE(itao::ViewColorsFromPoints(dirs, points, rgb, c, error)) << error;
  ASSERT_EQ(c.size(), 3 * nv);
  EXPECT_EQ(c[15], 0.5);
  EXPECT_EQ(c[16], 0.5);
  EXPECT_EQ(c[17], 0.5);
  int fromA = 0, fromB = 0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (v == 5)
    {
      continue;
    }
    const double* d = &dirs[3 * v];
    auto cosine = [d](const std::vector<double>& p) {
      return (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]) /
        std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    };
    const bool nearA = cosine(a) >= cosine(b);
    fromA += nearA;
    fromB += !nearA;
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(c[3 * v + k], rgb[(nearA ? 0 : 3) + k]) << v;
    }
  }
  EXPECT_GT(fromA, 20);
  EXPECT_GT(fromB, 20);

  // Errors: no points, a point at the centre or not finite, a colour outside
  // [0, 1] or NaN, sizes that do not match. The output is left empty.
  const double nan = std::nan("");
  const std::vector<std::vector<double>> badPoints = { {}, { 0, 0, 0 }, { nan, 0, 1 },
    { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 } };
  const std::vector<std::vector<double>> badColours = { {}, { 0, 0, 0 }, { 0, 0, 0 },
    { 0, 1.5, 0 }, { 0, nan, 0 }, { 0, 0 } };
  for (std::size_t i = 0; i < badPoints.size(); ++i)
  {
    c.assign(3, 1.0);
    error.clear();
    EXPECT_FALSE(itao::ViewColorsFromPoints(dirs, badPoints[i], badColours[i], c, error)) << i;
    EXPECT_TRUE(c.empty()) << i;
    EXPECT_FALSE(error.empty()) << i;
  }
}
