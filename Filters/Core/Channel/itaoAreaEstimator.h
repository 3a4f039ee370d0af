// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoAreaEstimator.h
 * @brief The analytic estimator of a(o,v): each triangle's exact projected
 *        area times the fraction of its sample points that the id image shows
 *        as visible.
 *
 * Counting the pixels that show a cell (BuildHistogram in itaoViewHistogram.h) is
 * unbiased only for cells much larger than a pixel. A cell smaller than a
 * pixel is hit in a random subset of the views, so p(v|o) gets spiky and its
 * PMI is biased upwards; the error falls only slowly with the resolution (on
 * the Stanford bunny, InformationAO at 512^2 is 0.044 RMS away from 2048^2).
 *
 * This estimator separates the two things the pixels measured at once:
 * - the area: the triangle's projected area (its solid angle for perspective
 *   solid-angle weighting, |N.r| / |r|^3 at its sample points), computed from
 *   the geometry, so a fully visible cell gets its exact area in every view;
 * - the visibility: one sample point per pixel footprint of the triangle
 *   (the centroid for triangles under about two footprints, the centroids of
 *   an m x m barycentric subdivision for larger ones; at most 4 R^2 extra
 *   samples per view) is visible when the id image, at the pixel the point
 *   projects into, shows its own triangle or cell; or shows nothing and the
 *   sample faces the camera (a back-facing one there is the far side of a
 *   rim); or shows a surface whose depth on that pixel's ray is not in front
 *   of the sample triangle's plane by more than a tolerance of one pixel
 *   footprint over the cosine of the sample's slope, both at the sample on
 *   its own ray (at most two footprints). A back-facing sample behind a
 *   front-facing surface (the far side of a closed surface) must instead be
 *   in front of it by that tolerance. Only the samples' pixels are read
 *   (MarkBlocks says which).
 *
 * The id images are the same as for pixel counting; only the way they become
 * a(o,v) differs. The depths come with them from backends that have them
 * (Embree, VisibilityBackend::RenderWithDepth); otherwise from the planes of
 * the triangles the pixels show. The units are those of PixelWeights: solid angle
 * (perspective), normalised area (orthographic) or pixels (no solid-angle
 * weighting). VTK-free.
 */
#ifndef itaoAreaEstimator_h
#define itaoAreaEstimator_h

#include "itaoTopology.h"
#include "itaoViewHistogram.h"
#include "itaoTypes.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace itao
{

/// Build's sink of the singles' entries (internal to itaoAreaEstimator.cxx).
struct SingleSink;
/// The camera as the sample loops' floats (internal to itaoAreaEstimator.cxx).
struct ViewConstants;

/// How an id image becomes the visible areas a(o,v) of a view.
enum class AreaEstimator
{
  Pixels = 0,  ///< every pixel adds its weight to the cell it shows (BuildHistogram)
  Analytic = 1 ///< projected area of the geometry x visibility of sample points
};

class AnalyticAreaEstimator
{
public:
  /**
   * Prepares the samples. `reference` is any camera of the run (its
   * resolution, projection, half extent and distance set the samples' pixel
   * footprint); `solidAngle` as in PixelWeights; with `cullBackFaces`
   * back-facing triangles have no area. Without it they have none either in
   * the perspective views of a closed, outward-oriented surface
   * (ClosedOrientation) that lies beyond the near plane (CullsView): there a
   * face turned away from the eye is never the first hit.
   */
  void Initialize(const Scene& scene, const std::vector<uint32_t>& triangleCell,
    std::size_t numberOfCells, const Camera& reference, bool solidAngle, bool cullBackFaces);

  /**
   * a(o,v) of the view `cam` from its id image and, when not null, the
   * backend's signed depth image (VisibilityBackend::RenderWithDepth; without
   * it the depths come from the planes of the triangles the pixels show).
   * `scratch` (size = cells, zeroed) is left zeroed. `pixels`, when not
   * null, are the samples' pixels that MarkBlocks found for this same camera:
   * Build then does not project the samples again (the same areas to the
   * bit). Thread-safe for distinct scratch arrays.
   */
  void Build(const Camera& cam, const uint32_t* image, const float* depth,
    std::vector<double>& scratch, ViewHistogram& h, uint64_t* visibility = nullptr,
    const uint32_t* pixels = nullptr, uint64_t* singles = nullptr) const;

  /**
   * The one-sample triangles ("singles") with one cell per triangle: the
   * first GetNumberOfSingles() samples, whose entries come first in every
   * histogram Build gives, in sample order: single s is cell
   * GetSingleCell(s), with its float sample weight as the area. With
   * `singles` (GetNumberOfSingleWords() words) Build also sets bit s for
   * each single in `h` (its area > 0): those bits and the camera give its
   * first entries again (ExpandSingles, DotSingles) from the geometry, to
   * the bit, in 1 bit per single where the entries take 12 bytes. 0 singles
   * when the cells are not the triangles.
   */
  std::size_t GetNumberOfSingles() const
  {
    return this->IdentityCells ? this->NumberOfSingles : 0;
  }
  std::size_t GetNumberOfSingleWords() const { return (this->GetNumberOfSingles() + 63) / 64; }
  uint32_t GetSingleCell(std::size_t s) const { return this->SampleTriangle[s]; }

  /**
   * The entries of the singles whose bit is set in `singles` (from Build
   * for the view `cam`): their cells and areas, as Build gave them (to the
   * bit), into `cells` and `areas` (room for as many as there are bits set);
   * returns their number.
   */
  std::size_t ExpandSingles(
    const Camera& cam, const uint64_t* singles, uint32_t* cells, double* areas) const;

  /**
   * sum over the singles whose bit is set of area x perSingle[s] (from
   * Build for the view `cam`), with perSingle = GatherSingles(perCell): the
   * entries' sum of area x perCell[cell], summed in another order.
   * Thread-safe.
   */
  double DotSingles(const Camera& cam, const uint64_t* singles, const double* perSingle) const;

  /**
   * DotSingles of `n` views at once: dots[k] = DotSingles(cams[k],
   * singles[k], perSingle), the same sums to the bit, in one sweep over the
   * samples (each chunk of them is read once for all n views, where one view
   * at a time read every sample's 28 bytes from memory for each view).
   * Thread-safe.
   */
  void DotSinglesBatch(std::size_t n, const Camera* cams, const uint64_t* const* singles,
    const double* perSingle, double* dots) const;

  /// perSingle[s] = perCell[GetSingleCell(s)] for every single.
  void GatherSingles(const double* perCell, std::vector<double>& perSingle) const;

  /**
   * With `visibility` (GetNumberOfVisibilityWords() words) Build also keeps
   * each sample's visibility in one bit; Rebuild gives the same `h` again
   * from those bits, to the bit, without the images: the areas come from the
   * geometry. 71,000 samples per view on the bunny take 9 KB, where its
   * histogram takes 112 KB in the engine's cache.
   */
  void Rebuild(const Camera& cam, const uint64_t* visibility, std::vector<double>& scratch,
    ViewHistogram& h) const;

  /// 64-bit words of one view's visibility bits.
  std::size_t GetNumberOfVisibilityWords() const { return (this->SampleTriangle.size() + 63) / 64; }

  /**
   * The pixels Build reads for the view `cam`: `blocks` is resized to one
   * byte per `blockSize` x `blockSize` block of pixels (ceil(R / blockSize)
   * per row, rows as the image's) and set to 1 where a block holds the pixel
   * of a sample, 0 elsewhere. Build then gives the same areas from an image
   * whose other blocks were never rendered
   * (VisibilityBackend::RenderWithDepthAndJob). With a block size that is not
   * a power of two, or more than eight samples per pixel of the view, every
   * block is set. With `pixels`, also each sample's pixel (i | j << 16,
   * GetNumberOfSamples() of them) for Build; left empty when every block is
   * set without projecting. Thread-safe.
   */
  void MarkBlocks(const Camera& cam, int blockSize, std::vector<uint8_t>& blocks,
    std::vector<uint32_t>* pixels = nullptr) const;

  /**
   * Whether back-facing samples have no area in the view `cam`: with
   * Initialize's `cullBackFaces`, or for a perspective view of a closed,
   * outward-oriented surface that lies beyond its near plane
   * (LiesBeyondNear).
   */
  bool CullsView(const Camera& cam) const
  {
    return this->CullBackFaces ||
      (this->ClosedOutward && cam.Proj == Projection::Perspective &&
        LiesBeyondNear(this->Bound, cam));
  }

  /// Whether the surface is closed and outward-oriented (ClosedOrientation).
  bool IsClosedOutward() const { return this->ClosedOutward; }

  /// Samples per block that Build skips or computes together (from sample 0).
  static constexpr std::size_t SampleBlock = 64;

  /**
   * Build skips each block of SampleBlock samples in which no sample can
   * weigh anything: in the views that CullsView, the blocks that a cone of
   * their normals and bounds on their points prove to face away from the
   * eye; in perspective views of a surface with one cell per triangle and at
   * least two samples per pixel, also
   * the blocks that the view's image and depths prove hidden, in tiles of
   * 8 x 8 pixels (behind the farthest surface of every tile their samples
   * can fall in, by more than the sheet tolerance; or, facing away, behind
   * its front faces), on any mesh. The same areas and bits as testing every
   * sample (TestAreaEstimator), less work. On by default; off only to check
   * that.
   */
  void SetChunkCulling(bool on) { this->ChunkCulling = on; }

  /**
   * The blocks of SampleBlock samples that Build computes in the view `cam`
   * (the others face away or, with the view's `image` and `depth`, are
   * hidden; a null `depth` with an image: the depths of the planes, as for
   * the GL backends), out of GetNumberOfSampleBlocks(): all of them where
   * chunk culling is off.
   */
  std::size_t CountLiveBlocks(
    const Camera& cam, const uint32_t* image = nullptr, const float* depth = nullptr) const;
  std::size_t GetNumberOfSampleBlocks() const
  {
    return (this->SampleTriangle.size() + SampleBlock - 1) / SampleBlock;
  }

  /// Number of sample points (>= number of non-degenerate triangles).
  std::size_t GetNumberOfSamples() const { return this->SampleTriangle.size(); }

  /// The bytes the estimator's tables hold.
  std::size_t GetMemoryBytes() const
  {
    return sizeof(float) *
      (this->Planes.size() + this->InverseNorm.size() + this->X.size() + this->Y.size() +
        this->Z.size() + this->NX.size() + this->NY.size() + this->NZ.size() + this->SN.size()) +
      sizeof(uint32_t) * (this->SampleTriangle.size() + this->TriangleCell.size()) +
      sizeof(float) * this->Cones.size();
  }

private:
  void BuildFrom(const Camera& cam, const uint32_t* image, const float* depth,
    const uint64_t* bitsIn, uint64_t* bitsOut, const uint32_t* pixels, uint64_t* singlesOut,
    std::vector<double>& scratch, ViewHistogram& h) const;
  /// The singles' weights (0 where their bit is not set) into `weights`.
  void SingleWeights(const Camera& cam, const uint64_t* singles, std::vector<float>& weights) const;
  /// The sample loop over the `ns` samples from `first` on (a multiple of
  /// 64), for this camera's projection and units: each one's visible weight
  /// into `visible`, from the image and depths or, with `bitsIn`, from
  /// earlier bits (written to `bitsOut` where not null); `given`: the
  /// samples' pixels, or null. `visible`, the bits and `given` start at
  /// sample `first`.
  /// With `sink` (and `first` 0), the weights of its first sink->Count
  /// samples (the singles) go to its entries instead of `visible`
  /// (SingleSink, in the .cxx file).
  void RunSampleLoop(const Camera& cam, std::size_t first, std::size_t ns, const uint32_t* image,
    const float* depths, const uint64_t* bitsIn, uint64_t* bitsOut, float* visible,
    const uint32_t* given, bool identity, SingleSink* sink = nullptr) const;

  // Per triangle: area vector N = (b - a) x (c - a) / 2 and D = N . centroid.
  std::vector<float> Planes;      // 4 per triangle
  std::vector<float> InverseNorm; // 1 / |N| (0 for degenerate triangles)
  // Per sample (the one-sample triangles first, then the samples of each
  // other triangle together): position and its share of the area
  // vector (N / samples of its triangle) and that share's length, as
  // separate arrays.
  std::vector<float> X, Y, Z, NX, NY, NZ, SN;
  std::vector<uint32_t> SampleTriangle;
  std::size_t NumberOfSingles = 0; ///< the first samples, of one-sample triangles
  /// Samples [0, SequentialSamples) are of triangles 0, 1, ... (the sample
  /// loop then does not read their SampleTriangle)
  std::size_t SequentialSamples = 0;
  std::size_t NumberOfMultiples = 0; ///< triangles of several samples (after the singles)
  std::vector<uint32_t> TriangleCell;
  void BuildCones();
  /// The blocks that Build computes for the view of `c` (live 1, the
  /// others 0; SetChunkCulling) into `live`, or false (`live` untouched)
  /// where it skips none: no culling and no image (or no depths, several
  /// cells per triangle, an orthographic view), or no cones.
  bool LiveBlocksOf(const ViewConstants& c, const uint32_t* image, const float* depths,
    bool identity, std::vector<uint8_t>& live) const;
  /// The backend's `depth` where not null, else the depths of the planes
  /// the pixels of `image` show (PlaneDepths, into `store`).
  const float* DepthsOf(const ViewConstants& c, const uint32_t* image, const float* depth,
    std::vector<float>& store) const;
  /// One cone per SampleBlock samples from sample 0 (BuildCones), ConeFields arrays
  /// of NumberOfCones floats one after the other.
  std::vector<float> Cones;
  std::size_t NumberOfCones = 0;
  BoundingSphere Bound;         ///< holds every point of the scene
  bool ClosedOutward = false;
  bool ChunkCulling = true;
  std::size_t NumberOfCells = 0;
  bool IdentityCells = true; ///< triangle t is cell t
  bool SolidAngle = true;
  bool CullBackFaces = false;
};

} // namespace itao

#endif
