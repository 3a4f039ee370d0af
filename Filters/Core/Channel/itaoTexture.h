// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoTexture.h
 * @brief A colour environment texture warped onto the sphere of viewpoints:
 *        the colour c(v) of each viewpoint direction for the colour ambient
 *        occlusion (VTK-free; images read with OpenCV).
 *
 * Files: PNG, JPEG, TIFF or BMP, 8- or 16-bit (or 32-bit float TIFF), grey or
 * colour; an alpha channel is ignored. A channel value is the pixel value
 * divided by the type's maximum (255, 65535; floats are clamped to [0, 1]),
 * with no gamma conversion: c(v) is the number stored in the image.
 *
 * Frame. `upAxis` (0..5 = +X, -X, +Y, -Y, +Z, -Z; default +Z) is the up
 * direction U; with U = +e_k the horizontal axes are A = e_(k+1), B = e_(k+2)
 * (indices mod 3), with U = -e_k they are A = e_(k+2), B = e_(k+1), so that
 * (A, B, U) is right-handed: for +Z up, A = +X and B = +Y; for +Y up, A = +Z
 * and B = +X.
 *
 * Equirectangular (any aspect, 2:1 is usual): for a unit direction d,
 * longitude = atan2(d.B, d.A) in (-pi, pi], latitude = asin(d.U). Column
 * x = (longitude + pi) / (2 pi) * width (longitude -180 degrees at the left
 * edge, 0 = direction A at the centre), row y = (pi/2 - latitude) / pi *
 * height (row 0 at the top = up). Pixel (i, j) has its centre at
 * (i + 0.5, j + 0.5). Bilinear, wrapping round in longitude; beyond the
 * centres of the first (last) row it blends towards the pole, whose colour is
 * the mean of that row.
 *
 * CubeMap: a horizontal cross, 4 faces wide and 3 high (width * 3 ==
 * height * 4, face side F = width / 4):
 *
 *          [ +U ]
 *   [ -B ] [ +A ] [ +B ] [ -A ]
 *          [ -U ]
 *
 * the middle row being the horizon in the same left-to-right order of
 * longitude as the equirectangular map. On a face with in-face coordinates
 * s (left -1 .. right +1) and t (bottom -1 .. top +1) the direction is
 *   +A: A + s B + t U     +B: B - s A + t U     -A: -A - s B + t U
 *   -B: -B + s A + t U    +U: U + s B - t A     -U: -U + s B + t A
 * (so each face meets its neighbours in the cross edge to edge). With +Y up
 * this is the common cross: -X +Z +X -Z in the middle row, +Y on top.
 * Bilinear within a face; a tap beyond a face's edge reads the texel of the
 * neighbouring face that its direction falls in, so there is no seam.
 */
#ifndef itaoTexture_h
#define itaoTexture_h

#include <string>
#include <vector>

namespace itao
{

enum class TextureMapping
{
  Equirectangular = 0,
  CubeMap = 1
};

/**
 * Reads an image file (PNG, JPEG, TIFF or BMP, as described above) into
 * `rgb`: width * height * 3 values in [0, 1], row 0 at the top, grey images
 * copied to the three channels, alpha ignored. On failure returns false with
 * `error` naming the file and the reason (missing, empty, not an image,
 * truncated or corrupt), and width = height = 0, `rgb` empty. What the image
 * libraries print while decoding goes into `error`, not onto stderr (see
 * EnvironmentTexture::Load).
 */
bool ReadImage(const std::string& fileName, int& width, int& height, std::vector<float>& rgb,
  std::string& error);

class EnvironmentTexture
{
public:
  /**
   * Reads `fileName`. On failure returns false with `error` naming the file
   * and the reason (missing, empty, not an image, truncated or corrupt, wrong
   * shape for a cube map) and leaves the texture empty. The file is checked
   * before it is decoded (PNG chunks complete up to IEND, JPEG end marker);
   * while OpenCV decodes, its logger is silenced and what the image libraries
   * print on stderr (e.g. "libpng error: ...") is captured (file descriptor 2
   * is redirected for that moment) and put into `error` instead.
   */
  bool Load(const std::string& fileName, TextureMapping mapping, int upAxis, std::string& error);

  /**
   * Uses an image already in memory: `rgb` is width * height * 3 values in
   * [0, 1], row 0 at the top. Same shape checks as Load.
   */
  bool SetImage(int width, int height, const std::vector<float>& rgb, TextureMapping mapping,
    int upAxis, std::string& error);

  bool IsValid() const { return !this->RGB.empty(); }
  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }

  /// c(d) for a direction `dir` (need not be unit; zero gives the colour of A).
  void Sample(const double dir[3], double rgb[3]) const;

  /// c(v) for 3 * n direction coordinates: 3 * n colours.
  std::vector<double> SampleDirections(const std::vector<double>& dirs) const;

  /// The unit vectors (A, B, U) of the texture frame for an up axis 0..5.
  static void Frame(int upAxis, double a[3], double b[3], double u[3]);

private:
  void Texel(int i, int j, double rgb[3]) const;
  void SampleEquirectangular(double a, double b, double u, double rgb[3]) const;
  void SampleCube(double a, double b, double u, double rgb[3]) const;
  void CubeTexel(int face, int i, int j, double rgb[3]) const;

  int Width = 0, Height = 0;
  std::vector<float> RGB; ///< top row first
  TextureMapping Mapping = TextureMapping::Equirectangular;
  int UpAxis = 4;
  double PoleTop[3] = { 0, 0, 0 }, PoleBottom[3] = { 0, 0, 0 }; ///< means of the first, last rows
};

} // namespace itao

#endif
