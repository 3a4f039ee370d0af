// Shading by the AO, VTK-free part (itaoShading): the colour maps against
// their published control points, the multiply by the AO and its rounding,
// NaN scalars, ranges, and the bilinear, repeating image lookup.
#include "itaoShading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace
{
struct Point
{
  double T, R, G, B;
};

void ExpectColor(itao::ColorMap map, const Point& p, double tolerance)
{
  double rgb[3];
  itao::MapColor(map, p.T, rgb);
  EXPECT_NEAR(rgb[0], p.R, tolerance) << itao::ColorMapName(map) << " at " << p.T;
  EXPECT_NEAR(rgb[1], p.G, tolerance) << itao::ColorMapName(map) << " at " << p.T;
  EXPECT_NEAR(rgb[2], p.B, tolerance) << itao::ColorMapName(map) << " at " << p.T;
}
}

// Moreland's Cool to Warm: his three control points (ParaView's preset).
TEST(ShadingColorMaps, CoolToWarmControlPoints)
{
  ExpectColor(itao::ColorMap::CoolToWarm, { 0.0, 0.23137254902, 0.298039215686, 0.752941176471 }, 1e-6);
  ExpectColor(itao::ColorMap::CoolToWarm, { 0.5, 0.865, 0.865, 0.865 }, 1e-6);
  ExpectColor(itao::ColorMap::CoolToWarm, { 1.0, 0.705882352941, 0.0156862745098, 0.149019607843 }, 1e-6);
  // Between them: bluish below the middle, reddish above (a diverging map).
  double lo[3], hi[3];
  itao::MapColor(itao::ColorMap::CoolToWarm, 0.25, lo);
  itao::MapColor(itao::ColorMap::CoolToWarm, 0.75, hi);
  EXPECT_GT(lo[2], lo[0] + 0.1);
  EXPECT_GT(hi[0], hi[2] + 0.1);
}

// matplotlib's published viridis and inferno data (_cm_listed.py): entries 0,
// 127, 128 and 255 of 256, at t = i / 255; t = 0.5 lies half-way between 127
// and 128.
TEST(ShadingColorMaps, ViridisAndInfernoPublishedData)
{
  const double v127[3] = { 0.128729, 0.563265, 0.551229 }, v128[3] = { 0.127568, 0.566949, 0.550556 };
  ExpectColor(itao::ColorMap::Viridis, { 0.0, 0.267004, 0.004874, 0.329415 }, 1e-6);
  ExpectColor(itao::ColorMap::Viridis, { 127 / 255.0, v127[0], v127[1], v127[2] }, 1e-6);
  ExpectColor(itao::ColorMap::Viridis, { 128 / 255.0, v128[0], v128[1], v128[2] }, 1e-6);
  ExpectColor(itao::ColorMap::Viridis,
    { 0.5, (v127[0] + v128[0]) / 2, (v127[1] + v128[1]) / 2, (v127[2] + v128[2]) / 2 }, 1e-6);
  ExpectColor(itao::ColorMap::Viridis, { 1.0, 0.993248, 0.906157, 0.143936 }, 1e-6);

  const double i127[3] = { 0.729909, 0.212759, 0.333861 }, i128[3] = { 0.735683, 0.215906, 0.330245 };
  ExpectColor(itao::ColorMap::Inferno, { 0.0, 0.001462, 0.000466, 0.013866 }, 1e-6);
  ExpectColor(itao::ColorMap::Inferno, { 127 / 255.0, i127[0], i127[1], i127[2] }, 1e-6);
  ExpectColor(itao::ColorMap::Inferno,
    { 0.5, (i127[0] + i128[0]) / 2, (i127[1] + i128[1]) / 2, (i127[2] + i128[2]) / 2 }, 1e-6);
  ExpectColor(itao::ColorMap::Inferno, { 1.0, 0.988362, 0.998364, 0.644924 }, 1e-6);
}

TEST(ShadingColorMaps, GrayscaleIsLinear)
{
  for (double t : { 0.0, 0.1, 0.5, 0.9, 1.0 })
  {
    ExpectColor(itao::ColorMap::Grayscale, { t, t, t, t }, 1e-12);
  }
}

// Outside [0, 1] the end colours (clamped); NaN and infinities the preset's NaN colour.
TEST(ShadingColorMaps, ClampAndNaN)
{
  ExpectColor(itao::ColorMap::Viridis, { -3.0, 0.267004, 0.004874, 0.329415 }, 1e-6);
  ExpectColor(itao::ColorMap::Viridis, { 7.0, 0.993248, 0.906157, 0.143936 }, 1e-6);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct
  {
    itao::ColorMap Map;
    double Color[3];
  } nanColors[] = { { itao::ColorMap::CoolToWarm, { 1, 1, 0 } },
    { itao::ColorMap::Viridis, { 1, 0, 0 } }, { itao::ColorMap::Inferno, { 0, 1, 0 } },
    { itao::ColorMap::Grayscale, { 1, 0, 0 } } };
  for (const auto& c : nanColors)
  {
    ExpectColor(c.Map, { nan, c.Color[0], c.Color[1], c.Color[2] }, 0.0);
    double rgb[3];
    itao::MapColor(c.Map, std::numeric_limits<double>::infinity(), rgb);
    EXPECT_EQ(rgb[0], c.Color[0]);
    EXPECT_EQ(rgb[1], c.Color[1]);
    EXPECT_EQ(rgb[2], c.Color[2]);
  }
}

TEST(ShadingColorMaps, Names)
{
  itao::ColorMap m = itao::ColorMap::Grayscale;
  EXPECT_TRUE(itao::ColorMapFromName("cool-to-warm", m));
  EXPECT_EQ(m, itao::ColorMap::CoolToWarm);
  EXPECT_TRUE(itao::ColorMapFromName("Viridis", m));
  EXPECT_EQ(m, itao::ColorMap::Viridis);
  EXPECT_TRUE(itao::ColorMapFromName("INFERNO", m));
  EXPECT_EQ(m, itao::ColorMap::Inferno);
  EXPECT_TRUE(itao::ColorMapFromName("greyscale", m));
  EXPECT_EQ(m, itao::ColorMap::Grayscale);
  EXPECT_FALSE(itao::ColorMapFromName("jet", m));
  EXPECT_EQ(m, itao::ColorMap::Grayscale);
  EXPECT_STREQ(itao::ColorMapName(itao::ColorMap::CoolToWarm), "Cool to Warm");
}

// AO = 1 gives the map's colour (rounded to 8 bits), AO = 0 black, AO = 0.5
// half of it; the range maps lo -> t = 0 and hi -> t = 1.
TEST(ShadingMultiply, ColourTimesAO)
{
  const std::vector<double> values = { 10.0, 20.0, 15.0, 20.0, 10.0, 15.0 };
  const std::vector<float> ao = { 1.0f, 1.0f, 1.0f, 0.0f, 0.0f, 0.5f };
  const std::vector<unsigned char> rgb =
    itao::ShadeScalars(values, ao, itao::ColorMap::Viridis, 10.0, 20.0);
  ASSERT_EQ(rgb.size(), 18u);
  const unsigned char lo[3] = { 68, 1, 84 };    // round(255 * (0.267004, 0.004874, 0.329415))
  const unsigned char hi[3] = { 253, 231, 37 }; // round(255 * (0.993248, 0.906157, 0.143936))
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(rgb[0 + k], lo[k]);
    EXPECT_EQ(rgb[3 + k], hi[k]);
    EXPECT_EQ(rgb[9 + k], 0);
    EXPECT_EQ(rgb[12 + k], 0);
    double mid[3];
    itao::MapColor(itao::ColorMap::Viridis, 0.5, mid);
    EXPECT_EQ(rgb[6 + k], std::lround(255.0 * mid[k]));
    EXPECT_EQ(rgb[15 + k], std::lround(255.0 * 0.5 * mid[k]));
  }
}

// A NaN scalar gets the NaN colour, shaded like the others; a non-finite AO
// counts as 0 and an AO outside [0, 1] is clamped.
TEST(ShadingMultiply, NaNScalarAndBadAO)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<unsigned char> rgb = itao::ShadeScalars({ nan, nan, 0.0, 1.0 },
    { 1.0f, 0.5f, std::numeric_limits<float>::quiet_NaN(), 2.0f }, itao::ColorMap::CoolToWarm,
    0.0, 1.0);
  ASSERT_EQ(rgb.size(), 12u);
  EXPECT_EQ(rgb[0], 255);
  EXPECT_EQ(rgb[1], 255);
  EXPECT_EQ(rgb[2], 0);
  EXPECT_EQ(rgb[3], 128); // round(127.5)
  EXPECT_EQ(rgb[4], 128);
  EXPECT_EQ(rgb[5], 0);
  EXPECT_EQ(rgb[6], 0);
  EXPECT_EQ(rgb[7], 0);
  EXPECT_EQ(rgb[8], 0);
  EXPECT_EQ(rgb[9], 180); // round(255 * 0.705882), AO 2 clamped to 1
  EXPECT_EQ(rgb[10], 4);
  EXPECT_EQ(rgb[11], 38);
}

// An empty range (a constant array) gives the middle colour; the finite range
// skips NaNs.
TEST(ShadingMultiply, Ranges)
{
  double lo = -1, hi = -1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(itao::FiniteRange({ nan, nan }, lo, hi));
  EXPECT_EQ(lo, -1);
  EXPECT_TRUE(itao::FiniteRange({ nan, 3.0, -2.0, std::numeric_limits<double>::infinity(), 1.0 }, lo, hi));
  EXPECT_EQ(lo, -2.0);
  EXPECT_EQ(hi, 3.0);
  const std::vector<double> c = itao::MapScalars({ 5.0, 5.0 }, itao::ColorMap::Grayscale, 5.0, 5.0);
  ASSERT_EQ(c.size(), 6u);
  for (double x : c)
  {
    EXPECT_EQ(x, 0.5);
  }
}

// A 2 x 2 image: texel centres at u, v = 1/4, 3/4 give the texels exactly (v
// up: the top row is v = 3/4), the centre their mean, and coordinates wrap.
TEST(ShadingTexture, BilinearRepeat)
{
  // Row 0 (top): red, green; row 1 (bottom): blue, white.
  const std::vector<float> image = { 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1 };
  const struct
  {
    double U, V, RGB[3];
  } cases[] = { { 0.25, 0.75, { 1, 0, 0 } }, { 0.75, 0.75, { 0, 1, 0 } },
    { 0.25, 0.25, { 0, 0, 1 } }, { 0.75, 0.25, { 1, 1, 1 } },
    { 0.5, 0.5, { 0.5, 0.5, 0.5 } }, { 1.25, -0.75, { 0, 0, 1 } },
    { 0.5, 0.75, { 0.5, 0.5, 0 } }, { 0.0, 0.75, { 0.5, 0.5, 0 } } };
  for (const auto& c : cases)
  {
    double rgb[3];
    itao::SampleImage(2, 2, image, c.U, c.V, rgb);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(rgb[k], c.RGB[k], 1e-12) << "u " << c.U << " v " << c.V;
    }
  }
  double rgb[3] = { 9, 9, 9 };
  itao::SampleImage(2, 2, image, std::numeric_limits<double>::quiet_NaN(), 0.5, rgb);
  EXPECT_EQ(rgb[0] + rgb[1] + rgb[2], 0.0);
  // Texel times AO: the texture path is ShadeColors of the sampled colours.
  std::vector<double> colours(6);
  itao::SampleImage(2, 2, image, 0.75, 0.25, &colours[0]);
  itao::SampleImage(2, 2, image, 0.25, 0.75, &colours[3]);
  const std::vector<unsigned char> shaded = itao::ShadeColors(colours, { 0.2f, 1.0f });
  const unsigned char expected[6] = { 51, 51, 51, 255, 0, 0 };
  for (int k = 0; k < 6; ++k)
  {
    EXPECT_EQ(shaded[k], expected[k]);
  }
}
