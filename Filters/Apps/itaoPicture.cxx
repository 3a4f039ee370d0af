// SPDX-License-Identifier: BSD-3-Clause
#include "itaoPicture.h"

#include "itaoVisibility.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace itao
{

namespace
{
/// ParaView's default background (0.32, 0.34, 0.43), so that white (exposed) surface stands out.
const cv::Vec3f Background(0.32f, 0.34f, 0.43f);

/// Barycentric coordinates (u, v) of the hit of ray o + t d with triangle (a, b, c).
bool Barycentric(const double o[3], const double d[3], const float* a, const float* b,
  const float* c, double& u, double& v)
{
  const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double p[3] = { d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
    d[0] * e2[1] - d[1] * e2[0] };
  const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
  if (std::fabs(det) < 1e-300)
  {
    return false;
  }
  const double s[3] = { o[0] - a[0], o[1] - a[1], o[2] - a[2] };
  u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
  const double q[3] = { s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
    s[0] * e1[1] - s[1] * e1[0] };
  v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
  // The rasteriser decides coverage; clamp what rounding puts just outside.
  u = std::min(std::max(u, 0.0), 1.0);
  v = std::min(std::max(v, 0.0), 1.0 - u);
  return true;
}

/// Area-weighted point normals of the scene, unit (zero where undefined).
std::vector<float> PointNormals(const Scene& scene)
{
  std::vector<double> n(scene.Points.size(), 0.0);
  for (std::size_t t = 0; t + 2 < scene.Triangles.size(); t += 3)
  {
    const float* a = &scene.Points[3 * scene.Triangles[t]];
    const float* b = &scene.Points[3 * scene.Triangles[t + 1]];
    const float* c = &scene.Points[3 * scene.Triangles[t + 2]];
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double f[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    for (int k = 0; k < 3; ++k)
    {
      for (int j = 0; j < 3; ++j)
      {
        n[3 * scene.Triangles[t + k] + j] += f[j];
      }
    }
  }
  std::vector<float> out(n.size(), 0.0f);
  for (std::size_t p = 0; p + 2 < n.size(); p += 3)
  {
    const double len = std::sqrt(n[p] * n[p] + n[p + 1] * n[p + 1] + n[p + 2] * n[p + 2]);
    for (int j = 0; len > 0 && j < 3; ++j)
    {
      out[p + j] = static_cast<float>(n[p + j] / len);
    }
  }
  return out;
}

bool RenderPicture(const Scene& scene, const std::vector<float>& pointRGB, const Camera& cam,
  int toonBands, std::vector<uint8_t>& rgb, std::string& error);
} // namespace

bool RenderColoredPicture(const Scene& scene, const std::vector<float>& pointRGB,
  const Camera& cam, std::vector<uint8_t>& rgb, std::string& error)
{
  return RenderPicture(scene, pointRGB, cam, 0, rgb, error);
}

bool RenderToonPicture(const Scene& scene, const std::vector<float>& pointRGB, const Camera& cam,
  int bands, std::vector<uint8_t>& rgb, std::string& error)
{
  return RenderPicture(scene, pointRGB, cam, std::max(1, std::min(bands, 64)), rgb, error);
}

namespace
{
/// The colour of pixel (x, y) (in HalfExtent units) of `cam` that shows
/// triangle `id` - 1: the point colours interpolated at the pixel centre ray's
/// hit on that triangle; with toonBands > 0 times the quantised headlight.
cv::Vec3f PixelColor(const Scene& scene, const std::vector<float>& pointRGB,
  const std::vector<float>& normals, const Camera& cam, int toonBands, uint32_t id, double x,
  double y)
{
  double o[3], d[3];
  for (int k = 0; k < 3; ++k)
  {
    if (cam.Proj == Projection::Perspective)
    {
      o[k] = cam.Eye[k];
      d[k] = cam.Forward[k] + x * cam.Right[k] + y * cam.Up[k];
    }
    else
    {
      o[k] = cam.Eye[k] + x * cam.Right[k] + y * cam.Up[k];
      d[k] = cam.Forward[k];
    }
  }
  const uint32_t* t = &scene.Triangles[3 * static_cast<std::size_t>(id - 1)];
  double u = 0, v = 0;
  Barycentric(o, d, &scene.Points[3 * t[0]], &scene.Points[3 * t[1]], &scene.Points[3 * t[2]], u, v);
  cv::Vec3f c;
  for (int k = 0; k < 3; ++k)
  {
    c[k] = static_cast<float>((1.0 - u - v) * pointRGB[3 * t[0] + k] +
      u * pointRGB[3 * t[1] + k] + v * pointRGB[3 * t[2] + k]);
  }
  if (toonBands > 0)
  {
    double n[3], len = 0.0, dl = 0.0, ndl = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      n[k] = (1.0 - u - v) * normals[3 * t[0] + k] + u * normals[3 * t[1] + k] +
        v * normals[3 * t[2] + k];
      len += n[k] * n[k];
      dl += d[k] * d[k];
      ndl -= n[k] * d[k]; // l = -d: towards the eye
    }
    const double cosine = len > 0 && dl > 0 ? std::fabs(ndl) / std::sqrt(len * dl) : 1.0;
    const int band = std::min(toonBands - 1, static_cast<int>(std::floor(cosine * toonBands)));
    c *= static_cast<float>(band + 1) / static_cast<float>(toonBands);
  }
  return c;
}

/// The float image, top row first, averaged down to out x out, as 8-bit RGB.
void ToBytes(const cv::Mat& hi, int out, std::vector<uint8_t>& rgb)
{
  cv::Mat small;
  if (hi.rows != out)
  {
    cv::resize(hi, small, cv::Size(out, out), 0, 0, cv::INTER_AREA);
  }
  else
  {
    small = hi;
  }
  rgb.resize(static_cast<std::size_t>(out) * out * 3);
  for (int j = 0; j < out; ++j)
  {
    const cv::Vec3f* row = small.ptr<cv::Vec3f>(j);
    for (int i = 0; i < out; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        const float c = std::min(std::max(row[i][k], 0.0f), 1.0f);
        rgb[(static_cast<std::size_t>(j) * out + i) * 3 + k] =
          static_cast<uint8_t>(std::lround(c * 255.0f));
      }
    }
  }
}

/// toonBands 0: plain interpolated colour; > 0: times the quantised headlight.
bool RenderPicture(const Scene& scene, const std::vector<float>& pointRGB, const Camera& cam,
  int toonBands, std::vector<uint8_t>& rgb, std::string& error)
{
  if (pointRGB.size() != scene.Points.size())
  {
    error = "one colour per point expected";
    return false;
  }
  const std::vector<float> normals = toonBands > 0 ? PointNormals(scene) : std::vector<float>();
  auto backend = CreateOSMesaBackend(error);
  if (!backend || !backend->SetScene(scene, false, error))
  {
    return false;
  }
  // The id image says which triangle each pixel shows. Rendered at twice
  // the size and averaged down, for smooth silhouettes.
  const int out = cam.Resolution;
  const int ss = out <= 2048 ? 2 : 1;
  Camera big = cam;
  big.Resolution = out * ss;
  const int R = big.Resolution;
  std::vector<uint32_t> ids(static_cast<std::size_t>(R) * R);
  if (!backend->Render(big, ids.data(), error))
  {
    return false;
  }
  cv::Mat hi(R, R, CV_32FC3);
  for (int j = 0; j < R; ++j)
  {
    const double y = (2.0 * (j + 0.5) / R - 1.0) * big.HalfExtent;
    cv::Vec3f* row = hi.ptr<cv::Vec3f>(R - 1 - j); // image rows top first
    for (int i = 0; i < R; ++i)
    {
      const uint32_t id = ids[static_cast<std::size_t>(j) * R + i];
      const double x = (2.0 * (i + 0.5) / R - 1.0) * big.HalfExtent;
      row[i] = id == 0 ? Background : PixelColor(scene, pointRGB, normals, big, toonBands, id, x, y);
    }
  }
  ToBytes(hi, out, rgb);
  return true;
}
} // namespace

bool EncodePicture(const std::string& extension, const std::vector<uint8_t>& rgb, int width,
  int height, std::vector<uint8_t>& bytes, std::string& error)
{
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3)
  {
    error = "picture size mismatch";
    return false;
  }
  const cv::Mat view(height, width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  try
  {
    if (!cv::imencode(extension, bgr, bytes) || bytes.empty())
    {
      error = "OpenCV could not encode a " + extension + " picture";
      return false;
    }
  }
  catch (const cv::Exception& e)
  {
    error = "OpenCV could not encode a " + extension + " picture: " + e.what();
    return false;
  }
  return true;
}

} // namespace itao
