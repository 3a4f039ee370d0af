// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoTypes.h
 * @brief Plain C++ (VTK-free) scene, camera and viewpoint types shared by the
 *        visibility backends and the information-channel maths.
 *
 * Conventions every backend follows (they are what makes the two backends
 * comparable pixel by pixel):
 * - The scene is normalised: the mesh's bounding sphere is centred at the
 *   origin with radius 1 (the VTK layer does this in double precision, so huge
 *   and tiny coordinates behave like unit ones).
 * - An id image is `Resolution * Resolution` `uint32_t`, row-major, row 0 at
 *   the *bottom* (OpenGL's convention), column 0 on the left. A pixel holds
 *   `triangle index + 1`; 0 is background.
 * - Pixel (i, j) has its centre at normalised device coordinates
 *   x = 2 (i + 0.5) / R - 1, y = 2 (j + 0.5) / R - 1.
 * - A perspective ray through that pixel starts at `Eye` with direction
 *   `Forward + x * HalfExtent * Right + y * HalfExtent * Up`; an orthographic
 *   one starts at `Eye + x * HalfExtent * Right + y * HalfExtent * Up` with
 *   direction `Forward`.
 * - A triangle (a, b, c) is front-facing for a ray direction d when
 *   ((b - a) x (c - a)) . d < 0, i.e. counter-clockwise on screen (OpenGL's
 *   default front face).
 */
#ifndef itaoTypes_h
#define itaoTypes_h

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace itao
{

/// A triangle soup over shared points, in normalised coordinates.
struct Scene
{
  /// x, y, z per point (normalised: bounding sphere = unit sphere at origin).
  std::vector<float> Points;
  /// Three point indices per triangle. Triangle t is written as t + 1.
  std::vector<uint32_t> Triangles;

  std::size_t GetNumberOfTriangles() const { return this->Triangles.size() / 3; }
  std::size_t GetNumberOfPoints() const { return this->Points.size() / 3; }

  /**
   * (b - a) x (c - a) of triangle t, in double precision: twice its area
   * times its unit normal (facing where the triangle is counter-clockwise).
   * Its point ids must be valid.
   */
  void TriangleCross(std::size_t t, double n[3]) const
  {
    const float* a = &this->Points[3 * this->Triangles[3 * t]];
    const float* b = &this->Points[3 * this->Triangles[3 * t + 1]];
    const float* c = &this->Points[3 * this->Triangles[3 * t + 2]];
    const double u[3] = { double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2] };
    const double v[3] = { double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2] };
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
  }
};

/**
 * Checks that `scene` can be traced or rasterised: Points and Triangles hold
 * whole triples, there are fewer than 2^32 - 1 points and triangles (triangle
 * t is written as t + 1 in 32 bits), and every triangle's point indices name
 * points. Points need not be finite (a point no triangle uses may be anything;
 * a triangle with a non-finite corner is never hit). On failure returns false
 * and sets `error` to `prefix` followed by the reason.
 */
bool ValidateScene(const Scene& scene, const std::string& prefix, std::string& error);

enum class Projection
{
  Perspective = 0,
  Orthographic = 1
};

/// A pinhole (or parallel) camera looking at the origin.
struct Camera
{
  double Eye[3] = { 0, 0, 3 };
  double Forward[3] = { 0, 0, -1 }; ///< unit, from the eye towards the origin
  double Right[3] = { 1, 0, 0 };    ///< unit; Right x Up = -Forward
  double Up[3] = { 0, 1, 0 };       ///< unit
  double Near = 2.0;                ///< distance along Forward, > 0
  double Far = 4.0;                 ///< distance along Forward, > Near
  /// Perspective: tan(half field of view). Orthographic: half the image width
  /// in normalised world units.
  double HalfExtent = 1.0;
  Projection Proj = Projection::Perspective;
  int Resolution = 512; ///< pixels per side
};

/**
 * Builds the camera for a viewpoint at direction `dir` (need not be unit) from
 * the origin, at `distance` (> 1) times the unit bounding-sphere radius, whose
 * frustum just contains the unit sphere.
 */
Camera MakeCamera(const double dir[3], double distance, Projection proj, int resolution);

/**
 * The same camera with its image's up as close to `upHint` as the view
 * allows (the hint's part orthogonal to the view). Looking along the hint
 * (within 2.6 degrees) or with a zero hint, +Y is up, or +Z when looking
 * along Y. The visibility cameras use the +Z hint; pictures for a person use
 * the scene's ViewUp.
 */
Camera MakeCamera(
  const double dir[3], double distance, Projection proj, int resolution, const double upHint[3]);

/**
 * Per-pixel weights, R*R doubles in the id-image layout. `solidAngle` true:
 * each pixel's solid angle seen from the eye (perspective); for orthographic
 * projection every pixel has the same area and gets the pixel's area in
 * normalised units. `solidAngle` false: every pixel weighs 1.
 */
std::vector<double> PixelWeights(const Camera& cam, bool solidAngle);

/**
 * The vertices (unit vectors) and triangles of an icosphere: the icosahedron
 * subdivided `level` times (0..5 gives 12, 42, 162, 642, 2562, 10242 points).
 * Triangles are counter-clockwise seen from outside.
 */
void MakeIcosphere(int level, std::vector<double>& points, std::vector<uint32_t>& triangles);

/// Number of icosphere vertices for a subdivision level: 10 * 4^level + 2.
std::size_t IcosphereSize(int level);

/**
 * The index of the direction of `directions` (3 values each) nearest to `d`:
 * the largest dot product (the first of equal ones), so with unit
 * `directions` the smallest angle, whatever the length of `d`. 0 when empty.
 */
std::size_t NearestDirection(const std::vector<double>& directions, const double d[3]);

/**
 * The viewpoint a person would photograph the object from: of the
 * `directions` (3 values each, unit) whose elevation above the horizon (the
 * plane normal to `up`, need not be unit) lies in [minElevation,
 * maxElevation] degrees (defaults 10..50), the one with the lowest `vmi`
 * (finite values only; the first of equal ones). When no direction in the band
 * has a finite VMI: the one of lowest VMI among those above the horizon, then
 * among all; -1 when no VMI is finite (or `up` is zero).
 */
int PictureViewpoint(const std::vector<double>& directions, const std::vector<double>& vmi,
  const double up[3], double minElevation = 10.0, double maxElevation = 50.0);

} // namespace itao

#endif
