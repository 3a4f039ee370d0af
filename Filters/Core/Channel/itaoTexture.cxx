// SPDX-License-Identifier: BSD-3-Clause
#include "itaoTexture.h"

#include "itaoImageHeader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <cstdio>
#include <iterator>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

namespace itao
{

namespace
{

const double Pi = 3.14159265358979323846;

enum class Format
{
  Unknown,
  PNG,
  JPEG,
  TIFF,
  BMP
};

Format Sniff(const std::vector<unsigned char>& b)
{
  auto starts = [&b](const char* m, std::size_t n) {
    return b.size() >= n && std::memcmp(b.data(), m, n) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8))
    return Format::PNG;
  if (starts("\xff\xd8\xff", 3))
    return Format::JPEG;
  if (starts("II*\0", 4) || starts("MM\0*", 4))
    return Format::TIFF;
  if (starts("BM", 2) && b.size() >= 26)
    return Format::BMP;
  return Format::Unknown;
}

uint32_t BigEndian32(const unsigned char* p)
{
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

/// Walks the PNG chunks: the file must hold every chunk whole, up to IEND.
bool CheckPNG(const std::vector<unsigned char>& b, std::string& why)
{
  std::size_t pos = 8;
  while (pos + 8 <= b.size())
  {
    const uint32_t length = BigEndian32(&b[pos]);
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    if (static_cast<uint64_t>(pos) + 12 + length > b.size())
    {
      why = "truncated PNG (" + std::to_string(b.size()) + " bytes; chunk " + type +
        " at byte " + std::to_string(pos) + " needs " + std::to_string(length + 12) + ")";
      return false;
    }
    if (type == "IEND")
    {
      return true;
    }
    pos += 12 + length;
  }
  why = "truncated PNG (" + std::to_string(b.size()) + " bytes, no IEND chunk)";
  return false;
}

/// A JPEG ends with the EOI marker FF D9 (some writers pad a few bytes after it).
bool CheckJPEG(const std::vector<unsigned char>& b, std::string& why)
{
  const std::size_t from = b.size() > 64 ? b.size() - 64 : 2;
  for (std::size_t i = b.size() - 1; i > from; --i)
  {
    if (b[i - 1] == 0xff && b[i] == 0xd9)
    {
      return true;
    }
  }
  why = "truncated JPEG (" + std::to_string(b.size()) + " bytes, no end-of-image marker)";
  return false;
}

/**
 * Captures what the image libraries print on stderr (libpng, libjpeg and
 * libtiff write their messages there, past OpenCV's logger) while a decode
 * runs: file descriptor 2 goes to a temporary file, and the text comes back to
 * the caller for its error message. One capture at a time.
 */
class StderrCapture
{
public:
  StderrCapture()
    : Lock(Mutex())
  {
    std::fflush(stderr);
    this->Temp = std::tmpfile();
    if (this->Temp)
    {
      this->Saved = dup(2);
      if (this->Saved < 0 || dup2(fileno(this->Temp), 2) < 0)
      {
        this->Restore();
      }
    }
  }
  ~StderrCapture()
  {
    this->Finish();
  }
  /// Restores stderr and returns what was written, on one line.
  std::string Finish()
  {
    std::string text;
    if (this->Temp)
    {
      std::fflush(stderr);
      this->Restore();
      std::rewind(this->Temp);
      char buf[512];
      std::size_t n;
      while ((n = std::fread(buf, 1, sizeof(buf), this->Temp)) > 0 && text.size() < 4096)
      {
        text.append(buf, n);
      }
      std::fclose(this->Temp);
      this->Temp = nullptr;
    }
    for (char& c : text)
    {
      c = (c == '\n' || c == '\r') ? ' ' : c;
    }
    while (!text.empty() && text.back() == ' ')
    {
      text.pop_back();
    }
    return text;
  }

private:
  static std::mutex& Mutex()
  {
    static std::mutex m;
    return m;
  }
  void Restore()
  {
    if (this->Saved >= 0)
    {
      dup2(this->Saved, 2);
      close(this->Saved);
      this->Saved = -1;
    }
  }
  std::lock_guard<std::mutex> Lock;
  std::FILE* Temp = nullptr;
  int Saved = -1;
};

/// The (s, t) -> direction table of the cube faces, in (a, b, u) coordinates.
void FaceDirection(int face, double s, double t, double d[3])
{
  switch (face)
  {
    case 0: // +A
      d[0] = 1, d[1] = s, d[2] = t;
      break;
    case 1: // +B
      d[0] = -s, d[1] = 1, d[2] = t;
      break;
    case 2: // -A
      d[0] = -1, d[1] = -s, d[2] = t;
      break;
    case 3: // -B
      d[0] = s, d[1] = -1, d[2] = t;
      break;
    case 4: // +U
      d[0] = -t, d[1] = s, d[2] = 1;
      break;
    default: // -U
      d[0] = t, d[1] = s, d[2] = -1;
      break;
  }
}

/// Inverse of FaceDirection: the face a direction falls in and its (s, t).
int DirectionFace(double a, double b, double u, double& s, double& t)
{
  const double fa = std::fabs(a), fb = std::fabs(b), fu = std::fabs(u);
  if (fa >= fb && fa >= fu && fa > 0)
  {
    if (a > 0)
    {
      s = b / fa, t = u / fa;
      return 0;
    }
    s = -b / fa, t = u / fa;
    return 2;
  }
  if (fb >= fu && fb > 0)
  {
    if (b > 0)
    {
      s = -a / fb, t = u / fb;
      return 1;
    }
    s = a / fb, t = u / fb;
    return 3;
  }
  if (fu > 0)
  {
    if (u > 0)
    {
      s = b / fu, t = -a / fu;
      return 4;
    }
    s = b / fu, t = a / fu;
    return 5;
  }
  s = t = 0;
  return 0;
}

/// Column and row (in faces) of each face in the 4 x 3 cross.
const int FaceColumn[6] = { 1, 2, 3, 0, 1, 1 };
const int FaceRow[6] = { 1, 1, 1, 1, 0, 2 };

} // namespace

void EnvironmentTexture::Frame(int upAxis, double a[3], double b[3], double u[3])
{
  upAxis = std::min(std::max(upAxis, 0), 5);
  const int k = upAxis / 2;
  const bool negative = upAxis % 2 == 1;
  for (int i = 0; i < 3; ++i)
  {
    a[i] = b[i] = u[i] = 0.0;
  }
  u[k] = negative ? -1.0 : 1.0;
  a[negative ? (k + 2) % 3 : (k + 1) % 3] = 1.0;
  b[negative ? (k + 1) % 3 : (k + 2) % 3] = 1.0;
}

bool EnvironmentTexture::SetImage(int width, int height, const std::vector<float>& rgb,
  TextureMapping mapping, int upAxis, std::string& error)
{
  this->RGB.clear();
  this->Width = this->Height = 0;
  if (width <= 0 || height <= 0 ||
    rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
  {
    error = "image size mismatch";
    return false;
  }
  if (mapping == TextureMapping::CubeMap && (width % 4 != 0 || width * 3 != height * 4))
  {
    error = "a cube map must be a horizontal cross 4 faces wide and 3 high (width:height = 4:3, "
            "width a multiple of 4), got " +
      std::to_string(width) + "x" + std::to_string(height);
    return false;
  }
  this->Width = width;
  this->Height = height;
  this->Mapping = mapping;
  this->UpAxis = std::min(std::max(upAxis, 0), 5);
  this->RGB = rgb;
  for (float& c : this->RGB)
  {
    c = std::isfinite(c) ? std::min(std::max(c, 0.0f), 1.0f) : 0.0f;
  }
  for (int k = 0; k < 3; ++k)
  {
    double top = 0, bottom = 0;
    for (int i = 0; i < width; ++i)
    {
      top += this->RGB[3 * static_cast<std::size_t>(i) + k];
      bottom += this->RGB[(static_cast<std::size_t>(height - 1) * width + i) * 3 + k];
    }
    this->PoleTop[k] = top / width;
    this->PoleBottom[k] = bottom / width;
  }
  return true;
}

namespace
{
/// Opens `fileName` as an image file (a regular, non-empty, readable file in
/// one of the four formats whose header checks pass and whose declared size
/// is within ITAO_MAX_IMAGE_PIXELS) and reads its bytes; false with `error`.
bool ReadImageBytes(const std::string& fileName, const std::string& name,
  std::vector<unsigned char>& bytes, Format& format, std::string& error)
{
  struct stat st;
  if (fileName.empty() || stat(fileName.c_str(), &st) != 0)
  {
    error = name + ": no such file";
    return false;
  }
  if (!S_ISREG(st.st_mode))
  {
    error = name + ": not a regular file";
    return false;
  }
  if (st.st_size == 0)
  {
    error = name + ": the file is empty (0 bytes)";
    return false;
  }
  std::ifstream in(fileName, std::ios::binary);
  if (!in)
  {
    error = name + ": cannot open it for reading";
    return false;
  }
  bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  format = Sniff(bytes);
  std::string why;
  if (format == Format::Unknown)
  {
    error = name + ": not a PNG, JPEG, TIFF or BMP image";
    return false;
  }
  if ((format == Format::PNG && !CheckPNG(bytes, why)) ||
    (format == Format::JPEG && !CheckJPEG(bytes, why)) || !CheckImageSize(bytes, why))
  {
    // The declared size against the limit before anything is decoded.
    error = name + ": " + why;
    return false;
  }
  return true;
}

/// OpenCV's decoding of `bytes`, quiet; a JPEG that libjpeg only warns about
/// (a truncated or corrupt scan, returned grey where the data ended) is refused.
bool DecodeImage(const std::vector<unsigned char>& bytes, Format format, const std::string& name,
  cv::Mat& img, std::string& error)
{
  std::string why, printed;
  {
    const auto level = cv::utils::logging::getLogLevel();
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    StderrCapture capture;
    try
    {
      img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    }
    catch (const cv::Exception& e)
    {
      why = e.what();
      for (char& c : why)
      {
        c = c == '\n' || c == '\r' ? ' ' : c;
      }
      while (!why.empty() && why.back() == ' ')
      {
        why.pop_back();
      }
    }
    printed = capture.Finish();
    cv::utils::logging::setLogLevel(level);
  }
  if (format == Format::JPEG && !img.empty() &&
    (printed.find("Premature end of JPEG") != std::string::npos ||
      printed.find("Corrupt JPEG data") != std::string::npos))
  {
    error = name + ": corrupt or truncated JPEG data (" + printed + ")";
    return false;
  }
  if (img.empty() || img.dims != 2)
  {
    if (why.empty())
    {
      why = printed;
    }
    error = name + ": corrupt or unsupported image data" + (why.empty() ? "" : " (" + why + ")");
    return false;
  }
  return true;
}

/// `img` as RGB floats in [0, 1], row 0 at the top; false for an unsupported pixel type.
bool ToRGB(const cv::Mat& img, const std::string& name, std::vector<float>& rgb, std::string& error)
{
  double scale = 1.0;
  switch (img.depth())
  {
    case CV_8U:
      scale = 1.0 / 255.0;
      break;
    case CV_16U:
      scale = 1.0 / 65535.0;
      break;
    case CV_32F:
    case CV_64F:
      scale = 1.0;
      break;
    default:
      error = name + ": unsupported pixel type (8- or 16-bit unsigned, or float, expected)";
      return false;
  }
  cv::Mat f;
  img.convertTo(f, CV_32F, scale);
  const int channels = f.channels();
  rgb.assign(static_cast<std::size_t>(f.rows) * f.cols * 3, 0.0f);
  for (int j = 0; j < f.rows; ++j)
  {
    const float* row = f.ptr<float>(j);
    for (int i = 0; i < f.cols; ++i)
    {
      const float* px = row + static_cast<std::size_t>(i) * channels;
      float* out = &rgb[(static_cast<std::size_t>(j) * f.cols + i) * 3];
      if (channels >= 3) // OpenCV's order is B, G, R (, A: ignored)
      {
        out[0] = px[2], out[1] = px[1], out[2] = px[0];
      }
      else // grey (, alpha: ignored)
      {
        out[0] = out[1] = out[2] = px[0];
      }
    }
  }
  for (float& c : rgb)
  {
    c = std::isfinite(c) ? std::min(std::max(c, 0.0f), 1.0f) : 0.0f; // float TIFFs
  }
  return true;
}
} // namespace

bool ReadImage(const std::string& fileName, int& width, int& height, std::vector<float>& rgb,
  std::string& error)
{
  width = height = 0;
  rgb.clear();
  const std::string name = "texture '" + fileName + "'";
  std::vector<unsigned char> bytes;
  Format format = Format::Unknown;
  cv::Mat img;
  try
  {
    if (!ReadImageBytes(fileName, name, bytes, format, error) ||
      !DecodeImage(bytes, format, name, img, error) || !ToRGB(img, name, rgb, error))
    {
      rgb.clear();
      return false;
    }
  }
  catch (const std::bad_alloc&)
  {
    rgb.clear();
    error = name + ": out of memory decoding it (lower its size, or ITAO_MAX_IMAGE_PIXELS)";
    return false;
  }
  width = img.cols;
  height = img.rows;
  return true;
}

bool EnvironmentTexture::Load(
  const std::string& fileName, TextureMapping mapping, int upAxis, std::string& error)
{
  this->RGB.clear();
  this->Width = this->Height = 0;
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::string why;
  if (!ReadImage(fileName, width, height, rgb, error))
  {
    return false;
  }
  if (!this->SetImage(width, height, rgb, mapping, upAxis, why))
  {
    error = "texture '" + fileName + "': " + why;
    return false;
  }
  return true;
}

void EnvironmentTexture::Texel(int i, int j, double rgb[3]) const
{
  const float* p = &this->RGB[(static_cast<std::size_t>(j) * this->Width + i) * 3];
  rgb[0] = p[0], rgb[1] = p[1], rgb[2] = p[2];
}

void EnvironmentTexture::SampleEquirectangular(double a, double b, double u, double rgb[3]) const
{
  const double r = std::sqrt(a * a + b * b + u * u);
  const double lon = (a == 0 && b == 0) ? 0.0 : std::atan2(b, a);
  const double lat = r > 0 ? std::asin(std::min(std::max(u / r, -1.0), 1.0)) : 0.0;
  const double x = (lon + Pi) / (2 * Pi) * this->Width - 0.5;
  const double y = (Pi / 2 - lat) / Pi * this->Height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const int W = this->Width, H = this->Height;
  const int i0 = ((static_cast<int>(fx) % W) + W) % W, i1 = (i0 + 1) % W;
  if (y < 0 || y > H - 1)
  {
    // Between the first (last) row's centres and the pole, which is one point
    // whose colour is the mean of that row: interpolate towards it.
    const int j = y < 0 ? 0 : H - 1;
    const double toPole = y < 0 ? -2.0 * y : 2.0 * (y - (H - 1)); // 0 at the row, 1 at the pole
    const double* pole = y < 0 ? this->PoleTop : this->PoleBottom;
    double c0[3], c1[3];
    this->Texel(i0, j, c0);
    this->Texel(i1, j, c1);
    for (int k = 0; k < 3; ++k)
    {
      rgb[k] = (1 - toPole) * ((1 - tx) * c0[k] + tx * c1[k]) + toPole * pole[k];
    }
    return;
  }
  const int j0 = static_cast<int>(fy), j1 = std::min(j0 + 1, H - 1);
  double c00[3], c10[3], c01[3], c11[3];
  this->Texel(i0, j0, c00);
  this->Texel(i1, j0, c10);
  this->Texel(i0, j1, c01);
  this->Texel(i1, j1, c11);
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = (1 - ty) * ((1 - tx) * c00[k] + tx * c10[k]) + ty * ((1 - tx) * c01[k] + tx * c11[k]);
  }
}

void EnvironmentTexture::CubeTexel(int face, int i, int j, double rgb[3]) const
{
  const int F = this->Width / 4;
  if (i < 0 || i >= F || j < 0 || j >= F)
  {
    // Beyond the face: the texel of the face that this tap's direction falls in.
    const double s = 2.0 * (i + 0.5) / F - 1.0, t = 1.0 - 2.0 * (j + 0.5) / F;
    double d[3];
    FaceDirection(face, s, t, d);
    double s2, t2;
    face = DirectionFace(d[0], d[1], d[2], s2, t2);
    i = std::min(std::max(static_cast<int>(std::floor((s2 + 1) / 2 * F)), 0), F - 1);
    j = std::min(std::max(static_cast<int>(std::floor((1 - t2) / 2 * F)), 0), F - 1);
  }
  this->Texel(FaceColumn[face] * F + i, FaceRow[face] * F + j, rgb);
}

void EnvironmentTexture::SampleCube(double a, double b, double u, double rgb[3]) const
{
  double s, t;
  const int face = DirectionFace(a, b, u, s, t);
  const int F = this->Width / 4;
  const double x = (s + 1) / 2 * F - 0.5, y = (1 - t) / 2 * F - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
  double c00[3], c10[3], c01[3], c11[3];
  this->CubeTexel(face, i0, j0, c00);
  this->CubeTexel(face, i0 + 1, j0, c10);
  this->CubeTexel(face, i0, j0 + 1, c01);
  this->CubeTexel(face, i0 + 1, j0 + 1, c11);
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = (1 - ty) * ((1 - tx) * c00[k] + tx * c10[k]) + ty * ((1 - tx) * c01[k] + tx * c11[k]);
  }
}

void EnvironmentTexture::Sample(const double dir[3], double rgb[3]) const
{
  rgb[0] = rgb[1] = rgb[2] = 0.0;
  if (this->RGB.empty())
  {
    return;
  }
  double A[3], B[3], U[3];
  Frame(this->UpAxis, A, B, U);
  const double a = dir[0] * A[0] + dir[1] * A[1] + dir[2] * A[2];
  const double b = dir[0] * B[0] + dir[1] * B[1] + dir[2] * B[2];
  const double u = dir[0] * U[0] + dir[1] * U[1] + dir[2] * U[2];
  if (this->Mapping == TextureMapping::CubeMap)
  {
    this->SampleCube(a, b, u, rgb);
  }
  else
  {
    this->SampleEquirectangular(a, b, u, rgb);
  }
}

std::vector<double> EnvironmentTexture::SampleDirections(const std::vector<double>& dirs) const
{
  std::vector<double> out(dirs.size() / 3 * 3, 0.0);
  for (std::size_t v = 0; v + 2 < dirs.size(); v += 3)
  {
    this->Sample(&dirs[v], &out[v]);
  }
  return out;
}

} // namespace itao
