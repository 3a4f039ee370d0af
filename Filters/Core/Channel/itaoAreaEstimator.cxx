// SPDX-License-Identifier: BSD-3-Clause
#include "itaoAreaEstimator.h"

#include "itaoMath.h"
#include "itaoParallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <future>

#if ITAO_HAVE_AVX2_DISPATCH
#include <immintrin.h>
#endif


namespace itao
{

namespace
{
/// Largest subdivision of one triangle (m x m sub-triangles, one sample each).
constexpr int MaximumSubdivision = 32;
/// Two facing-alike planes on a pixel's ray may differ by this many pixel
/// footprints (over the cosine of the slope) and still be one sheet.
constexpr float SheetTolerance = 1.0f;
/// Pixel footprints per sample point of a large triangle (a triangle of
/// under 2.25 footprints has only its centroid).
constexpr double SampleFootprints = 1.0;
/// Slopes steeper than this cosine use its tolerance (at most two
/// footprints, so that a grazing sample does not see through a gap).
constexpr float MinimumCosine = 0.5f;
/// MarkBlocks projects the samples only where there are at most this many
/// per pixel of a view: with more, nearly every block that the surface
/// covers holds one, and projecting them all takes longer than tracing the
/// background blocks that the marking leaves out (Testing/Benchmarks/RESULTS.md).
constexpr double MarkingSamplesPerPixel = 8.0;

/// HideBlocks runs where there are at least this many samples per pixel of
/// a view: with fewer, summing the view's tiles takes about as long as the
/// samples it saves (the bunny at 256², 1.06 per pixel: 17 % of the blocks
/// hidden, Build 0.29 -> 0.36 CPU-s; Testing/Benchmarks/RESULTS.md).
constexpr double HidingSamplesPerPixel = 2.0;

/// Samples per chunk of the sample loop.
constexpr std::size_t SampleChunk = 256;

/// The sample loop starts loading the live blocks of the chunk this many
/// chunks ahead (PrefetchAhead). On the Zen 5 EPYC of RESULTS.md, Build of the
/// 1.1M bunny took 8 % less with 2, 13 % with 4 and 12 % with 8.
constexpr std::size_t PrefetchChunks = 4;

/// Samples per cone (BuildCones), a quarter of a chunk.
constexpr std::size_t ConeBlock = AnalyticAreaEstimator::SampleBlock;
static_assert(SampleChunk % ConeBlock == 0 && SampleChunk / ConeBlock <= 32,
  "whole blocks per chunk, one bit each");

/// A cone's floats, each an array of NumberOfCones (BuildCones).
enum ConeField
{
  ConeCX, ConeCY, ConeCZ, ///< the middle of the points' bounding box
  ConeRadius,            ///< a sphere about it that holds every point
  ConeAX, ConeAY, ConeAZ, ///< the normals' mean direction (unit)
  ConeCos,               ///< cosine of the half angle that holds every normal (> 0), or 0: no cone
  ConeSin,
  ConeOffset,            ///< at most Axis . p for every point p
  ConeFields
};
} // namespace

namespace
{

/**
 * Per triangle: its plane (the area vector n, half the cross product, and
 * n . centroid) and 1 / |n| in `planes` and `inverseNorm`; returns the areas
 * |n|. Triangles with an invalid point index or no (finite) area keep zeros.
 */
std::vector<double> TrianglePlanes(
  const Scene& scene, std::vector<float>& planes, std::vector<float>& inverseNorm)
{
  const std::size_t nt = scene.GetNumberOfTriangles();
  const float* pts = scene.Points.data();
  const std::size_t np = scene.GetNumberOfPoints();
  planes.assign(4 * nt, 0.0f);
  inverseNorm.assign(nt, 0.0f);
  std::vector<double> area(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t* tri = &scene.Triangles[3 * t];
    if (tri[0] >= np || tri[1] >= np || tri[2] >= np)
    {
      continue;
    }
    const float* a = pts + 3 * tri[0];
    const float* b = pts + 3 * tri[1];
    const float* c = pts + 3 * tri[2];
    double n[3];
    scene.TriangleCross(t, n);
    for (double& x : n)
    {
      x *= 0.5; // the area vector
    }
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0) || !std::isfinite(len))
    {
      continue; // degenerate: no area, no samples
    }
    double d = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      d += n[k] * (double(a[k]) + b[k] + c[k]) / 3.0;
      planes[4 * t + k] = static_cast<float>(n[k]);
    }
    planes[4 * t + 3] = static_cast<float>(d);
    inverseNorm[t] = static_cast<float>(1.0 / len);
    area[t] = len;
  }
  return area;
}

/**
 * Per triangle the subdivision m (m x m samples; 0 without area): one sample
 * per pixel footprint of `reference` (at the distance of the centre), within
 * a budget of four times the pixels of a view beyond one sample per triangle.
 */
std::vector<int> Subdivisions(const std::vector<double>& area, const Camera& reference)
{
  const std::size_t nt = area.size();
  const double distance =
    std::sqrt(reference.Eye[0] * reference.Eye[0] + reference.Eye[1] * reference.Eye[1] +
      reference.Eye[2] * reference.Eye[2]);
  const double side = 2.0 * reference.HalfExtent / reference.Resolution *
    (reference.Proj == Projection::Perspective ? distance : 1.0);
  double footprint = side * side;
  const double budget = 4.0 * reference.Resolution * double(reference.Resolution);
  std::vector<int> m(nt, 0);
  for (int attempt = 0; attempt < 64; ++attempt)
  {
    double extra = 0.0;
    for (std::size_t t = 0; t < nt; ++t)
    {
      if (area[t] > 0.0)
      {
        // m x m samples of about SampleFootprints pixel footprints each
        const double k = std::round(std::sqrt(area[t] / (SampleFootprints * footprint)));
        m[t] = static_cast<int>(std::max(1.0, std::min<double>(k, MaximumSubdivision)));
        extra += double(m[t]) * m[t] - 1.0;
      }
    }
    if (extra <= budget)
    {
      break;
    }
    footprint *= 2.0;
  }
  return m;
}

/// Where PlaceSamples writes, from sample Next on.
struct SampleWriter
{
  float* Position[3];
  float* Normal[3];
  float* SN;
  uint32_t* SampleTriangle;
  std::size_t Next = 0;
};

/**
 * The k^2 samples of triangle t (a, b, c): the centroids of its k x k
 * sub-triangles, k(k+1)/2 upright, k(k-1)/2 inverted, each with 1 / k^2 of
 * the triangle's area vector (`plane`) and area.
 */
void PlaceSamples(std::size_t t, const float* a, const float* b, const float* c, int k,
  const float* plane, double area, SampleWriter& w)
{
  const float fraction = 1.0f / (float(k) * float(k));
  auto add = [&](double u, double v) {
    // barycentric (1 - u - v, u, v) of (a, b, c)
    for (int d = 0; d < 3; ++d)
    {
      w.Position[d][w.Next] =
        static_cast<float>((1.0 - u - v) * a[d] + u * double(b[d]) + v * double(c[d]));
      w.Normal[d][w.Next] = plane[d] * fraction;
    }
    w.SN[w.Next] = static_cast<float>(area) * fraction;
    w.SampleTriangle[w.Next] = static_cast<uint32_t>(t);
    ++w.Next;
  };
  for (int i = 0; i < k; ++i)
  {
    for (int j = 0; i + j < k; ++j)
    {
      add((i + 1.0 / 3.0) / k, (j + 1.0 / 3.0) / k);
      if (i + j < k - 1)
      {
        add((i + 2.0 / 3.0) / k, (j + 2.0 / 3.0) / k);
      }
    }
  }
}

} // namespace

void AnalyticAreaEstimator::Initialize(const Scene& scene,
  const std::vector<uint32_t>& triangleCell, std::size_t numberOfCells, const Camera& reference,
  bool solidAngle, bool cullBackFaces)
{
  // Whether the surface is closed, on a thread of its own while the samples
  // are placed (the analysis takes about as long on a closed mesh), or here
  // afterwards where no thread can be started.
  std::future<SurfaceOrientation> closed =
    RunBeside([&scene] { return ClosedOrientation(scene); });
  this->TriangleCell = triangleCell;
  this->IdentityCells = true;
  for (std::size_t t = 0; t < triangleCell.size() && this->IdentityCells; ++t)
  {
    this->IdentityCells = triangleCell[t] == t;
  }
  this->NumberOfCells = numberOfCells;
  this->SolidAngle = solidAngle;
  this->CullBackFaces = cullBackFaces;
  const std::size_t nt = scene.GetNumberOfTriangles();
  const float* pts = scene.Points.data();
  const std::vector<double> area = TrianglePlanes(scene, this->Planes, this->InverseNorm);
  const std::vector<int> m = Subdivisions(area, reference);

  // The triangles with one sample first (most of them on fine meshes: their
  // areas need no summing), then the others, each one's samples together.
  // The arrays are sized first and filled in place.
  this->NumberOfSingles = 0;
  this->NumberOfMultiples = 0;
  std::size_t samples = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    this->NumberOfSingles += m[t] == 1;
    this->NumberOfMultiples += m[t] > 1;
    samples += static_cast<std::size_t>(m[t]) * m[t];
  }
  for (std::vector<float>* a :
    { &this->X, &this->Y, &this->Z, &this->NX, &this->NY, &this->NZ, &this->SN })
  {
    a->resize(samples);
  }
  this->SampleTriangle.resize(samples);
  SampleWriter writer{ { this->X.data(), this->Y.data(), this->Z.data() },
    { this->NX.data(), this->NY.data(), this->NZ.data() }, this->SN.data(),
    this->SampleTriangle.data() };
  for (int pass = 0; pass < 2; ++pass)
  {
    for (std::size_t t = 0; t < nt; ++t)
    {
      if ((pass == 0) != (m[t] == 1) || m[t] == 0)
      {
        continue;
      }
      const uint32_t* tri = &scene.Triangles[3 * t];
      PlaceSamples(t, pts + 3 * tri[0], pts + 3 * tri[1], pts + 3 * tri[2], m[t],
        &this->Planes[4 * t], area[t], writer);
    }
  }
  this->SequentialSamples = 0;
  while (this->SequentialSamples < this->NumberOfSingles &&
    this->SampleTriangle[this->SequentialSamples] == this->SequentialSamples)
  {
    ++this->SequentialSamples;
  }
  this->Bound = BoundScene(scene);
  this->ClosedOutward = closed.get() == SurfaceOrientation::Outward;
  this->BuildCones();
}

/**
 * One cone per ConeBlock samples (for LiveBlocks and HideBlocks): the sphere about
 * the middle of the points' bounding box, the normals' cone about their
 * mean direction (no cone, cosine 0, when it is not narrower than a half
 * space), and the least offset of the points along its axis; as floats
 * rounded outwards. Samples without area (degenerate triangles) weigh
 * nothing in any view and are left out of the cone.
 */
void AnalyticAreaEstimator::BuildCones()
{
  const std::size_t ns = this->SampleTriangle.size(), nc = (ns + ConeBlock - 1) / ConeBlock;
  this->NumberOfCones = nc;
  this->Cones.assign(ConeFields * nc, 0.0f);
  float* field[ConeFields];
  for (int f = 0; f < ConeFields; ++f)
  {
    field[f] = this->Cones.data() + f * nc;
  }
  auto unitNormal = [this](std::size_t s, double u[3]) {
    const double n[3] = { this->NX[s], this->NY[s], this->NZ[s] };
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k)
    {
      u[k] = length > 0.0 ? n[k] / length : 0.0;
    }
    return length > 0.0;
  };
  for (std::size_t q = 0; q < nc; ++q)
  {
    const std::size_t first = q * ConeBlock, last = std::min(ns, first + ConeBlock);
    double low[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, high[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
    double sum[3] = { 0.0, 0.0, 0.0 }, u[3];
    bool finite = true;
    for (std::size_t s = first; s < last; ++s)
    {
      const double p[3] = { this->X[s], this->Y[s], this->Z[s] };
      unitNormal(s, u);
      finite = finite && std::isfinite(p[0] + p[1] + p[2] + u[0] + u[1] + u[2]);
      for (int k = 0; k < 3; ++k)
      {
        low[k] = std::min(low[k], p[k]);
        high[k] = std::max(high[k], p[k]);
        sum[k] += u[k];
      }
    }
    const double sumLength = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    double centre[3], axis[3];
    for (int k = 0; k < 3; ++k)
    {
      // the float centre and axis the test uses
      centre[k] = static_cast<float>(0.5 * (low[k] + high[k]));
      axis[k] = sumLength > 0.0 ? static_cast<float>(sum[k] / sumLength) : 0.0f;
    }
    double radius2 = 0.0, cosAngle = finite && sumLength > 0.0 ? 1.0 : 0.0, offset = HUGE_VAL;
    for (std::size_t s = first; s < last; ++s)
    {
      const double p[3] = { this->X[s], this->Y[s], this->Z[s] };
      const double d[3] = { p[0] - centre[0], p[1] - centre[1], p[2] - centre[2] };
      radius2 = std::max(radius2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      offset = std::min(offset, axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2]);
      if (unitNormal(s, u))
      {
        cosAngle = std::min(cosAngle, u[0] * axis[0] + u[1] * axis[1] + u[2] * axis[2]);
      }
    }
    // Outwards by far more than the rounding above and to float.
    const double radius = std::sqrt(radius2) * (1.0 + 1e-6) + 1e-30;
    cosAngle = cosAngle - 1e-6;
    for (int k = 0; k < 3; ++k)
    {
      field[ConeCX + k][q] = static_cast<float>(centre[k]);
      field[ConeAX + k][q] = static_cast<float>(axis[k]);
    }
    field[ConeRadius][q] = static_cast<float>(radius);
    field[ConeCos][q] = cosAngle > 0.0 ? static_cast<float>(cosAngle) : 0.0f;
    field[ConeSin][q] = cosAngle > 0.0 ? static_cast<float>(std::sqrt(1.0 - cosAngle * cosAngle) + 1e-6) : 1.0f;
    field[ConeOffset][q] = static_cast<float>(offset - 1e-6 * (std::abs(offset) + radius));
  }
}

/**
 * Where Build's sample loop puts the one-sample triangles' entries (with one
 * cell per triangle), a chunk of samples at a time while its weights are in
 * L1: appended to H from entry Out on where visible (weight > 0), their
 * weights summed into Partial[s % 4] in order, and with BitWords each one's
 * bit set where visible. The sample loop's first Count samples are singles.
 */
struct SingleSink
{
  std::size_t Count = 0;
  ViewHistogram* H = nullptr;
  std::size_t Out = 0;
  double Partial[4] = { 0.0, 0.0, 0.0, 0.0 };
  uint64_t* BitWords = nullptr; ///< zeroed by the caller
  bool Vector = false;          ///< AppendSinglesAVX2 may run
  /// Appends samples [first, first + n) of the loop (`first` a multiple of
  /// eight): their weights `w` and triangles `triangle`, or where that is
  /// null the triangles firstTriangle, firstTriangle + 1, ...
  void Append(const float* w, const uint32_t* triangle, uint32_t firstTriangle,
    std::size_t first, std::size_t n);
};

namespace
{
enum WeighMode
{
  PerspectiveSolidAngle = 0,
  PerspectivePixels = 1,
  Orthographic = 2
};

/// Per-thread buffers of Build (reused from view to view).
struct BuildBuffers
{
  std::vector<float> Visible, PixelDepths;
  std::vector<uint32_t> Cells;
};

} // namespace

/// The camera, as the floats the sample loop works in.
struct ViewConstants
{
  float E[3], F[3], X[3], Y[3]; ///< eye, forward, right, up
  float halfExtent, invHalfExtent, toPixel, toCentre, maxPixel, pixelSide, perPixelArea, cull;
  int R;
  uint32_t nt; ///< number of triangles
  bool perspective;
};

namespace
{

/// 1 / the depth along F of the point at r from the eye (perspective), at
/// least 1e-6: the one definition for ProjectToPixel, MarkBlocks' pixels and
/// the weights from bits.
ITAO_ALWAYS_INLINE inline float InverseDepth(const float F[3], float r0, float r1, float r2)
{
  return 1.0f / std::max(r0 * F[0] + r1 * F[1] + r2 * F[2], 1e-6f);
}

/**
 * A sample's share of the projected area before culling: from its area
 * vector's component along F, nF, and its norm (orthographic), or from
 * |N . r|, the norm, |r|^2, |r| and 1 / depth, iz (perspective). `inv`
 * is 1 / (|r|^3 cosineD), which the sheet tolerance shares (perspective).
 * The one definition for Build and for the weights from bits, so that both
 * give the same bits.
 */
template <int Mode>
ITAO_ALWAYS_INLINE inline float AreaShare(float anr, float nF, float norm, float d2, float d,
  float iz, float perPixelArea, float& inv)
{
  if (Mode == Orthographic)
  {
    // footprint: the pixel side; cosine |nF| / |N|
    inv = 1.0f;
    return std::fabs(nF) * perPixelArea;
  }
  // footprint z pixelSide, over the cosine max(|nr| / (|N| d), MinimumCosine)
  // at the sample; the solid angle |nr| / d^3 shares the division.
  const float cosineD = std::max(anr, MinimumCosine * norm * d); // |N| d cos
  inv = 1.0f / (d2 * d * cosineD);
  return Mode == PerspectiveSolidAngle ? anr * cosineD * inv : anr * iz * iz * iz * perPixelArea;
}

/**
 * The pixel (i, j) that the point at r from the eye falls in, and 1 / its
 * depth (perspective; 1 orthographic). The one definition for the sample
 * loop and for MarkBlocks, so that both find the same pixel to the bit.
 */
template <int Mode>
ITAO_ALWAYS_INLINE inline void ProjectToPixel(const ViewConstants& c, float r0, float r1,
  float r2, float& iz, int32_t& i, int32_t& j)
{
  const float x = r0 * c.X[0] + r1 * c.X[1] + r2 * c.X[2];
  const float y = r0 * c.Y[0] + r1 * c.Y[1] + r2 * c.Y[2];
  float u, v;
  if (Mode == Orthographic)
  {
    iz = 1.0f;
    u = x * c.invHalfExtent;
    v = y * c.invHalfExtent;
  }
  else
  {
    iz = InverseDepth(c.F, r0, r1, r2);
    u = x * iz * c.invHalfExtent;
    v = y * iz * c.invHalfExtent;
  }
  // Clamped first, so that truncation is floor.
  i = static_cast<int32_t>(std::min(c.maxPixel, std::max(0.0f, (u + 1.0f) * c.toPixel)));
  j = static_cast<int32_t>(std::min(c.maxPixel, std::max(0.0f, (v + 1.0f) * c.toPixel)));
}

/// What the sample loop reads and writes.
struct SampleArrays
{
  std::size_t ns;
  const float *px, *py, *pz, *nx, *ny, *nz, *sn;
  const uint32_t* sampleTriangle;
  /// Samples [0, sequential) are of triangles firstTriangle + s: their
  /// sampleTriangle need not be read
  std::size_t sequential;
  uint32_t firstTriangle;
  const uint32_t* cellOf;
  const uint32_t* image;
  const float* pixelDepths;
  const uint64_t* bitsIn; ///< not null: the visibility from a previous Build
  uint64_t* bitsOut;      ///< not null: where Build writes the visibility
  float* visible;
  /// Not null: each sample's pixel (i | j << 16), as MarkBlocks found it
  const uint32_t* given;
  /// Not null: where the first sink->Count samples' weights go (not to `visible`)
  SingleSink* sink;
  /// Not null: per block of ConeBlock samples, 0 where every sample weighs
  /// nothing (LiveBlocks), 1 elsewhere
  const uint8_t* live;
};

/**
 * Whether every point within `radius` of a cone's centre C, with a normal
 * within its half angle (cosine cosA > 0, sine sinA) of its unit axis, faces
 * away from the eye E, by LiveBlocks' two bounds: D = Axis . (C - E), P =
 * |Axis x (C - E)|, L = |C - E|, ahead = Offset - Axis . E.
 */
ITAO_ALWAYS_INLINE inline bool FacesAway(
  float D, float P, float L, float radius, float cosA, float sinA, float ahead)
{
  const float margin = 1e-3f * (L + radius);
  const bool sphere = D * cosA - P * sinA - radius > margin;
  const bool slab = (ahead > 0.0f) & (cosA * ahead - sinA * (L + radius) > margin);
  return (cosA > 0.0f) & (sphere | slab);
}

/**
 * For each cone of BuildCones, 0 where every sample of its block faces
 * away from the eye E (N . (p - E) > 0: it weighs nothing where back faces
 * are culled), 1 where that is not proven. The margin of 1e-3 of the
 * distance is far more than any rounding of these float products or the
 * sample loop's can cross. Two lower bounds of N . (p - E) / |N| for a
 * point p within Radius of the centre C (at distance L from E) and a
 * normal within the half angle A of the unit Axis: with D = Axis . (C - E)
 * and P = |Axis x (C - E)|, L cos(B + A) - Radius = D cos A - P sin A -
 * Radius (the sphere); and where Axis . (p - E) >= Offset - Axis . E > 0,
 * cos A (Offset - Axis . E) - sin A (L + Radius) (the slab, exact for a
 * flat block). Branch-free, so that it vectorises.
 */
void LiveBlocks(const float* __restrict cones, std::size_t nc, const float E[3],
  uint8_t* __restrict live)
{
  const float E0 = E[0], E1 = E[1], E2 = E[2];
  const float* __restrict cx = cones + ConeCX * nc;
  const float* __restrict cy = cones + ConeCY * nc;
  const float* __restrict cz = cones + ConeCZ * nc;
  const float* __restrict radius = cones + ConeRadius * nc;
  const float* __restrict ax = cones + ConeAX * nc;
  const float* __restrict ay = cones + ConeAY * nc;
  const float* __restrict az = cones + ConeAZ * nc;
  const float* __restrict cosA = cones + ConeCos * nc;
  const float* __restrict sinA = cones + ConeSin * nc;
  const float* __restrict offset = cones + ConeOffset * nc;
  for (std::size_t q = 0; q < nc; ++q)
  {
    const float w0 = cx[q] - E0, w1 = cy[q] - E1, w2 = cz[q] - E2;
    const float L = std::sqrt(w0 * w0 + w1 * w1 + w2 * w2);
    const float D = ax[q] * w0 + ay[q] * w1 + az[q] * w2;
    const float p0 = ay[q] * w2 - az[q] * w1, p1 = az[q] * w0 - ax[q] * w2,
                p2 = ax[q] * w1 - ay[q] * w0;
    const float P = std::sqrt(p0 * p0 + p1 * p1 + p2 * p2);
    const float ahead = offset[q] - (ax[q] * E0 + ay[q] * E1 + az[q] * E2);
    live[q] = !FacesAway(D, P, L, radius[q], cosA[q], sinA[q], ahead);
  }
}

/**
 * A view's image and depths in tiles of Side x Side pixels, for HideBlocks:
 * per tile the farthest depth of the pixels that show a front face (depth >
 * 0; 0 where none does), the farthest |depth| of the others (a back face; 0
 * where none), and the farthest |depth| of all its pixels, infinite where
 * one shows nothing. A depth that is not finite makes all three infinite.
 */
struct ViewTiles
{
  static constexpr int Side = 8;
  int PerRow = 0;
  std::vector<float> Front, Back, All;

  void Fill(const uint32_t* image, const float* depths, int R, uint32_t nt)
  {
    this->PerRow = (R + Side - 1) / Side;
    const std::size_t n = static_cast<std::size_t>(this->PerRow) * this->PerRow;
    this->Front.assign(n, 0.0f);
    this->Back.assign(n, 0.0f);
    this->All.assign(n, 0.0f);
    for (int j = 0; j < R; ++j)
    {
      const std::size_t row = static_cast<std::size_t>(j / Side) * this->PerRow;
      const uint32_t* ids = image + static_cast<std::size_t>(j) * R;
      const float* ds = depths + static_cast<std::size_t>(j) * R;
      for (int i0 = 0; i0 < R; i0 += Side)
      {
        float front = 0.0f, back = 0.0f;
        bool empty = false;
        for (int i = i0; i < std::min(R, i0 + Side); ++i)
        {
          const bool hit = ids[i] - 1u < nt; // background (0) wraps
          const float d = hit ? ds[i] : 0.0f;
          empty |= !hit;
          const float far = std::isfinite(d) ? std::fabs(d) : HUGE_VALF;
          front = std::max(front, d > 0.0f || !std::isfinite(d) ? far : 0.0f);
          back = std::max(back, d <= 0.0f || !std::isfinite(d) ? far : 0.0f);
        }
        const std::size_t k = row + i0 / Side;
        this->Front[k] = std::max(this->Front[k], front);
        this->Back[k] = std::max(this->Back[k], back);
        this->All[k] = std::max(this->All[k], empty ? HUGE_VALF : std::max(front, back));
      }
    }
  }
};

/// Blocks per chunk of HideBlocks, and what BoundBlocks finds for each.
constexpr std::size_t BoundChunk = 256;
struct BlockBounds
{
  /// The least depth at which a sample's plane can cross its pixel's
  /// centre ray; 0 where no bound is proven
  alignas(64) float Nearest[BoundChunk];
  alignas(64) float Slack[BoundChunk];  ///< the largest sheet tolerance of a sample
  alignas(64) float Away[BoundChunk];   ///< 1 where every sample faces away, else 0
  alignas(64) int32_t I0[BoundChunk], I1[BoundChunk], J0[BoundChunk], J1[BoundChunk]; ///< pixels
};

/// The pixel index of the image-plane coordinate u (in [-1, 1] inside),
/// moved by `margin` pixels, clamped to the image.
ITAO_ALWAYS_INLINE inline int32_t ClampedPixel(float u, float margin, float toPixel, float last)
{
  return static_cast<int32_t>(std::min(last, std::max(0.0f, (u + 1.0f) * toPixel + margin)));
}

/**
 * The bounds of HideBlocks for the cones [q0, q0 + m), branch-free so that
 * it vectorises. A sample's plane crosses its pixel's centre ray at the
 * depth t, its point lies at the depth z: t / z - 1 = N . (dp - dc) / N .
 * dc, where dp and dc are the directions F + u X + v Y to the point and to
 * the centre, at most half a pixel's diagonal (0.7072 pixelSide) apart.
 * With cmin a bound on |cos| between the block's normals and the centres'
 * rays (the cone's half angle, the sphere's and half a pixel's angular radii
 * about the angle between the axis and the direction to the sphere), t >= zl
 * (1 - 0.7072 pixelSide / cmin), zl the sphere's nearest depth (Nearest).
 * The sheet tolerance is at most SheetTolerance / MinimumCosine pixelSide
 * zh (Slack). The pixels: u = x / z over the sphere's box in (x, z), and v,
 * clamped as the sample loop clamps. Away: FacesAway.
 */
ITAO_ALWAYS_INLINE inline void BoundBlocks(const ViewConstants& c, const float* __restrict cones,
  std::size_t nc, std::size_t q0, std::size_t m, BlockBounds& b)
{
  const float E0 = c.E[0], E1 = c.E[1], E2 = c.E[2], F0 = c.F[0], F1 = c.F[1], F2 = c.F[2];
  const float X0 = c.X[0], X1 = c.X[1], X2 = c.X[2], Y0 = c.Y[0], Y1 = c.Y[1], Y2 = c.Y[2];
  const float lastPixel = static_cast<float>(c.R - 1);
  const float toPixel = c.toPixel, invHalfExtent = c.invHalfExtent;
  const float offset = 0.7072f * c.pixelSide; // |dp - dc|, and the sine of its angle
  const float sinG = std::min(1.0f, offset), cosG = std::sqrt(1.0f - sinG * sinG);
  const float tolerance = SheetTolerance / MinimumCosine * c.pixelSide;
  const float* __restrict cx = cones + ConeCX * nc + q0;
  const float* __restrict cy = cones + ConeCY * nc + q0;
  const float* __restrict cz = cones + ConeCZ * nc + q0;
  const float* __restrict radius = cones + ConeRadius * nc + q0;
  const float* __restrict ax = cones + ConeAX * nc + q0;
  const float* __restrict ay = cones + ConeAY * nc + q0;
  const float* __restrict az = cones + ConeAZ * nc + q0;
  const float* __restrict cosAs = cones + ConeCos * nc + q0;
  const float* __restrict sinAs = cones + ConeSin * nc + q0;
  const float* __restrict offsets = cones + ConeOffset * nc + q0;
  for (std::size_t k = 0; k < m; ++k)
  {
    const float cosA = cosAs[k], sinA = sinAs[k], rho = radius[k];
    const float w0 = cx[k] - E0, w1 = cy[k] - E1, w2 = cz[k] - E2;
    const float L2 = w0 * w0 + w1 * w1 + w2 * w2;
    const float zc = w0 * F0 + w1 * F1 + w2 * F2;
    const float zl = zc - rho, zh = zc + rho;
    const float L = std::sqrt(L2), invL = 1.0f / L;
    const float D = ax[k] * w0 + ay[k] * w1 + az[k] * w2;
    const float p0 = ay[k] * w2 - az[k] * w1, p1 = az[k] * w0 - ax[k] * w2,
                p2 = ax[k] * w1 - ay[k] * w0;
    const float P = std::sqrt(p0 * p0 + p1 * p1 + p2 * p2);
    const float cosB = D * invL, sinB = P * invL;
    const float sinS = std::min(1.0f, rho * invL), cosS = std::sqrt(1.0f - sinS * sinS);
    const float cosAS = cosA * cosS - sinA * sinS, sinAS = sinA * cosS + cosA * sinS;
    const float cosD = cosAS * cosG - sinAS * sinG, sinD = sinAS * cosG + cosAS * sinG;
    const float cmin = std::max(cosB * cosD - sinB * sinD, -(cosB * cosD + sinB * sinD));
    const float nearest = zl * (1.0f - 1.001f * offset / std::max(cmin, 0.02f));
    const bool bounded = (cosA > 0.0f) & (zl > 1e-3f * zh) & (L2 > rho * rho) &
      (cosD > 0.0f) & (cmin > 0.02f) & (nearest > 0.0f);
    b.Nearest[k] = bounded ? nearest : 0.0f;
    b.Slack[k] = tolerance * zh;
    const float ahead = offsets[k] - (ax[k] * E0 + ay[k] * E1 + az[k] * E2);
    b.Away[k] = FacesAway(D, P, L, rho, cosA, sinA, ahead) ? 1.0f : 0.0f;
    const float izl = 1.0f / std::max(zl, 1e-30f), izh = 1.0f / zh;
    const float xc = w0 * X0 + w1 * X1 + w2 * X2;
    const float yc = w0 * Y0 + w1 * Y1 + w2 * Y2;
    const float ul = std::min((xc - rho) * izl, (xc - rho) * izh) * invHalfExtent;
    const float uh = std::max((xc + rho) * izl, (xc + rho) * izh) * invHalfExtent;
    const float vl = std::min((yc - rho) * izl, (yc - rho) * izh) * invHalfExtent;
    const float vh = std::max((yc + rho) * izl, (yc + rho) * izh) * invHalfExtent;
    b.I0[k] = ClampedPixel(ul, -0.01f, toPixel, lastPixel);
    b.I1[k] = ClampedPixel(uh, 0.01f, toPixel, lastPixel);
    b.J0[k] = ClampedPixel(vl, -0.01f, toPixel, lastPixel);
    b.J1[k] = ClampedPixel(vh, 0.01f, toPixel, lastPixel);
  }
}

/// BoundBlocks as a kernel of RunVectorised.
struct BoundKernel
{
  static ITAO_ALWAYS_INLINE inline void Run(const ViewConstants& c, const float* const& cones,
    const std::size_t& nc, const std::size_t& q0, const std::size_t& m, BlockBounds* const& b)
  {
    BoundBlocks(c, cones, nc, q0, m, *b);
  }
};

/**
 * Whether the sample loop finds no sample of block k of `b` visible, by the
 * tiles its pixels lie in: where its planes lie behind the farthest surface
 * plus the tolerance and every pixel shows a surface (ViewTiles::All); or,
 * where every sample faces away (such a sample is never visible on the
 * background, and behind a front face only in front of it by the
 * tolerance), behind the farthest front face and the farthest back face
 * plus the tolerance. Margins of 1e-3, far beyond the float rounding of
 * either loop.
 */
bool IsHidden(const BlockBounds& b, std::size_t k, const ViewTiles& tiles)
{
  float front = 0.0f, back = 0.0f, all = 0.0f;
  for (int tj = b.J0[k] / ViewTiles::Side; tj <= b.J1[k] / ViewTiles::Side; ++tj)
  {
    const std::size_t row = static_cast<std::size_t>(tj) * tiles.PerRow;
    for (int ti = b.I0[k] / ViewTiles::Side; ti <= b.I1[k] / ViewTiles::Side; ++ti)
    {
      front = std::max(front, tiles.Front[row + ti]);
      back = std::max(back, tiles.Back[row + ti]);
      all = std::max(all, tiles.All[row + ti]);
    }
  }
  const float t = b.Nearest[k], slack = b.Slack[k], pad = 1e-3f * slack;
  return b.Away[k] > 0.0f ? (t > 1.001f * front + pad) & (t > 1.001f * (back + slack) + pad)
                          : t > 1.001f * (all + slack) + pad;
}

/**
 * Clears live[q] for each block of ConeBlock samples that the view's image
 * proves hidden (BoundBlocks, IsHidden), where the sample loop would find
 * every sample not visible: one cell per triangle, a perspective view.
 */
void HideBlocks(const ViewConstants& c, const float* cones, std::size_t nc,
  const ViewTiles& tiles, uint8_t* live)
{
  thread_local BlockBounds b;
  for (std::size_t q0 = 0; q0 < nc; q0 += BoundChunk)
  {
    const std::size_t m = std::min(BoundChunk, nc - q0);
    RunVectorised<BoundKernel>(c, cones, nc, q0, m, &b);
    for (std::size_t k = 0; k < m; ++k)
    {
      if (live[q0 + k] && b.Nearest[k] > 0.0f && IsHidden(b, k, tiles))
      {
        live[q0 + k] = 0;
      }
    }
  }
}

/// Whether any of the bits of `samples` samples (from the first bit of
/// `words` on) is set.
ITAO_ALWAYS_INLINE inline bool AnyBitSet(const uint64_t* words, std::size_t samples)
{
  uint64_t any = 0;
  for (std::size_t w = 0; w * 64 < samples; ++w)
  {
    any |= words[w];
  }
  return any != 0;
}

/// For each byte, its eight bits as eight bytes of 0 or 1 (bit b: byte b).
struct ByteLanesTable
{
  uint64_t Lanes[256];
  ByteLanesTable()
  {
    for (int v = 0; v < 256; ++v)
    {
      unsigned char lanes[8];
      for (int b = 0; b < 8; ++b)
      {
        lanes[b] = static_cast<unsigned char>((v >> b) & 1);
      }
      std::memcpy(&this->Lanes[v], lanes, 8);
    }
  }
};
const ByteLanesTable ByteToLanes;

/// The weights of a chunk of m samples from s0 on: the first `singles` of
/// them to the sink, the others to `visible`. The chunk's triangles are
/// `sampleTriangle`, or where that is null firstTriangle + s.
ITAO_ALWAYS_INLINE inline void EmitChunk(const float* chunkVisible, std::size_t s0, std::size_t m,
  std::size_t singles, const uint32_t* sampleTriangle, uint32_t firstTriangle, float* visible,
  SingleSink* sink)
{
  if (singles > 0)
  {
    sink->Append(chunkVisible, sampleTriangle ? sampleTriangle + s0 : nullptr,
      firstTriangle + static_cast<uint32_t>(s0), s0, singles);
  }
  std::copy(chunkVisible + singles, chunkVisible + m, visible + s0 + singles);
}

/// A chunk's values per sample between the stages of SampleLoop, on its stack.
struct ChunkBuffers
{
  alignas(64) uint32_t Pixel[SampleChunk];   ///< the pixel the sample falls in
  alignas(64) uint32_t ShownId[SampleChunk]; ///< the id image at that pixel
  alignas(64) float ShownDepth[SampleChunk]; ///< its depth (undefined on background, then unused)
  alignas(64) float Weight[SampleChunk];     ///< the share of projected area (0 when culled)
  alignas(64) float Numerator[SampleChunk];  ///< the plane's depth on the pixel's centre ray
  alignas(64) float Denominator[SampleChunk]; ///< is Numerator / Denominator
  alignas(64) float Sheet[SampleChunk];      ///< the sheet tolerance at that depth
  alignas(64) float Facing[SampleChunk];     ///< 1: front-facing, -1: back-facing
  alignas(64) uint8_t Seen[SampleChunk];     ///< 1: visible
  alignas(64) float Visible[SampleChunk];    ///< the weight where visible, 0 elsewhere
};
static_assert(SampleChunk % 64 == 0, "whole words of visibility bits per chunk");

/// Whether bit b of `liveMask` is set for the block of ConeBlock samples
/// that starts at chunk sample b0 (bit b: block b).
ITAO_ALWAYS_INLINE inline bool IsLive(unsigned liveMask, std::size_t b0)
{
  return (liveMask >> (b0 / ConeBlock)) & 1u;
}

/// The end of the block that starts at chunk sample b0, in a chunk of m.
ITAO_ALWAYS_INLINE inline std::size_t BlockEnd(std::size_t b0, std::size_t m)
{
  return std::min(m, b0 + ConeBlock);
}

/// The mask of a chunk's `blocks` blocks from `firstBlock` on that may weigh
/// something (LiveBlocks, HideBlocks).
ITAO_ALWAYS_INLINE inline unsigned LiveMask(
  const uint8_t* live, std::size_t firstBlock, std::size_t blocks)
{
  unsigned mask = 0;
  for (std::size_t b = 0; b < blocks; ++b)
  {
    mask |= static_cast<unsigned>(live[firstBlock + b]) << b;
  }
  return mask;
}

/// A chunk of which no sample weighs anything: nothing visible, no bit set.
/// The sink, which would add only zeros, is skipped (a sum of non-negative
/// weights plus zero is the same sum).
ITAO_ALWAYS_INLINE inline void SkipChunk(std::size_t s0, std::size_t m, std::size_t singles,
  float* visible, uint64_t* bitsOut)
{
  std::fill(visible + s0 + singles, visible + s0 + m, 0.0f);
  if (bitsOut)
  {
    std::fill(bitsOut + (s0 >> 6), bitsOut + ((s0 + m + 63) >> 6), uint64_t(0));
  }
}

/// The blocks left out of `liveMask`, as weightless and unseen.
ITAO_ALWAYS_INLINE inline void ClearDeadBlocks(
  unsigned liveMask, std::size_t m, ChunkBuffers& b)
{
  for (std::size_t b0 = 0; b0 < m; b0 += ConeBlock)
  {
    if (!IsLive(liveMask, b0))
    {
      std::fill(b.Visible + b0, b.Visible + BlockEnd(b0, m), 0.0f);
      std::fill(b.Seen + b0, b.Seen + BlockEnd(b0, m), uint8_t(0));
    }
  }
}

/**
 * The arithmetic of the chunk of m samples from s0 on, for the live ones:
 * the pixel each falls in (MarkBlocks' `given` one where there is one),
 * its share of the projected area, the depth at which its plane crosses
 * that pixel's centre ray (as numerator and denominator), the sheet
 * tolerance, and its facing.
 */
template <int Mode, bool Given>
ITAO_ALWAYS_INLINE inline void ChunkGeometry(const ViewConstants& projection, std::size_t s0,
  std::size_t m, unsigned liveMask, const float* __restrict px, const float* __restrict py,
  const float* __restrict pz, const float* __restrict nx, const float* __restrict ny,
  const float* __restrict nz, const float* __restrict sn, const uint32_t* __restrict given,
  ChunkBuffers& b)
{
  const float E0 = projection.E[0], E1 = projection.E[1], E2 = projection.E[2];
  const float F0 = projection.F[0], F1 = projection.F[1], F2 = projection.F[2];
  const float X0 = projection.X[0], X1 = projection.X[1], X2 = projection.X[2];
  const float Y0 = projection.Y[0], Y1 = projection.Y[1], Y2 = projection.Y[2];
  const float halfExtent = projection.halfExtent;
  const float toCentre = projection.toCentre;
  const float tolerancePerDepth = SheetTolerance * projection.pixelSide;
  const float perPixelArea = projection.perPixelArea, cull = projection.cull;
  const int R = projection.R;
  for (std::size_t b0 = 0; b0 < m; b0 += ConeBlock)
  {
    if (!IsLive(liveMask, b0))
    {
      continue;
    }
    for (std::size_t k = b0, b1 = BlockEnd(b0, m); k < b1; ++k)
    {
      const std::size_t s = s0 + k;
      const float r0 = px[s] - E0, r1 = py[s] - E1, r2 = pz[s] - E2;
      const float n0 = nx[s], n1 = ny[s], n2 = nz[s];
      const float nr = n0 * r0 + n1 * r1 + n2 * r2; // < 0: front-facing
      const float nX = n0 * X0 + n1 * X1 + n2 * X2;
      const float nY = n0 * Y0 + n1 * Y1 + n2 * Y2;
      const float nF = n0 * F0 + n1 * F1 + n2 * F2;
      // The pixel the point falls in.
      float iz;
      int32_t i, j;
      if (Given)
      {
        // MarkBlocks' pixel (ProjectToPixel's, to the bit), and 1 / depth
        // as ProjectToPixel has it where the weight needs it
        i = static_cast<int32_t>(given[s] & 0xFFFFu);
        j = static_cast<int32_t>(given[s] >> 16);
        iz = Mode == PerspectivePixels ? InverseDepth(projection.F, r0, r1, r2) : 1.0f;
      }
      else
      {
        ProjectToPixel<Mode>(projection, r0, r1, r2, iz, i, j);
      }
      const float anr = std::fabs(nr), norm = sn[s];
      const bool front = nr < 0.0f;
      b.Pixel[k] = static_cast<uint32_t>(j * R + i);
      // The ray through that pixel's centre: from the eye along
      // F + cx X + cy Y (perspective), or from E + cx X + cy Y along F. The
      // plane crosses it at depth num / den.
      const float cx = (static_cast<float>(i) + 0.5f) * toCentre - halfExtent;
      const float cy = (static_cast<float>(j) + 0.5f) * toCentre - halfExtent;
      float a, num, den, tolerance;
      if (Mode == Orthographic)
      {
        float unused;
        a = AreaShare<Mode>(anr, nF, norm, 0.0f, 0.0f, iz, perPixelArea, unused);
        num = nr - cx * nX - cy * nY;
        den = nF;
        tolerance = tolerancePerDepth * norm / std::max(std::fabs(nF), MinimumCosine * norm);
      }
      else
      {
        const float z = r0 * F0 + r1 * F1 + r2 * F2;
        const float d2 = r0 * r0 + r1 * r1 + r2 * r2;
        const float d = std::sqrt(d2);
        float inv;
        a = AreaShare<Mode>(anr, nF, norm, d2, d, iz, perPixelArea, inv);
        num = nr;
        den = nF + cx * nX + cy * nY;
        tolerance = tolerancePerDepth * std::fabs(z) * norm * d * (d2 * d) * inv;
      }
      // Culling: back-facing samples weigh nothing.
      b.Weight[k] = front ? a : a * (1.0f - cull);
      b.Facing[k] = front ? 1.0f : -1.0f;
      b.Numerator[k] = num;
      b.Denominator[k] = den;
      b.Sheet[k] = tolerance;
    }
  }
}

/**
 * The share of the projected area of each of the chunk's m samples from s0
 * on (0 where culled), into Weight, as ChunkGeometry computes it: the loop
 * from bits needs no pixel, plane or tolerance, which cost more than the
 * weight itself.
 */
template <int Mode>
ITAO_ALWAYS_INLINE inline void WeightChunk(const ViewConstants& projection, std::size_t s0,
  std::size_t m, const float* __restrict px, const float* __restrict py,
  const float* __restrict pz, const float* __restrict nx, const float* __restrict ny,
  const float* __restrict nz, const float* __restrict sn, ChunkBuffers& b)
{
  const float E0 = projection.E[0], E1 = projection.E[1], E2 = projection.E[2];
  const float F0 = projection.F[0], F1 = projection.F[1], F2 = projection.F[2];
  const float perPixelArea = projection.perPixelArea, cull = projection.cull;
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t s = s0 + k;
    const float r0 = px[s] - E0, r1 = py[s] - E1, r2 = pz[s] - E2;
    const float n0 = nx[s], n1 = ny[s], n2 = nz[s];
    const float nr = n0 * r0 + n1 * r1 + n2 * r2; // < 0: front-facing
    const float nF = n0 * F0 + n1 * F1 + n2 * F2;
    const float iz = Mode == PerspectivePixels ? InverseDepth(projection.F, r0, r1, r2) : 1.0f;
    const float d2 = r0 * r0 + r1 * r1 + r2 * r2;
    float inv;
    const float a =
      AreaShare<Mode>(std::fabs(nr), nF, sn[s], d2, std::sqrt(d2), iz, perPixelArea, inv);
    b.Weight[k] = nr < 0.0f ? a : a * (1.0f - cull);
  }
}

/// The id and depth at each live sample's pixel. On their own: vectorised
/// together with the test, the emulated gathers ran out of registers and
/// spilled most of the loop.
ITAO_ALWAYS_INLINE inline void LookUpChunk(std::size_t m, unsigned liveMask,
  const uint32_t* __restrict image, const float* __restrict pixelDepths, ChunkBuffers& b)
{
  for (std::size_t b0 = 0; b0 < m; b0 += ConeBlock)
  {
    if (!IsLive(liveMask, b0))
    {
      continue;
    }
    for (std::size_t k = b0, b1 = BlockEnd(b0, m); k < b1; ++k)
    {
      const uint32_t p = b.Pixel[k];
      b.ShownId[k] = image[p];
      b.ShownDepth[k] = pixelDepths[p];
    }
  }
}

/**
 * Whether each live sample of the chunk from s0 on is visible (the sample
 * loop's rule, SampleLoop), into Seen, and its weight if so into Visible.
 * Without `Identity` a pixel showing another triangle of the sample's cell
 * shows the sample too. `Sequential`: sample s is of triangle firstTriangle + s.
 */
template <bool Identity, bool Sequential>
ITAO_ALWAYS_INLINE inline void TestChunk(uint32_t nt, std::size_t s0, std::size_t m,
  unsigned liveMask, const uint32_t* __restrict sampleTriangle, uint32_t firstTriangle,
  const uint32_t* __restrict cellOf, ChunkBuffers& b)
{
  for (std::size_t b0 = 0; b0 < m; b0 += ConeBlock)
  {
    if (!IsLive(liveMask, b0))
    {
      continue;
    }
    for (std::size_t k = b0, b1 = BlockEnd(b0, m); k < b1; ++k)
    {
      const std::size_t s = s0 + k;
      const bool front = b.Facing[k] > 0.0f;
      const float tolerance = b.Sheet[k];
      const uint32_t t =
        Sequential ? firstTriangle + static_cast<uint32_t>(s) : sampleTriangle[s];
      const uint32_t q = b.ShownId[k] - 1u; // background (0) wraps to 2^32 - 1
      const float dq = b.ShownDepth[k];
      const bool hit = q < nt;
      bool shown = (q == t) | (!hit & front);
      if (!Identity)
      {
        // another triangle of the same cell (the index clamped: an
        // unconditional load keeps the loop vectorisable)
        const uint32_t qc = cellOf[std::min(q, nt - 1u)], tc = cellOf[t];
        shown = shown | (hit & (qc == tc));
      }
      const bool farSide = !front & (dq > 0.0f);
      // plane depth num / den <= bound, multiplied out (no division)
      const float den = b.Denominator[k];
      const float bound = (std::fabs(dq) + (farSide ? -tolerance : tolerance)) * den;
      const bool negative = den < 0.0f;
      const bool notInFront =
        (negative & (b.Numerator[k] >= bound)) | (!negative & (b.Numerator[k] <= bound));
      const bool isVisible = shown | (hit & notInFront);
      b.Seen[k] = isVisible;
      b.Visible[k] = isVisible ? b.Weight[k] : 0.0f;
    }
  }
}

/**
 * Visibility from a previous Build (the chunk's `words`): only the weights
 * count, the same bits. The words are spread to one byte per sample first,
 * eight at a time: testing each sample's bit in its word would vectorise
 * into emulated gathers.
 */
ITAO_ALWAYS_INLINE inline void WeightsFromBits(
  const uint64_t* words, std::size_t m, ChunkBuffers& b)
{
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(words);
  for (std::size_t w = 0; w * 8 < m; ++w)
  {
    std::memcpy(b.Seen + 8 * w, &ByteToLanes.Lanes[bytes[w]], 8);
  }
  for (std::size_t k = 0; k < m; ++k)
  {
    b.Visible[k] = b.Seen[k] ? b.Weight[k] : 0.0f;
  }
}

/// The chunk's m visibility bytes as bits, into `words`.
ITAO_ALWAYS_INLINE inline void PackBits(const uint8_t* seen, std::size_t m, uint64_t* words)
{
  for (std::size_t w = 0; w * 64 < m; ++w)
  {
    uint64_t word = 0;
    const std::size_t n = std::min<std::size_t>(64, m - w * 64);
    for (std::size_t k = 0; k < n; ++k)
    {
      word |= static_cast<uint64_t>(seen[w * 64 + k]) << k;
    }
    words[w] = word;
  }
}

/// Starts loading the live blocks of the chunk of m samples from s0 on of
/// each of the `n` arrays of 4-byte values into the cache. The dead blocks
/// leave gaps in the streams, at each of which the hardware's prefetcher
/// starts again: Build waited for memory (Testing/Benchmarks/RESULTS.md).
ITAO_ALWAYS_INLINE inline void PrefetchChunk(
  std::size_t s0, std::size_t m, unsigned liveMask, const void* const* arrays, std::size_t n)
{
  constexpr std::size_t PerLine = 64 / 4;
  for (std::size_t b0 = 0; b0 < m; b0 += ConeBlock)
  {
    if (!IsLive(liveMask, b0))
    {
      continue;
    }
    for (std::size_t k = s0 + b0, k1 = s0 + BlockEnd(b0, m); k < k1; k += PerLine)
    {
      for (std::size_t a = 0; a < n; ++a)
      {
        __builtin_prefetch(static_cast<const uint32_t*>(arrays[a]) + k);
      }
    }
  }
}

/// The live blocks of the chunk `PrefetchChunks` chunks after the one from
/// s0 on, into the cache (PrefetchChunk): the n arrays, but for the last one
/// (the triangles) where that chunk lies in the first `sequential` samples,
/// which do not read it.
ITAO_ALWAYS_INLINE inline void PrefetchAhead(std::size_t s0, std::size_t ns,
  std::size_t sequential, const uint8_t* live, const void* const* arrays, std::size_t n)
{
  const std::size_t p0 = s0 + PrefetchChunks * SampleChunk;
  if (p0 < ns)
  {
    const std::size_t m = std::min(SampleChunk, ns - p0);
    PrefetchChunk(p0, m, LiveMask(live, p0 / ConeBlock, (m + ConeBlock - 1) / ConeBlock), arrays,
      p0 + m <= sequential ? n - 1 : n);
  }
}

/*
 * The sample loop, branch-free so that it vectorises (with gathers where the
 * CPU has them). Per sample: its share of the projected area (0 when
 * culled); the pixel it falls in; the depth at which its triangle's plane
 * crosses that pixel's centre ray, and the sheet tolerance (ChunkGeometry).
 * It is visible (TestChunk) when the pixel shows its own triangle or cell,
 * or nothing (front-facing samples only: a back-facing one there is the far
 * side of a rim), or a surface whose depth there is not in front of the
 * sample's plane: within the tolerance behind is one sheet, except for a
 * back-facing sample behind a front-facing surface (the far side of a
 * closed surface), which must be in front of it by the tolerance. Bitwise &
 * and | throughout: short-circuits would be branches. The arrays are passed
 * as restrict parameters, which is what lets the compiler drop its aliasing
 * checks; each stage writes its loops out (a lambda's captures lose restrict,
 * and Build took three times as long). The stages run in turn over a chunk of SampleChunk samples kept
 * in ChunkBuffers: in one loop every vector of samples would be one long
 * chain (projection, pixel, emulated gather, test) that the out-of-order
 * window cannot overlap with the next one's. Blocks that LiveBlocks or
 * HideBlocks ruled out (`live`) are not computed; from bits (FromBits),
 * chunks with no visible sample are skipped.
 */
template <int Mode, bool Identity, bool FromBits, bool Given>
ITAO_ALWAYS_INLINE inline void SampleLoop(const ViewConstants& c, std::size_t ns,
  const float* __restrict px, const float* __restrict py, const float* __restrict pz,
  const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
  const float* __restrict sn, const uint32_t* __restrict sampleTriangle, std::size_t sequential,
  uint32_t firstTriangle, const uint32_t* __restrict cellOf, const uint32_t* __restrict image,
  const float* __restrict pixelDepths, const uint64_t* __restrict bitsIn,
  uint64_t* __restrict bitsOut, float* __restrict visible, const uint32_t* __restrict given,
  SingleSink* sink, const uint8_t* __restrict live)
{
  const ViewConstants projection = c; // a local copy: nothing the loop stores can alias it
  ChunkBuffers b;
  const std::size_t sinkCount = sink ? sink->Count : 0;
  // the arrays that the live samples read, for PrefetchAhead (the triangles last)
  const void* streams[9] = { px, py, pz, nx, ny, nz, sn };
  std::size_t numberOfStreams = 7;
  if (Given)
  {
    streams[numberOfStreams++] = given;
  }
  streams[numberOfStreams++] = sampleTriangle;
  for (std::size_t s0 = 0; s0 < ns; s0 += SampleChunk)
  {
    const std::size_t m = std::min(SampleChunk, ns - s0);
    // the chunk's triangles are firstTriangle + s: not read
    const bool sequentialChunk = s0 + m <= sequential;
    if (!FromBits && live)
    {
      PrefetchAhead(s0, ns, sequential, live, streams, numberOfStreams);
    }
    // the chunk's first `singles` samples go to the sink
    const std::size_t singles = s0 < sinkCount ? std::min(m, sinkCount - s0) : 0;
    const std::size_t blocks = (m + ConeBlock - 1) / ConeBlock;
    unsigned liveMask = (1u << blocks) - 1u;
    if (FromBits && !AnyBitSet(bitsIn + (s0 >> 6), m))
    {
      SkipChunk(s0, m, singles, visible, bitsOut);
      continue;
    }
    if (!FromBits && live)
    {
      liveMask = LiveMask(live, s0 / ConeBlock, blocks);
      if (liveMask == 0)
      {
        SkipChunk(s0, m, singles, visible, bitsOut);
        continue;
      }
      ClearDeadBlocks(liveMask, m, b);
    }
    if (FromBits)
    {
      WeightChunk<Mode>(projection, s0, m, px, py, pz, nx, ny, nz, sn, b);
      WeightsFromBits(bitsIn + (s0 >> 6), m, b);
    }
    else
    {
      ChunkGeometry<Mode, Given>(
        projection, s0, m, liveMask, px, py, pz, nx, ny, nz, sn, given, b);
      LookUpChunk(m, liveMask, image, pixelDepths, b);
      if (sequentialChunk)
      {
        TestChunk<Identity, true>(
          projection.nt, s0, m, liveMask, sampleTriangle, firstTriangle, cellOf, b);
      }
      else
      {
        TestChunk<Identity, false>(
          projection.nt, s0, m, liveMask, sampleTriangle, firstTriangle, cellOf, b);
      }
      if (bitsOut)
      {
        PackBits(b.Seen, m, bitsOut + (s0 >> 6));
      }
    }
    EmitChunk(b.Visible, s0, m, singles, sequentialChunk ? nullptr : sampleTriangle, firstTriangle,
      visible, sink);
  }
}

/// The sample loop as a kernel of RunVectorised.
template <int Mode, bool Identity, bool FromBits, bool Given>
struct SampleKernel
{
  static ITAO_ALWAYS_INLINE inline void Run(const ViewConstants& c, const SampleArrays& a)
  {
    SampleLoop<Mode, Identity, FromBits, Given>(c, a.ns, a.px, a.py, a.pz, a.nx, a.ny, a.nz, a.sn,
      a.sampleTriangle, a.sequential, a.firstTriangle, a.cellOf, a.image, a.pixelDepths, a.bitsIn,
      a.bitsOut, a.visible, a.given, a.sink, a.live);
  }
};

/// The camera as the floats the loops work in.
ViewConstants MakeViewConstants(const Camera& cam, uint32_t nt, bool solidAngle, bool cull)
{
  ViewConstants c;
  const int R = cam.Resolution;
  for (int k = 0; k < 3; ++k)
  {
    c.E[k] = float(cam.Eye[k]);
    c.F[k] = float(cam.Forward[k]);
    c.X[k] = float(cam.Right[k]);
    c.Y[k] = float(cam.Up[k]);
  }
  c.R = R;
  c.nt = nt;
  c.halfExtent = float(cam.HalfExtent);
  c.invHalfExtent = float(1.0 / cam.HalfExtent);
  c.toPixel = 0.5f * R;
  c.toCentre = 2.0f * c.halfExtent / R; // pixel index -> image-plane coordinate
  c.maxPixel = static_cast<float>(R) - 0.5f;
  c.pixelSide = float(2.0 * cam.HalfExtent / R);
  c.perPixelArea = solidAngle ? 1.0f : 1.0f / (c.pixelSide * c.pixelSide);
  c.cull = cull ? 1.0f : 0.0f;
  c.perspective = cam.Proj == Projection::Perspective;
  return c;
}

/// What MarkBlocks reads and writes.
struct MarkArrays
{
  std::size_t ns;
  const float *px, *py, *pz;
  int shift, perRow;
  uint8_t* blocks;
  uint32_t* pixels; ///< not null: each sample's pixel, i | j << 16
  /// Not null: per block of ConeBlock samples, 0 where Build will not look
  /// (LiveBlocks), 1 elsewhere
  const uint8_t* live;
};

/*
 * The block of each sample's pixel, a block of ConeBlock samples at a time
 * (those that LiveBlocks leaves out are not projected): the projection
 * vectorises into an index array, the stores (which would not) follow.
 */
template <int Mode, bool Keep>
ITAO_ALWAYS_INLINE inline void MarkLoop(const ViewConstants& c, const MarkArrays& a)
{
  constexpr std::size_t Chunk = ConeBlock;
  alignas(64) int32_t index[Chunk];
  const ViewConstants projection = c; // a local copy: the byte stores below may alias `c`
  const float E0 = c.E[0], E1 = c.E[1], E2 = c.E[2];
  const int shift = a.shift, perRow = a.perRow;
  const float* __restrict px = a.px;
  const float* __restrict py = a.py;
  const float* __restrict pz = a.pz;
  uint32_t* __restrict pixels = a.pixels;
  // A local copy: through `a`, every byte stored below could change the
  // pointer, which would then be loaded again for each store.
  uint8_t* __restrict blocks = a.blocks;
  const uint8_t* __restrict live = a.live;
  for (std::size_t s0 = 0; s0 < a.ns; s0 += Chunk)
  {
    if (live && !live[s0 / Chunk])
    {
      continue;
    }
    const std::size_t m = std::min(Chunk, a.ns - s0);
    for (std::size_t k = 0; k < m; ++k)
    {
      const std::size_t s = s0 + k;
      float iz;
      int32_t i, j;
      ProjectToPixel<Mode>(projection, px[s] - E0, py[s] - E1, pz[s] - E2, iz, i, j);
      index[k] = (j >> shift) * perRow + (i >> shift);
      if (Keep)
      {
        pixels[s] = static_cast<uint32_t>(i) | (static_cast<uint32_t>(j) << 16);
      }
    }
    for (std::size_t k = 0; k < m; ++k)
    {
      blocks[index[k]] = 1;
    }
  }
}

/// The marking loop as a kernel of RunVectorised.
template <int Mode>
struct MarkKernel
{
  static ITAO_ALWAYS_INLINE inline void Run(const ViewConstants& c, const MarkArrays& a)
  {
    if (a.pixels)
    {
      MarkLoop<Mode, true>(c, a);
    }
    else
    {
      MarkLoop<Mode, false>(c, a);
    }
  }
};

#if ITAO_HAVE_AVX2_DISPATCH
/// For each 8-bit mask, the lanes whose bit is set, first (then the others).
struct CompressTable
{
  alignas(32) uint32_t Lanes[256][8];
  CompressTable()
  {
    for (int m = 0; m < 256; ++m)
    {
      int k = 0;
      for (int b = 0; b < 8; ++b)
      {
        if (m & (1 << b))
        {
          this->Lanes[m][k++] = static_cast<uint32_t>(b);
        }
      }
      for (int b = 0; k < 8; ++b)
      {
        if (!(m & (1 << b)))
        {
          this->Lanes[m][k++] = static_cast<uint32_t>(b);
        }
      }
    }
  }
};

/*
 * The one-sample triangles' entries, eight samples at a time: the visible
 * ones (weight > 0) packed to the front with a lane permutation, as the
 * scalar loop appends them (it stores every sample and advances past the
 * visible ones), and the weights summed into partial[s % 4] in the same
 * order. Writes up to eight entries past the last visible one (the buffers
 * hold `count` entries). With `bitBytes`, byte s / 8 gets the eight
 * samples' visible lanes (bit s % 8: sample s), as the bytes of a
 * little-endian bitmap. Returns the samples done, a multiple of eight.
 */
__attribute__((target("avx2"))) std::size_t AppendSinglesAVX2(const float* visible,
  const uint32_t* triangle, uint32_t firstTriangle, std::size_t count, uint32_t* cells,
  double* areas, std::size_t& out, double partial[4], uint8_t* bitBytes)
{
  static const CompressTable table;
  __m256d sum = _mm256_loadu_pd(partial);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t s = 0;
  for (; s + 8 <= count; s += 8)
  {
    const __m256 w = _mm256_loadu_ps(visible + s);
    const int mask = _mm256_movemask_ps(_mm256_cmp_ps(w, _mm256_setzero_ps(), _CMP_GT_OQ));
    const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(table.Lanes[mask]));
    const __m256i t = triangle
      ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(triangle + s))
      : _mm256_add_epi32(
          _mm256_set1_epi32(static_cast<int>(firstTriangle + static_cast<uint32_t>(s))), lane);
    _mm256_storeu_si256(
      reinterpret_cast<__m256i*>(cells + out), _mm256_permutevar8x32_epi32(t, lanes));
    const __m256 packed = _mm256_permutevar8x32_ps(w, lanes);
    _mm256_storeu_pd(areas + out, _mm256_cvtps_pd(_mm256_castps256_ps128(packed)));
    _mm256_storeu_pd(areas + out + 4, _mm256_cvtps_pd(_mm256_extractf128_ps(packed, 1)));
    out += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
    if (bitBytes)
    {
      bitBytes[s >> 3] = static_cast<uint8_t>(mask);
    }
    sum = _mm256_add_pd(sum, _mm256_cvtps_pd(_mm256_castps256_ps128(w)));
    sum = _mm256_add_pd(sum, _mm256_cvtps_pd(_mm256_extractf128_ps(w, 1)));
  }
  _mm256_storeu_pd(partial, sum);
  return s;
}

/**
 * ExpandSingles' entries of the samples [0, n) in the words of `bits` that
 * are not zero, sixteen at a time: those that weigh something, in order,
 * their triangles into `cells` and weights into `areas`, from entry `out`
 * on (updated). Compressed in registers and written with masked stores,
 * which write nothing past the last entry. Returns the samples done (a
 * multiple of 64); the rest are the caller's.
 */
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq"))) std::size_t ExpandSinglesAVX512(
  const float* weights, const uint64_t* bits, const uint32_t* triangle, std::size_t n,
  uint32_t* cells, double* areas, std::size_t& out)
{
  std::size_t s0 = 0;
  for (; s0 + 64 <= n; s0 += 64)
  {
    if (bits[s0 >> 6] == 0)
    {
      continue;
    }
    for (std::size_t s = s0; s < s0 + 64; s += 16)
    {
      const __m512 w = _mm512_loadu_ps(weights + s);
      const __mmask16 mask = _mm512_cmp_ps_mask(w, _mm512_setzero_ps(), _CMP_GT_OQ);
      if (mask == 0)
      {
        continue;
      }
      const unsigned count = static_cast<unsigned>(__builtin_popcount(mask));
      const __m512i t = _mm512_maskz_compress_epi32(mask, _mm512_loadu_si512(triangle + s));
      _mm512_mask_storeu_epi32(cells + out, static_cast<__mmask16>((1u << count) - 1u), t);
      const __m512 packed = _mm512_maskz_compress_ps(mask, w);
      const unsigned low = std::min(count, 8u);
      _mm512_mask_storeu_pd(areas + out, static_cast<__mmask8>((1u << low) - 1u),
        _mm512_cvtps_pd(_mm512_castps512_ps256(packed)));
      if (count > 8)
      {
        _mm512_mask_storeu_pd(areas + out + 8, static_cast<__mmask8>((1u << (count - 8)) - 1u),
          _mm512_cvtps_pd(_mm512_extractf32x8_ps(packed, 1)));
      }
      out += count;
    }
  }
  return s0;
}
#endif

/// acc[k] += w[s] * lp[s] over s = k mod 8: eight independent sums, so
/// that the loop vectorises without reordering any one of them.
struct SingleDotKernel
{
  static ITAO_ALWAYS_INLINE inline void Run(
    const float* const& w, const double* const& lp, const std::size_t& n, double* const& acc)
  {
    const float* __restrict wr = w;
    const double* __restrict lr = lp;
    double sum[8];
    for (int k = 0; k < 8; ++k)
    {
      sum[k] = acc[k];
    }
    std::size_t s = 0;
    for (; s + 8 <= n; s += 8)
    {
      for (int k = 0; k < 8; ++k)
      {
        sum[k] += static_cast<double>(wr[s + k]) * lr[s + k];
      }
    }
    for (; s < n; ++s)
    {
      sum[s & 7] += static_cast<double>(wr[s]) * lr[s];
    }
    for (int k = 0; k < 8; ++k)
    {
      acc[k] = sum[k];
    }
  }
};

template <int Mode>
void Samples(const ViewConstants& c, const SampleArrays& a, bool identity)
{
  // From bits the cells do not matter: one instance for both.
  if (a.bitsIn)
  {
    RunVectorised<SampleKernel<Mode, true, true, false>>(c, a);
  }
  else if (identity && a.given)
  {
    RunVectorised<SampleKernel<Mode, true, false, true>>(c, a);
  }
  else if (identity)
  {
    RunVectorised<SampleKernel<Mode, true, false, false>>(c, a);
  }
  else if (a.given)
  {
    RunVectorised<SampleKernel<Mode, false, false, true>>(c, a);
  }
  else
  {
    RunVectorised<SampleKernel<Mode, false, false, false>>(c, a);
  }
}
} // namespace

void SingleSink::Append(const float* w, const uint32_t* triangle, uint32_t firstTriangle,
  std::size_t first, std::size_t n)
{
  // Room for n more entries, plus the eight that AppendSinglesAVX2 may store
  // past the last one. The histogram only grows to what it needs: growing a
  // vector zeroes its new elements.
  const std::size_t need = this->Out + n + 8;
  if (this->H->Cells.size() < need)
  {
    this->H->Cells.resize(need);
    this->H->Areas.resize(need);
  }
  uint32_t* __restrict cells = this->H->Cells.data();
  double* __restrict areas = this->H->Areas.data();
  std::size_t s = 0;
#if ITAO_HAVE_AVX2_DISPATCH
  if (this->Vector)
  {
    s = AppendSinglesAVX2(w, triangle, firstTriangle, n, cells, areas, this->Out, this->Partial,
      this->BitWords ? reinterpret_cast<uint8_t*>(this->BitWords) + (first >> 3) : nullptr);
  }
#endif
  // The rest one at a time, without a branch: every sample is stored, the
  // visible ones are kept.
  std::size_t out = this->Out;
  for (; s < n; ++s)
  {
    const double a = w[s];
    const std::size_t sample = first + s;
    cells[out] = triangle ? triangle[s] : firstTriangle + static_cast<uint32_t>(s);
    areas[out] = a;
    out += (a > 0.0);
    this->Partial[sample & 3] += a;
    if (this->BitWords && a > 0.0)
    {
      this->BitWords[sample >> 6] |= uint64_t(1) << (sample & 63);
    }
  }
  this->Out = out;
}

void AnalyticAreaEstimator::MarkBlocks(const Camera& cam, int blockSize,
  std::vector<uint8_t>& blocks, std::vector<uint32_t>* pixels) const
{
  const int R = cam.Resolution;
  int shift = 0;
  while (shift < 16 && (1 << shift) < blockSize)
  {
    ++shift;
  }
  const bool powerOfTwo = blockSize > 0 && R > 0 && (1 << shift) == blockSize;
  // Every block (a superset is always valid) for a block size that is not a
  // power of two, and where projecting the samples would cost more than the
  // tracing it saves; Build then projects the samples itself.
  if (!powerOfTwo || this->SampleTriangle.size() > MarkingSamplesPerPixel * R * double(R))
  {
    const std::size_t perRow = blockSize > 0 && R > 0 ? (R + blockSize - 1) / blockSize : 0;
    blocks.assign(perRow * perRow, 1);
    if (pixels)
    {
      pixels->clear();
    }
    return;
  }
  const int perRow = (R + blockSize - 1) >> shift;
  blocks.assign(static_cast<std::size_t>(perRow) * perRow, 0);
  const ViewConstants c = MakeViewConstants(
    cam, static_cast<uint32_t>(this->TriangleCell.size()), this->SolidAngle, this->CullsView(cam));
  MarkArrays a;
  a.ns = this->SampleTriangle.size();
  a.px = this->X.data();
  a.py = this->Y.data();
  a.pz = this->Z.data();
  a.shift = shift;
  a.perRow = perRow;
  a.blocks = blocks.data();
  a.pixels = nullptr;
  std::vector<uint8_t> live;
  a.live = this->LiveBlocksOf(c, nullptr, nullptr, false, live) ? live.data() : nullptr;
  if (pixels)
  {
    // (every element is written below: resizing to the same size, as from
    // view to view, writes nothing; clearing first would zero them all)
    pixels->resize(a.ns);
    a.pixels = pixels->data();
  }
  if (cam.Proj == Projection::Perspective)
  {
    RunVectorised<MarkKernel<PerspectiveSolidAngle>>(c, a); // the pixel does not depend on the weighting
  }
  else
  {
    RunVectorised<MarkKernel<Orthographic>>(c, a);
  }
}

void AnalyticAreaEstimator::Build(const Camera& cam, const uint32_t* image, const float* depth,
  std::vector<double>& scratch, ViewHistogram& h, uint64_t* visibility, const uint32_t* pixels,
  uint64_t* singles) const
{
  this->BuildFrom(cam, image, depth, nullptr, visibility, pixels, singles, scratch, h);
}

void AnalyticAreaEstimator::Rebuild(const Camera& cam, const uint64_t* visibility,
  std::vector<double>& scratch, ViewHistogram& h) const
{
  this->BuildFrom(cam, nullptr, nullptr, visibility, nullptr, nullptr, nullptr, scratch, h);
}

void AnalyticAreaEstimator::SingleWeights(
  const Camera& cam, const uint64_t* singles, std::vector<float>& weights) const
{
  const std::size_t n = this->GetNumberOfSingles();
  weights.resize(n);
  if (n == 0)
  {
    return;
  }
  // The sample loop from bits over the singles only: the weights as Build
  // computed them, 0 where the bit is not set.
  this->RunSampleLoop(cam, 0, n, nullptr, nullptr, singles, nullptr, weights.data(), nullptr, true);
}

void AnalyticAreaEstimator::RunSampleLoop(const Camera& cam, std::size_t first, std::size_t ns,
  const uint32_t* image, const float* depths, const uint64_t* bitsIn, uint64_t* bitsOut,
  float* visible, const uint32_t* given, bool identity, SingleSink* sink) const
{
  const bool cull = this->CullsView(cam);
  const ViewConstants c = MakeViewConstants(
    cam, static_cast<uint32_t>(this->TriangleCell.size()), this->SolidAngle, cull);
  SampleArrays a;
  a.ns = ns;
  a.px = this->X.data() + first;
  a.py = this->Y.data() + first;
  a.pz = this->Z.data() + first;
  a.nx = this->NX.data() + first;
  a.ny = this->NY.data() + first;
  a.nz = this->NZ.data() + first;
  a.sn = this->SN.data() + first;
  a.sampleTriangle = this->SampleTriangle.data() + first;
  a.sequential = first < this->SequentialSamples ? this->SequentialSamples - first : 0;
  a.firstTriangle = static_cast<uint32_t>(first);
  a.cellOf = this->TriangleCell.data();
  a.image = image;
  a.pixelDepths = depths;
  a.bitsIn = bitsIn;
  a.bitsOut = bitsOut;
  a.visible = visible;
  a.given = given;
  a.sink = sink;
  // The cones start at sample 0 (Build's loop); the loops from bits skip
  // the chunks without a visible sample anyway.
  thread_local std::vector<uint8_t> live;
  a.live = first == 0 && !bitsIn && this->LiveBlocksOf(c, image, depths, identity, live)
    ? live.data()
    : nullptr;
  if (cam.Proj != Projection::Perspective)
  {
    Samples<Orthographic>(c, a, identity);
  }
  else if (this->SolidAngle)
  {
    Samples<PerspectiveSolidAngle>(c, a, identity);
  }
  else
  {
    Samples<PerspectivePixels>(c, a, identity);
  }
}

namespace
{
void PlaneDepths(const ViewConstants& c, const float* planes, const uint32_t* image, float* pd);
} // namespace

bool AnalyticAreaEstimator::LiveBlocksOf(const ViewConstants& c, const uint32_t* image,
  const float* depths, bool identity, std::vector<uint8_t>& live) const
{
  if (!this->ChunkCulling || this->NumberOfCones == 0)
  {
    return false;
  }
  const bool facing = c.cull > 0.0f;
  const bool hiding = image && depths && identity && c.perspective &&
    static_cast<double>(this->SampleTriangle.size()) >=
      HidingSamplesPerPixel * static_cast<double>(c.R) * c.R;
  if (!facing && !hiding)
  {
    return false;
  }
  live.assign(this->NumberOfCones, 1);
  if (facing)
  {
    LiveBlocks(this->Cones.data(), this->NumberOfCones, c.E, live.data());
  }
  if (hiding)
  {
    thread_local ViewTiles tiles;
    tiles.Fill(image, depths, c.R, c.nt);
    HideBlocks(c, this->Cones.data(), this->NumberOfCones, tiles, live.data());
  }
  return true;
}

std::size_t AnalyticAreaEstimator::CountLiveBlocks(
  const Camera& cam, const uint32_t* image, const float* depth) const
{
  const uint32_t nt = static_cast<uint32_t>(this->TriangleCell.size());
  const ViewConstants c = MakeViewConstants(cam, nt, this->SolidAngle, this->CullsView(cam));
  std::vector<float> planeDepths;
  if (image)
  {
    depth = this->DepthsOf(c, image, depth, planeDepths);
  }
  std::vector<uint8_t> live;
  if (!this->LiveBlocksOf(c, image, depth, this->IdentityCells, live))
  {
    return this->GetNumberOfSampleBlocks();
  }
  return static_cast<std::size_t>(std::count(live.begin(), live.end(), uint8_t(1)));
}

std::size_t AnalyticAreaEstimator::ExpandSingles(
  const Camera& cam, const uint64_t* singles, uint32_t* cells, double* areas) const
{
  thread_local std::vector<float> weights;
  this->SingleWeights(cam, singles, weights);
  // Only a sample whose bit is set weighs something: the set bits in
  // order, instead of a test of every sample's weight.
  const std::size_t n = weights.size();
  const uint32_t* triangle = this->SampleTriangle.data();
  std::size_t out = 0, first = 0;
#if ITAO_HAVE_AVX2_DISPATCH
  if (UseAVX512())
  {
    first = ExpandSinglesAVX512(weights.data(), singles, triangle, n, cells, areas, out);
  }
#endif
  for (std::size_t w = first / 64; w * 64 < n; ++w)
  {
    for (uint64_t word = singles[w]; word != 0; word &= word - 1)
    {
      const std::size_t s = w * 64 + static_cast<std::size_t>(__builtin_ctzll(word));
      if (s < n && weights[s] > 0.0f)
      {
        cells[out] = triangle[s];
        areas[out] = weights[s];
        ++out;
      }
    }
  }
  return out;
}

double AnalyticAreaEstimator::DotSingles(
  const Camera& cam, const uint64_t* singles, const double* perSingle) const
{
  double dot = 0.0;
  this->DotSinglesBatch(1, &cam, &singles, perSingle, &dot);
  return dot;
}

void AnalyticAreaEstimator::DotSinglesBatch(std::size_t n, const Camera* cams,
  const uint64_t* const* singles, const double* perSingle, double* dots) const
{
  const std::size_t ns = this->GetNumberOfSingles();
  // Eight partial sums per view, each one over the samples s = k mod 8 in
  // order, chunk after chunk: the same sums whatever the number of views.
  thread_local std::vector<double> acc;
  acc.assign(8 * n, 0.0);
  // One chunk of samples (whole words of bits) at a time, for every view.
  constexpr std::size_t Chunk = 512;
  static_assert(Chunk % 64 == 0, "whole words of bits per chunk");
  alignas(64) float weights[Chunk];
  for (std::size_t s0 = 0; s0 < ns; s0 += Chunk)
  {
    const std::size_t m = std::min(Chunk, ns - s0);
    for (std::size_t k = 0; k < n; ++k)
    {
      // A chunk without a visible single adds nothing (0 x a finite
      // weight); the sample loop would skip its arithmetic as well.
      const uint64_t* bits = singles[k] + (s0 >> 6);
      if (!AnyBitSet(bits, m))
      {
        continue;
      }
      this->RunSampleLoop(cams[k], s0, m, nullptr, nullptr, bits, nullptr, weights, nullptr, true);
      // (s0 is a multiple of 8: sample s0 + i goes to partial sum i mod 8)
      const float* w = weights;
      const double* lp = perSingle + s0;
      RunVectorised<SingleDotKernel>(w, lp, m, &acc[8 * k]);
    }
  }
  for (std::size_t k = 0; k < n; ++k)
  {
    const double* p = &acc[8 * k];
    dots[k] = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
  }
}

namespace
{

/// The depth of the visible surface at every covered pixel centre of `image`
/// (R x R, c.R), from the plane of the triangle it shows; negative where that
/// triangle faces away. Background pixels are not written.
void PlaneDepths(const ViewConstants& c, const float* planes, const uint32_t* image, float* pd)
{
  const int R = c.R;
  const uint32_t nt = c.nt;
  const float *E = c.E, *F = c.F, *X = c.X, *Y = c.Y;
  const float halfExtent = c.halfExtent, toCentre = c.toCentre;
  for (int j = 0; j < R; ++j)
  {
    const float cy = (j + 0.5f) * toCentre - halfExtent;
    const uint32_t* row = image + static_cast<std::size_t>(j) * R;
    float* out = pd + static_cast<std::size_t>(j) * R;
    for (int i = 0; i < R; ++i)
    {
      const uint32_t q = row[i] - 1u;
      if (q >= nt)
      {
        continue; // background: never read
      }
      const float cx = (i + 0.5f) * toCentre - halfExtent;
      const float* Q = planes + 4 * q;
      const float qX = Q[0] * X[0] + Q[1] * X[1] + Q[2] * X[2];
      const float qY = Q[0] * Y[0] + Q[1] * Y[1] + Q[2] * Y[2];
      const float qF = Q[0] * F[0] + Q[1] * F[1] + Q[2] * F[2];
      const float qE = Q[3] - (Q[0] * E[0] + Q[1] * E[1] + Q[2] * E[2]);
      float d, nd;
      if (c.perspective)
      {
        nd = qF + cx * qX + cy * qY;
        d = qE / nd;
      }
      else
      {
        nd = qF;
        d = (qE - cx * qX - cy * qY) / nd;
      }
      out[i] = nd < 0.0f ? d : -d;
    }
  }
}

/**
 * The histogram with one cell per triangle: after the singles (already in
 * `h` from the sink), each triangle of several samples (its samples are
 * consecutive from sink.Count on), appended where visible. `h` grows to
 * what it may hold; `out` is its length and `total` its sum.
 */
void SumTriangles(const float* __restrict visibleWeights,
  const uint32_t* __restrict sampleTriangle, std::size_t ns, const SingleSink& sink,
  std::size_t numberOfMultiples, ViewHistogram& h, std::size_t& out, double& total)
{
  out = sink.Out;
  const double* partial = sink.Partial;
  total = (partial[0] + partial[1]) + (partial[2] + partial[3]);
  if (h.Cells.size() < out + numberOfMultiples)
  {
    h.Cells.resize(out + numberOfMultiples);
    h.Areas.resize(out + numberOfMultiples);
  }
  uint32_t* __restrict outCells = h.Cells.data();
  double* __restrict outAreas = h.Areas.data();
  double run = 0.0;
  for (std::size_t s = sink.Count; s < ns; ++s)
  {
    run += visibleWeights[s];
    const uint32_t t = sampleTriangle[s];
    if (s + 1 == ns || sampleTriangle[s + 1] != t)
    {
      outCells[out] = t;
      outAreas[out] = run;
      out += (run > 0.0);
      total += run;
      run = 0.0;
    }
  }
}

/**
 * The histogram with several triangles per cell: runs of samples in one cell
 * (the triangles of a polygon are consecutive) are summed before they go to
 * the cell's slot of `sums` (zero on entry and on return); `cells` (ns + 1)
 * lists the cells in the order they first come. `out` is h's length and
 * `total` its sum.
 */
void SumCells(const float* __restrict visibleWeights, const uint32_t* __restrict sampleTriangle,
  const uint32_t* __restrict cellOf, std::size_t ns, uint32_t* __restrict cells,
  double* __restrict sums, ViewHistogram& h, std::size_t& out, double& total)
{
  std::size_t n = 0;
  auto flush = [&](uint32_t cell, double run) {
    if (run > 0.0)
    {
      double& slot = sums[cell];
      cells[n] = cell;
      n += (slot == 0.0);
      slot += run;
    }
  };
  uint32_t runCell = ns ? cellOf[sampleTriangle[0]] : 0u;
  double run = 0.0;
  for (std::size_t s = 0; s < ns; ++s)
  {
    const uint32_t cell = cellOf[sampleTriangle[s]];
    if (cell != runCell)
    {
      flush(runCell, run);
      runCell = cell;
      run = 0.0;
    }
    run += visibleWeights[s];
  }
  flush(runCell, run);
  h.Cells.resize(n);
  h.Areas.resize(n);
  uint32_t* __restrict outCells = h.Cells.data();
  double* __restrict outAreas = h.Areas.data();
  for (std::size_t k = 0; k < n; ++k)
  {
    double& slot = sums[cells[k]];
    outCells[out] = cells[k];
    outAreas[out] = slot;
    total += slot;
    ++out;
    slot = 0.0;
  }
}

} // namespace

void AnalyticAreaEstimator::GatherSingles(
  const double* perCell, std::vector<double>& perSingle) const
{
  const std::size_t n = this->GetNumberOfSingles();
  perSingle.resize(n);
  for (std::size_t s = 0; s < n; ++s)
  {
    perSingle[s] = perCell[this->SampleTriangle[s]];
  }
}

const float* AnalyticAreaEstimator::DepthsOf(const ViewConstants& c, const uint32_t* image,
  const float* depth, std::vector<float>& store) const
{
  if (depth)
  {
    return depth;
  }
  store.resize(static_cast<std::size_t>(c.R) * c.R);
  PlaneDepths(c, this->Planes.data(), image, store.data());
  return store.data();
}

void AnalyticAreaEstimator::BuildFrom(const Camera& cam, const uint32_t* image, const float* depth,
  const uint64_t* bitsIn, uint64_t* bitsOut, const uint32_t* pixels, uint64_t* singlesOut,
  std::vector<double>& scratch, ViewHistogram& h) const
{
  thread_local BuildBuffers buffers;
  const std::size_t ns = this->SampleTriangle.size();
  buffers.Visible.resize(ns);
  buffers.Cells.resize(ns + 1);
  const uint32_t nt = static_cast<uint32_t>(this->TriangleCell.size());
  const ViewConstants c = MakeViewConstants(cam, nt, this->SolidAngle, this->CullsView(cam));
  // Unless the backend gave it: the depth of the visible surface at every
  // covered pixel centre (PlaneDepths).
  if (!bitsIn)
  {
    depth = this->DepthsOf(c, image, depth, buffers.PixelDepths);
  }

  // The samples: each one's visible share of its triangle's area. With one
  // cell per triangle the singles' weights go straight to the histogram,
  // chunk by chunk (SingleSink): one sample, one triangle, one cell, appended
  // where visible, the total in four partial sums (a single one would make
  // each addition wait for the last).
  const bool identity = this->IdentityCells;
  SingleSink sink;
  if (identity)
  {
    sink.Count = this->NumberOfSingles;
    sink.H = &h;
    sink.BitWords = singlesOut;
#if ITAO_HAVE_AVX2_DISPATCH
    sink.Vector = UseAVX2();
#endif
    if (singlesOut)
    {
      std::fill(singlesOut, singlesOut + (sink.Count + 63) / 64, uint64_t(0));
    }
  }
  this->RunSampleLoop(cam, 0, ns, image, depth, bitsIn, bitsOut,
    buffers.Visible.data(), bitsIn ? nullptr : pixels, identity, identity ? &sink : nullptr);
  const float* __restrict visibleWeights = buffers.Visible.data();
  const uint32_t* __restrict sampleTriangle = this->SampleTriangle.data();
  const uint32_t* __restrict cellOf = this->TriangleCell.data();

  // The samples of a triangle are consecutive; sum them, then add the
  // triangle to its cell. With one cell per triangle every cell comes once
  // and needs no scratch.
  // The histogram grows to what it may hold, not to every triangle: growing
  // a vector zeroes its new elements, and the histogram shrinks to the
  // visible cells after each view.
  std::size_t out = 0;
  double total = 0.0;
  if (identity)
  {
    SumTriangles(visibleWeights, sampleTriangle, ns, sink, this->NumberOfMultiples, h, out, total);
  }
  else
  {
    SumCells(visibleWeights, sampleTriangle, cellOf, ns, buffers.Cells.data(), scratch.data(), h,
      out, total);
  }
  h.Cells.resize(out);
  h.Areas.resize(out);
  h.Total = total;
}

} // namespace itao
