// Test images for the colour AO tests: an analytic environment written as an
// equirectangular map and as a 4 x 3 cube cross, and files that are not good images.
#ifndef ITAOColorTestImages_h
#define ITAOColorTestImages_h

#include "itaoTexture.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace itaotest
{

/// A smooth environment colour in [0.05, 0.95]^3 of a unit world direction.
inline void Environment(const double d[3], double rgb[3])
{
  rgb[0] = 0.5 + 0.45 * d[2];
  rgb[1] = 0.5 + 0.3 * d[0] * d[1] + 0.15 * d[0];
  rgb[2] = 0.5 + 0.3 * std::sin(2.0 * d[0] + d[1]) * (0.5 + 0.5 * d[2]);
}

/// Writes `img` (CV_32FC3, RGB) as a 16-bit colour image (OpenCV wants BGR).
inline bool Write16(const std::string& file, const cv::Mat& img)
{
  cv::Mat bgr(img.rows, img.cols, CV_16UC3);
  for (int j = 0; j < img.rows; ++j)
  {
    for (int i = 0; i < img.cols; ++i)
    {
      const cv::Vec3f c = img.at<cv::Vec3f>(j, i);
      for (int k = 0; k < 3; ++k)
      {
        bgr.at<cv::Vec3w>(j, i)[2 - k] =
          static_cast<unsigned short>(std::lround(std::min(std::max(c[k], 0.0f), 1.0f) * 65535.0f));
      }
    }
  }
  return cv::imwrite(file, bgr);
}

/// World direction of a texel centre (i, j) of a width x height equirectangular map.
inline void EquirectangularDirection(
  int upAxis, int i, int j, int width, int height, double d[3])
{
  const double pi = 3.14159265358979323846;
  double A[3], B[3], U[3];
  itao::EnvironmentTexture::Frame(upAxis, A, B, U);
  const double lon = -pi + (i + 0.5) / width * 2 * pi;
  const double lat = pi / 2 - (j + 0.5) / height * pi;
  for (int k = 0; k < 3; ++k)
  {
    d[k] = std::cos(lat) * std::cos(lon) * A[k] + std::cos(lat) * std::sin(lon) * B[k] +
      std::sin(lat) * U[k];
  }
}

/// The environment as an equirectangular map.
inline cv::Mat EquirectangularImage(int upAxis, int width, int height)
{
  cv::Mat img(height, width, CV_32FC3);
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      double d[3], c[3];
      EquirectangularDirection(upAxis, i, j, width, height, d);
      Environment(d, c);
      img.at<cv::Vec3f>(j, i) = cv::Vec3f(float(c[0]), float(c[1]), float(c[2]));
    }
  }
  return img;
}

/**
 * The environment as a horizontal cross (face side F, image 4F x 3F), written
 * from the layout documented in itaoTexture.h, independently of its code:
 * middle row -B +A +B -A, +U above +A, -U below; on a face, s runs left to
 * right and t bottom to top, with +A: A + sB + tU, +B: B - sA + tU,
 * -A: -A - sB + tU, -B: -B + sA + tU, +U: U + sB - tA, -U: -U + sB + tA.
 * Texels outside the six faces stay black.
 */
inline cv::Mat CubeCrossImage(int upAxis, int F)
{
  double A[3], B[3], U[3];
  itao::EnvironmentTexture::Frame(upAxis, A, B, U);
  cv::Mat img(3 * F, 4 * F, CV_32FC3, cv::Scalar(0, 0, 0));
  const int col[6] = { 1, 2, 3, 0, 1, 1 }, row[6] = { 1, 1, 1, 1, 0, 2 };
  for (int face = 0; face < 6; ++face)
  {
    for (int j = 0; j < F; ++j)
    {
      for (int i = 0; i < F; ++i)
      {
        const double s = 2.0 * (i + 0.5) / F - 1.0, t = 1.0 - 2.0 * (j + 0.5) / F;
        double ca = 0, cb = 0, cu = 0; // coefficients of A, B, U
        switch (face)
        {
          case 0: ca = 1, cb = s, cu = t; break;
          case 1: ca = -s, cb = 1, cu = t; break;
          case 2: ca = -1, cb = -s, cu = t; break;
          case 3: ca = s, cb = -1, cu = t; break;
          case 4: ca = -t, cb = s, cu = 1; break;
          default: ca = t, cb = s, cu = -1; break;
        }
        double d[3], c[3];
        const double n = std::sqrt(ca * ca + cb * cb + cu * cu);
        for (int k = 0; k < 3; ++k)
        {
          d[k] = (ca * A[k] + cb * B[k] + cu * U[k]) / n;
        }
        Environment(d, c);
        img.at<cv::Vec3f>(row[face] * F + j, col[face] * F + i) =
          cv::Vec3f(float(c[0]), float(c[1]), float(c[2]));
      }
    }
  }
  return img;
}

/// An 8-bit image of one colour (r, g, b in 0..255).
inline bool WriteUniform(const std::string& file, int width, int height, int r, int g, int b)
{
  cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(b, g, r));
  return cv::imwrite(file, bgr);
}

/// Red (255, 0, 0) on the upper half (rows above the equator), blue below: an
/// equirectangular map that is red for directions with d.U > 0.
inline bool WriteRedBlue(const std::string& file, int width, int height)
{
  cv::Mat bgr(height, width, CV_8UC3, cv::Scalar(255, 0, 0));
  bgr(cv::Rect(0, 0, width, height / 2)).setTo(cv::Scalar(0, 0, 255));
  return cv::imwrite(file, bgr);
}

/// The bad files: returns their names (missing, zero-byte, truncated PNG, text as .png).
inline std::vector<std::string> WriteBadFiles(const std::string& dir)
{
  const std::string missing = dir + "/no-such-texture.png";
  std::remove(missing.c_str());
  const std::string empty = dir + "/empty.png";
  std::ofstream(empty, std::ios::binary | std::ios::trunc).close();
  const std::string good = dir + "/good-for-truncation.png";
  WriteUniform(good, 64, 32, 10, 200, 30);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = dir + "/truncated.png";
  std::ofstream(truncated, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  const std::string text = dir + "/text.png";
  std::ofstream(text, std::ios::trunc) << "this is a text file, not a picture\n";
  return { missing, empty, truncated, text };
}

} // namespace itaotest

#endif
