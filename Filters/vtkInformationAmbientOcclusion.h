// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkInformationAmbientOcclusion
 * @brief   Information-theoretic ambient occlusion: polygonal and viewpoint
 *          mutual information of the channel between viewpoints and polygons.
 *
 * The filter renders the mesh from every vertex of an icosphere of viewpoints
 * around it (642 by default) into images whose pixels hold the id of the
 * visible cell, and builds the information channel V -> O of González, Sbert
 * and Feixas, "An Information-Theoretic Ambient Occlusion":
 * p(o|v) is the normalised visible projected area of cell o seen from v, p(v)
 * the viewpoint importance, p(o) = sum_v p(v) p(o|v). The visible area is
 * the cell's exact projected area times the visible fraction of its sample
 * points in the id image (AreaEstimator Analytic, default), or the count of
 * the pixels that show it (Pixels, the paper's method). It outputs
 *
 * Input port 0 takes any vtkDataSet. Polydata is used as it is; any other data
 * set (an unstructured grid after Clip or Threshold, an image, a structured or
 * rectilinear grid) is replaced by its outer surface, as ParaView's geometry
 * filter extracts it (vtkGeometryFilter: the faces not shared by two cells,
 * with the 0D, 1D and 2D cells; point and cell data passed through; ghost
 * cells left out), and port 0 is that surface. Under MPI, faces that the
 * surfaces of two ranks share (the interfaces between the pieces of a grid
 * split by RedistributeDataSet without ghost cells) are removed, so that the
 * surface is the serial one.
 *
 * - port 0: the input mesh (geometry and attributes passed through) with cell
 *   arrays `PMI` (double, polygonal mutual information
 *   PMI(o) = sum_v p(v|o) log2(p(v|o)/p(v)) in bits, NaN for never-seen cells),
 *   `InformationAO` (float in [0, 1], 1 = fully exposed, 0 for never-seen
 *   cells), `VisibleArea` (double, sum over views of the weighted visible
 *   area, 0 = never seen); point arrays `InformationAO` and `PMI` (the
 *   area-weighted average of the adjacent visible cells); field data
 *   `MutualInformation` I(V,O), `BestViewpoint` (the viewpoint of lowest VMI),
 *   `PictureViewpoint` (the lowest-VMI viewpoint 10 to 50 degrees above the
 *   horizon of ViewUp: the view a person would photograph it from), `ViewUp`
 *   (3 components) and `Backend` (the backend that ran). With CrossCheck also `CrossCheckPixelAgreement`,
 *   `CrossCheckMaxPMIDifference` and `CrossCheckPMICorrelation`.
 * - port 1: the viewpoint sphere (icosphere points at the camera positions and
 *   its triangles) with point arrays `VMI`, `ViewpointProbability` p(v),
 *   `ViewpointEntropy` and `ProjectedArea` a(v), `Importance` (the p(v) used,
 *   equal to `ViewpointProbability`) and `BestViewRank` (1..N for the views
 *   selected by BestViews/SalientViews, 0 otherwise).
 *
 * With a ShadeArray (input array 0) port 0 also gets the point array
 * `ShadedScalar`, and with a ModelTextureFileName `ShadedTexture`: RGB colours
 * (the scalar through ShadeColorMap, or the texture at the points' texture
 * coordinates) times the point `InformationAO`.
 *
 * With ComputeSaliency (or ImportanceMode SalientViews) port 0 also gets the
 * cell array `Saliency` (polygonal saliency in bits, [0, 1], NaN for never-seen
 * cells) and its point interpolation. Input port 1 (optional) feeds Custom
 * importance: points whose direction from the bounding-sphere centre is a view
 * direction, with a point array `Importance` (see SetViewpointWeight for the
 * alternative, a list of per-viewpoint weights). A point array `Color` there
 * gives the viewpoint colours of the colour AO, in any ImportanceMode, in
 * place of ColorTextureFileName.
 *
 * Polygons, quads and triangle strips are triangulated internally and their
 * results mapped back to the original cells; vertices and lines get NaN `PMI`,
 * 0 `InformationAO` and 0 `VisibleArea`. Every array has exactly the input's
 * number of cells or points. Cells with a non-finite coordinate or a point id
 * out of range are skipped (counted in a warning).
 *
 * `InformationAO` = 1 - clamp((PMI - lo) / max(hi - lo, 0.5 bit)) with lo/hi
 * the NormalizationClip and 100 - NormalizationClip percentiles of the visible
 * cells' PMI, each cell weighing its area (default 1 %: a few barely visible
 * cells cannot wash out the contrast of the visible surface; 0 is the
 * paper's plain min-max). The half-bit floor keeps a mesh without occlusion
 * (a sphere, whose PMI spans a few hundredths of a bit) from being stretched
 * into false contrast.
 *
 * Memory grows with cells + viewpoints: the per-cell and per-view sums are
 * streamed, and the per-view measures, which need the final p(o), come from
 * a cache bounded by VisibilityCacheSize (past it, the views are rendered a
 * second time): with the Analytic estimator on a fine mesh, one bit per
 * sample point and view, from which the histograms are rebuilt exactly;
 * otherwise the sparse per-view histograms.
 *
 * Re-execution: the filter keeps that visibility after a run (within
 * VisibilityReuseMemory); an execution on the same surface with the same
 * visibility settings, after a change downstream of the visibility or at a
 * time step that changes only attributes, renders nothing and gives a fresh
 * run's arrays exactly. The field data says what an execution cost
 * (ExecutionSeconds, VisibilityReused, VisibilityCacheBytes). An abort
 * (SetAbortExecute from a ProgressEvent observer) stops the run within one
 * view and leaves an empty output and nothing kept.
 *
 * Backends: Auto (default: EGL when the EGL backend renders on a hardware
 * GPU, else Embree; probed once per process, itaoGPUProbe.h), OSMesa (the
 * reference rasteriser: software OpenGL 3.3 loaded at run time, on a thread
 * of its own so that the application's OpenGL is untouched), Embree (ray
 * casting), CrossCheck (OSMesa and Embree; the OSMesa result is output), EGL
 * (the OSMesa backend's OpenGL code in a windowless EGL context: an NVIDIA
 * GPU on a headless server, else Mesa's software EGL; libEGL loaded at run
 * time). The field data's `Backend` names the backend that ran (Auto
 * resolved: "EGL" or "Embree").
 *
 * Composite input (vtkMultiBlockDataSet, vtkPartitionedDataSet,
 * vtkPartitionedDataSetCollection): all data set leaves together form ONE
 * scene that occludes itself (one channel, one viewpoint sphere), the leaves
 * that are not polydata replaced by their outer surface; port 0 is a
 * composite of the input's type and structure whose leaves are polydata
 * carrying their own slices of the arrays above (and the field data); leaves
 * that are not data sets pass through unchanged, with a warning. AMR input is
 * refused (its blocks cannot hold surfaces). Read port 0 with
 * GetOutputDataObject(0) then (GetOutput() is null for composite input).
 *
 * Numeric properties: a value outside the range its setter states is clamped
 * with a warning; NaN is refused with an error and the old value kept
 * (vtkITAOSetClampMacro). Running out of memory inside the computation is an
 * error (the geometry passes through without AO arrays), not an exception.
 */
#ifndef vtkInformationAmbientOcclusion_h
#define vtkInformationAmbientOcclusion_h

#include "ITAOFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <memory> // for the kept visibility
#include <string> // for ColorTextureFileName, ModelTextureFileName
#include <vector> // for the custom viewpoint weights

/**
 * Declares a setter that clamps like vtkSetClampMacro but never in silence
 * (a NaN is refused with an error and the value kept, a value outside the
 * range is clamped with a warning) and Get<name>MinValue/MaxValue. The
 * range is the option table's (itaoOptionTable.h): the .cxx defines them
 * with vtkITAODefineClampMacro.
 */
#define vtkITAOSetClampMacro(name, type)                                                           \
  virtual void Set##name(type _arg);                                                               \
  virtual type Get##name##MinValue();                                                              \
  virtual type Get##name##MaxValue()

namespace itao
{
class VisibilityCache;
}

class ITAOFILTERS_EXPORT vtkInformationAmbientOcclusion : public vtkPolyDataAlgorithm
{
public:
  static vtkInformationAmbientOcclusion* New();
  vtkTypeMacro(vtkInformationAmbientOcclusion, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ProjectionTypes
  {
    PERSPECTIVE = 0,
    ORTHOGRAPHIC = 1
  };
  enum PixelWeightingTypes
  {
    SOLID_ANGLE = 0,
    PIXEL_COUNT = 1
  };
  enum AreaEstimators
  {
    PIXELS = 0,
    ANALYTIC = 1
  };
  enum ImportanceModes
  {
    PROJECTED_AREA = 0,
    UNIFORM = 1,
    BEST_VIEWS = 2,
    SALIENT_VIEWS = 3,
    CUSTOM = 4
  };
  enum BackendTypes
  {
    OSMESA = 0,
    EMBREE = 1,
    CROSS_CHECK = 2,
    EGL = 3,
    AUTO = 4
  };

  ///@{
  /**
   * Icosphere subdivision level of the viewpoint sphere: 0..5 gives 12, 42,
   * 162, 642, 2562, 10242 viewpoints. Default 3 (642, as in the paper).
   */
  vtkITAOSetClampMacro(ViewpointSubdivision, int);
  vtkGetMacro(ViewpointSubdivision, int);
  ///@}

  ///@{
  /**
   * Camera distance from the bounding-sphere centre, in bounding-sphere radii.
   * Range 1.001..1000, default 3. Every camera looks at the centre with a
   * frustum that just contains the bounding sphere.
   */
  vtkITAOSetClampMacro(DistanceFactor, double);
  vtkGetMacro(DistanceFactor, double);
  ///@}

  ///@{
  /** Perspective (default) or Orthographic cameras. */
  vtkITAOSetClampMacro(Projection, int);
  vtkGetMacro(Projection, int);
  void SetProjectionToPerspective() { this->SetProjection(PERSPECTIVE); }
  void SetProjectionToOrthographic() { this->SetProjection(ORTHOGRAPHIC); }
  ///@}

  ///@{
  /**
   * Image side in pixels, 16..4096, default 256. With the Analytic
   * AreaEstimator, 256 is within 0.02 RMS of InformationAO at 1024 on the
   * Stanford bunny (Testing/Benchmarks/RESULTS.md); with Pixels, raise it
   * (512 and more) for meshes whose cells are smaller than a pixel. Above the
   * GL renderbuffer limit the OSMesa backend renders in tiles.
   */
  vtkITAOSetClampMacro(Resolution, int);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /**
   * How a pixel counts in the visible area a(o,v): SolidAngle (default, the
   * pixel's solid angle seen from the viewpoint, i.e. the area on the sphere
   * of directions; orthographic pixels all weigh the same) or PixelCount
   * (every pixel 1, as the paper's implementation counted).
   */
  vtkITAOSetClampMacro(PixelWeighting, int);
  vtkGetMacro(PixelWeighting, int);
  ///@}

  ///@{
  /**
   * How the id image of a view becomes the visible areas a(o,v):
   * - Analytic (default): each triangle's exact projected area (in the units
   *   of PixelWeighting) times the fraction of its sample points (one per
   *   pixel footprint, the centroid for triangles under a pixel) that the id
   *   image shows as visible. Cells smaller than a pixel get their true area
   *   in every view where they are visible, so PMI converges at a lower
   *   Resolution.
   * - Pixels: every pixel adds its weight to the cell it shows (the paper's
   *   method). Cells smaller than a pixel are hit in a random subset of the
   *   views, which biases their PMI upwards unless Resolution is high.
   */
  vtkITAOSetClampMacro(AreaEstimator, int);
  vtkGetMacro(AreaEstimator, int);
  void SetAreaEstimatorToPixels() { this->SetAreaEstimator(PIXELS); }
  void SetAreaEstimatorToAnalytic() { this->SetAreaEstimator(ANALYTIC); }
  ///@}

  ///@{
  /**
   * Back faces are invisible when on (default off: both sides count where
   * they can be seen). Closed meshes with consistently outward normals have
   * their back faces culled either way: there a back face is never the first
   * hit (in perspective views; Documentation/UserGuide.md).
   */
  vtkSetMacro(CullBackFaces, bool);
  vtkGetMacro(CullBackFaces, bool);
  vtkBooleanMacro(CullBackFaces, bool);
  ///@}

  ///@{
  /**
   * Viewpoint importance p(V): ProjectedArea (default, p(v) proportional to
   * the projected area of the whole object), Uniform, BestViews,
   * SalientViews, Custom.
   */
  vtkITAOSetClampMacro(ImportanceMode, int);
  vtkGetMacro(ImportanceMode, int);
  ///@}

  ///@{
  /** Views selected by BestViews/SalientViews, 1..64, default 4. */
  vtkITAOSetClampMacro(NumberOfBestViews, int);
  vtkGetMacro(NumberOfBestViews, int);
  ///@}

  ///@{
  /**
   * BestViews/SalientViews: the share of the total importance p(V) that the
   * views not selected hold together (equally), 0..1, default 0.01; the
   * selected views share the rest equally. "Almost all importance on the
   * best view" then holds at any number of viewpoints.
   */
  vtkITAOSetClampMacro(ImportanceFloor, double);
  vtkGetMacro(ImportanceFloor, double);
  ///@}

  ///@{
  /**
   * BestViews/SalientViews: stop the greedy selection before
   * NumberOfBestViews views once the merged selected viewpoint v_hat has
   * I(v_hat, O) <= ViewSelectionThreshold x I(V, O) (the paper's reference
   * method), 0..1, default 0 (off: always NumberOfBestViews views).
   */
  vtkITAOSetClampMacro(ViewSelectionThreshold, double);
  vtkGetMacro(ViewSelectionThreshold, double);
  ///@}

  ///@{
  /**
   * Percent of the visible surface's area whose PMI is clipped at each end
   * before the PMI is normalised to InformationAO (and ColorAO), 0..49,
   * default 1. 0 is the paper's plain min-max normalisation.
   */
  vtkITAOSetClampMacro(NormalizationClip, double);
  vtkGetMacro(NormalizationClip, double);
  ///@}

  ///@{
  /**
   * Havrda-Charvat/Tsallis entropic index q, 0.1..3, default 1 (Shannon).
   * For q != 1 the cell array `GeneralizedPMI`, the viewpoint array
   * `GeneralizedVMI` and the field `GeneralizedMutualInformation` are added,
   * and `InformationAO` is computed from the generalised measure.
   */
  vtkITAOSetClampMacro(EntropicIndex, double);
  vtkGetMacro(EntropicIndex, double);
  ///@}

  ///@{
  /**
   * Visibility backend: OSMesa (0: the software reference), Embree (1),
   * CrossCheck (2), EGL (3: GPU through EGL, same ids as OSMesa under Mesa's
   * software EGL) or Auto (4, default: EGL on a hardware GPU, else Embree).
   * Range 0..4.
   */
  vtkITAOSetClampMacro(Backend, int);
  vtkGetMacro(Backend, int);
  void SetBackendToOSMesa() { this->SetBackend(OSMESA); }
  void SetBackendToEmbree() { this->SetBackend(EMBREE); }
  void SetBackendToCrossCheck() { this->SetBackend(CROSS_CHECK); }
  void SetBackendToEGL() { this->SetBackend(EGL); }
  void SetBackendToAuto() { this->SetBackend(AUTO); }
  ///@}

  ///@{
  /** Threads for the Embree backend and ClassicAO, 0 = all hardware threads (default). */
  vtkITAOSetClampMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Budget in MiB for what the second pass (per-view measures) reads of
   * each view: its sparse histogram (12 bytes per visible cell; with the
   * Analytic estimator one bit per one-sample triangle instead: 6.9 MB for
   * the bunny's 642 views, 89 MB for 1.1M triangles) or, past that, its
   * visibility bits (Analytic estimator, triangles mostly under two
   * samples: 1 bit per sample); past both the views are rendered again.
   * 0..65536, default 512.
   */
  vtkITAOSetClampMacro(VisibilityCacheSize, int);
  vtkGetMacro(VisibilityCacheSize, int);
  ///@}

  enum TextureMappings
  {
    EQUIRECTANGULAR = 0,
    CUBE_MAP = 1
  };
  enum TextureUpAxes
  {
    PLUS_X = 0,
    MINUS_X = 1,
    PLUS_Y = 2,
    MINUS_Y = 3,
    PLUS_Z = 4,
    MINUS_Z = 5
  };

  ///@{
  /**
   * Colour ambient occlusion (the paper's "relighting", section 4): a colour
   * texture (PNG, JPEG, TIFF or BMP; 8- or 16-bit; grey or colour; alpha
   * ignored) warped onto the viewpoint sphere gives each viewpoint a colour
   * c(v) in [0, 1]^3, and per channel a
   *   I_a(o) = sum_v I(o,v) (1 - c_a(v)),  I(o,v) = p(v|o) log2(p(v|o)/p(v))
   * (Shannon, whatever EntropicIndex). The three channels are normalised with
   * one common scale (the smallest interval holding every channel's
   * NormalizationClip-clipped range, at least 1 bit) and inverted like
   * InformationAO, so a black texture gives ColorAO = InformationAO in every
   * channel. Adds cell and point arrays `ColorAO` (3 x unsigned char 0..255),
   * `ColorAOFloat` (3 x float in [0, 1]) and the cell array `ColorPMI`
   * (3 x double, I_a in bits, NaN where never seen), and the viewpoint array
   * `Color` (3 x double, the c(v) used). Empty (default) = no colour AO. A
   * missing or unreadable file is an error that names it; everything else is
   * still output.
   *
   * The colours may instead come from input port 1: a point array `Color`
   * (3 or 4 components, alpha ignored; unsigned char 0..255, unsigned short
   * 0..65535, or float/double in [0, 1]) on points placed as for Custom
   * importance (CustomViewpointPositionsAbsolute), in any ImportanceMode. Each
   * point goes to its nearest viewpoint, which takes the mean colour of its
   * points; a viewpoint with none takes the colour of the nearest point. It
   * overrides the texture (a warning says so when both are set); a bad
   * array is an error, and everything else is still output.
   */
  vtkSetStdStringFromCharMacro(ColorTextureFileName);
  vtkGetCharFromStdStringMacro(ColorTextureFileName);
  ///@}

  ///@{
  /**
   * How the texture wraps the viewpoint sphere: Equirectangular (default;
   * longitude along the width, -180 degrees at the left edge, latitude along
   * the height, up at the top) or CubeMap (a horizontal cross of 4 x 3
   * faces; see itaoTexture.h for the face layout and orientation).
   */
  vtkITAOSetClampMacro(TextureMapping, int);
  vtkGetMacro(TextureMapping, int);
  void SetTextureMappingToEquirectangular() { this->SetTextureMapping(EQUIRECTANGULAR); }
  void SetTextureMappingToCubeMap() { this->SetTextureMapping(CUBE_MAP); }
  ///@}

  ///@{
  /**
   * The world axis that is "up" in the texture (the top row of an
   * equirectangular map, the top face of the cross): 0..5 = +X, -X, +Y, -Y,
   * +Z, -Z; default +Z (4).
   */
  vtkITAOSetClampMacro(TextureUpAxis, int);
  vtkGetMacro(TextureUpAxis, int);
  ///@}
  ///@{
  /**
   * Also compute the polygonal saliency (cell and point array `Saliency`) of
   * Feixas, Sbert and González (2009): the mean Jensen-Shannon divergence
   * between the p(V|o) of a cell and of each neighbour sharing an edge, on the
   * channel of the first pass (projected-area p(V) for BestViews and
   * SalientViews). Default off; always on for SalientViews. Costs one more
   * pass over the views (from the histogram cache when it fits) and about
   * 60 MB per million cells.
   */
  vtkSetMacro(ComputeSaliency, bool);
  vtkGetMacro(ComputeSaliency, bool);
  vtkBooleanMacro(ComputeSaliency, bool);
  ///@}

  ///@{
  /**
   * Custom importance as a list of per-viewpoint weights w(v) >= 0, finite,
   * not all zero, one per viewpoint (10 * 4^ViewpointSubdivision + 2, in the
   * order of the viewpoint output); p(v) = w(v) / sum w. Used when
   * ImportanceMode is Custom and input port 1 is not connected. Default: no
   * weights (Custom then reports an error). In ParaView, the repeatable
   * property `ViewpointWeights`.
   */
  void SetNumberOfViewpointWeights(int n);
  int GetNumberOfViewpointWeights() const;
  void SetViewpointWeight(int i, double w);
  double GetViewpointWeight(int i) const;
  ///@}

  ///@{
  /**
   * Custom importance from input port 1: off (default), each point is a view
   * direction from the bounding-sphere centre (any length, i.e. a direction
   * or a position relative to the centre); on, the points are absolute
   * positions (for example the filter's own viewpoint output) and the
   * bounding-sphere centre is subtracted first. Each point's `Importance` is
   * added to its nearest viewpoint (and its `Color`, if any, goes there too).
   */
  vtkSetMacro(CustomViewpointPositionsAbsolute, bool);
  vtkGetMacro(CustomViewpointPositionsAbsolute, bool);
  vtkBooleanMacro(CustomViewpointPositionsAbsolute, bool);
  ///@}

  ///@{
  /**
   * Also compute classic ambient occlusion for comparison (cell and point
   * arrays `ClassicAO`, float in [0, 1], 1 = unoccluded): per cell,
   * A = (1/pi) * integral over the hemisphere of V(x,w) cos(theta) dw,
   * estimated with Embree from the cell centroid with ClassicAOSamples
   * stratified, cosine-distributed directions (fixed seed: reproducible, and
   * independent of NumberOfThreads), the ray origin moved 1e-4 bounding-sphere
   * radii off the surface. Two-sided: both hemispheres are traced and the more
   * open one is kept (the outside of a closed mesh; for an open sheet the side
   * that more distant viewers see). Cells that are not polygons, or have no
   * area, get NaN; the point array is the area-weighted average of the
   * adjacent polygons (NaN where there are none). Independent of the
   * visibility Backend. Default off.
   */
  vtkSetMacro(ComputeClassicAO, bool);
  vtkGetMacro(ComputeClassicAO, bool);
  vtkBooleanMacro(ComputeClassicAO, bool);
  ///@}

  ///@{
  /** Rays per cell (per hemisphere) for ClassicAO, 1..65536, default 256. */
  vtkITAOSetClampMacro(ClassicAOSamples, int);
  vtkGetMacro(ClassicAOSamples, int);
  ///@}

  ///@{
  /**
   * Maximum ray length for ClassicAO, in the input's units: a ray that hits
   * nothing closer counts as unoccluded (obscurances). 0 (default) = infinite;
   * range 0..1e30.
   */
  vtkITAOSetClampMacro(ClassicAOMaxDistance, double);
  vtkGetMacro(ClassicAOMaxDistance, double);
  ///@}

  /**
   * Input port 1 (optional): points with the point array `Importance` for
   * Custom importance, and/or `Color` for the colour AO.
   */
  void SetViewpointImportanceConnection(vtkAlgorithmOutput* output)
  {
    this->SetInputConnection(1, output);
  }
  void SetViewpointImportanceData(vtkDataObject* data) { this->SetInputData(1, data); }

  ///@{
  /**
   * The up direction of the scene (need not be unit; default 0, 1, 0,
   * ParaView's and the OBJ/PLY convention). It does not change the
   * visibility or any measure: it orients the cameras the project builds for
   * a person (pictures, the best-view camera of the plugin's Python helper)
   * and chooses the field `PictureViewpoint`. A zero or non-finite vector
   * is refused (the value is kept).
   */
  void SetViewUp(double x, double y, double z);
  void SetViewUp(const double up[3]) { this->SetViewUp(up[0], up[1], up[2]); }
  vtkGetVector3Macro(ViewUp, double);
  ///@}

  enum ShadeColorMaps
  {
    COOL_TO_WARM = 0,
    VIRIDIS = 1,
    INFERNO = 2,
    GRAYSCALE = 3
  };

  ///@{
  /**
   * Shading by the AO: a scalar of the input through a colour map, times the
   * point `InformationAO`, as the point array `ShadedScalar` (3 x unsigned
   * char 0..255, meant to be shown as colours directly: ParaView's Map
   * Scalars off, or a VTK mapper's default colour mode with it as the active
   * scalars). Per point and channel, round(255 * clamp(c * InformationAO)),
   * with c the colour of the point's value (itaoShading.h).
   *
   * The array is input array 0: SetInputArrayToProcess(0, 0, 0,
   * vtkDataObject::FIELD_ASSOCIATION_POINTS or FIELD_ASSOCIATION_CELLS, name).
   * None set, an empty name or "None" (ParaView's none choice): no shading
   * (default). A point array is used as it is; a cell array is first made a
   * point array the way the filter makes its own point arrays (the
   * area-weighted average of the adjacent polygons with a finite value), so
   * the colours are as smooth as the AO. One component: its value; more: the
   * magnitude (ParaView's default). A value that is NaN (or a point with no
   * polygon) gets the colour map's NaN colour, shaded like the others. A
   * missing or non-numeric array is an error that names it; everything else
   * is still output.
   *
   * ShadeColorMap: CoolToWarm (0, default, ParaView's default map), Viridis
   * (1), Inferno (2), Grayscale (3); ParaView's presets of those names.
   */
  vtkITAOSetClampMacro(ShadeColorMap, int);
  vtkGetMacro(ShadeColorMap, int);
  ///@}

  ///@{
  /**
   * The range of the scalar mapped onto the colour map: off (default), the
   * array's finite range over the whole input (every block, every MPI rank;
   * of the cell values for a cell array; for a data set that is not
   * polydata, of its outer surface's values); on, ShadeRange (default 0, 1; any
   * finite lo < hi, else an error and no `ShadedScalar`). Values beyond the
   * range get the end colours. A constant array (empty range) gets the middle
   * colour.
   */
  vtkSetMacro(UseShadeRange, bool);
  vtkGetMacro(UseShadeRange, bool);
  vtkBooleanMacro(UseShadeRange, bool);
  vtkSetVector2Macro(ShadeRange, double);
  vtkGetVector2Macro(ShadeRange, double);
  ///@}

  ///@{
  /**
   * The model's own texture shaded by the AO (the paper's Figure 5): an image
   * file (PNG, JPEG, TIFF or BMP; read as for ColorTextureFileName) sampled at
   * each point's texture coordinates (the input's active TCoords, u to the
   * right, v up, bilinear and repeating; itao::SampleImage), times the point
   * `InformationAO`, as the point array `ShadedTexture` (3 x unsigned char,
   * rounded as `ShadedScalar`). Empty (default): none. A missing or unreadable
   * file, or an input without texture coordinates, is an error that says so;
   * everything else is still output.
   */
  vtkSetStdStringFromCharMacro(ModelTextureFileName);
  vtkGetCharFromStdStringMacro(ModelTextureFileName);
  ///@}

  /** The backend's name for an enum value ("OSMesa", "Embree", "CrossCheck", "EGL", "Auto"). */
  static const char* GetBackendName(int backend);

  ///@{
  /**
   * Wall-clock seconds of the last execution: the backends' scene setup,
   * their rendering / ray casting, the histograms and channel maths, and the
   * whole RequestData (the rest is input conversion and output arrays). The
   * Embree backend runs each view's histogram and channel sums among its
   * ray-casting tasks (while the next view renders), so with it most of that
   * work is counted in VisibilityTime.
   */
  vtkGetMacro(SetupTime, double);
  vtkGetMacro(VisibilityTime, double);
  vtkGetMacro(ChannelTime, double);
  vtkGetMacro(ExecuteTime, double);
  ///@}

  // ---- Interactive tuning: visibility kept across executions, preview ----
  ///@{
  /**
   * MiB the filter may keep of the visibility its last execution measured (every view's histogram
   * a(o,v) and the run's results, itaoVisibilityCache.h; 15.5 MiB on the bunny at the default
   * settings). While the surface (points, triangles, cells) and the visibility settings
   * (ViewpointSubdivision, Resolution, DistanceFactor, Projection, PixelWeighting, AreaEstimator,
   * CullBackFaces, Backend, VisibilityCacheSize, Preview) stay the same, an execution renders
   * nothing and recomputes every output from it, identical to a fresh run: after a change of
   * NormalizationClip, the importance settings, EntropicIndex, the colour texture and mapping,
   * ComputeSaliency, ViewUp, the shading settings, or at a new time step that changes only
   * attributes; after a change of NormalizationClip, ViewUp or the shading alone, without reading
   * the views again. The CrossCheck backend keeps nothing. 0 keeps nothing;
   * 0..65536, default 256.
   */
  void SetVisibilityReuseMemory(int mib);
  virtual int GetVisibilityReuseMemoryMinValue();
  virtual int GetVisibilityReuseMemoryMaxValue();
  vtkGetMacro(VisibilityReuseMemory, int);
  ///@}

  /// Frees the kept visibility now (the next execution renders every view).
  void ReleaseVisibility();

  /// Bytes the kept visibility holds now.
  double GetVisibilityReuseBytes() const;

  /// True when the last execution rendered nothing (it reused the visibility).
  vtkGetMacro(VisibilityReused, bool);

  ///@{
  /**
   * Preview while tuning: at most 162 viewpoints (ViewpointSubdivision 2)
   * and a resolution of at most 128, about a sixteenth of the default
   * run's work (the viewpoint count stays with Custom importance, whose
   * weights are per viewpoint). Off by default.
   */
  vtkSetMacro(Preview, bool);
  vtkGetMacro(Preview, bool);
  vtkBooleanMacro(Preview, bool);
  ///@}

protected:
  vtkInformationAmbientOcclusion();
  ~vtkInformationAmbientOcclusion() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  /// Port 0 follows the input's type (polydata, or the composite's own type).
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // The options start at the option table's defaults (the constructor).
  int ViewpointSubdivision;
  double DistanceFactor;
  int Projection;
  int Resolution;
  int PixelWeighting;
  int AreaEstimator;
  bool CullBackFaces;
  int ImportanceMode;
  int NumberOfBestViews;
  double ImportanceFloor;
  double ViewSelectionThreshold;
  double NormalizationClip;
  double EntropicIndex;
  int Backend;
  int NumberOfThreads;
  int VisibilityCacheSize;
  double SetupTime = 0.0;
  double VisibilityTime = 0.0;
  double ChannelTime = 0.0;
  double ExecuteTime = 0.0;
  std::string ColorTextureFileName;
  int TextureMapping;
  int TextureUpAxis;
  bool ComputeSaliency;
  bool CustomViewpointPositionsAbsolute;
  bool ComputeClassicAO;
  int ClassicAOSamples;
  double ClassicAOMaxDistance;
  double ViewUp[3] = { 0.0, 1.0, 0.0 };
  int ShadeColorMap;
  bool UseShadeRange;
  double ShadeRange[2] = { 0.0, 1.0 };
  std::string ModelTextureFileName;

  // ---- Interactive tuning ----
  int VisibilityReuseMemory;
  bool Preview;
  bool VisibilityReused = false;

private:
  std::vector<double> ViewpointWeights;
  std::unique_ptr<itao::VisibilityCache> KeptVisibility;

  vtkInformationAmbientOcclusion(const vtkInformationAmbientOcclusion&) = delete;
  void operator=(const vtkInformationAmbientOcclusion&) = delete;
};

#endif
