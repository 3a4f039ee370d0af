// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoChannel.h
 * @brief The information channel V -> O between viewpoints and polygons, in
 *        memory that grows with cells + viewpoints (never cells x viewpoints).
 *
 * Notation (log base 2, 0 log 0 = 0):
 * - a(o,v): weighted visible area of cell o from viewpoint v, a(v) = sum_o a(o,v).
 * - w(v) >= 0: unnormalised viewpoint importance, W = sum_v w(v) over the views
 *   that see something (a view with a(v) = 0 has p(O|v) undefined and gets
 *   p(v) = 0 whatever its importance).
 * - p(v) = w(v)/W, p(o|v) = a(o,v)/a(v), p(o) = sum_v p(v) p(o|v),
 *   p(v|o) = p(v) p(o|v) / p(o).
 *
 * Streaming decomposition used here. With q(o,v) = w(v) p(o|v):
 *   S0(o) = sum_v q(o,v),  S1(o) = sum_v q(o,v) log2 p(o|v)
 *   p(o)   = S0(o) / W
 *   PMI(o) = sum_v p(v|o) log2(p(v|o)/p(v)) = S1(o)/S0(o) - log2 p(o)
 * and, for the Havrda-Charvat/Tsallis index q != 1 (EntropicIndex),
 *   Tq(o) = sum_v w(v) p(o|v)^q,
 *   Iq(o) = (sum_v p(v|o)^q p(v)^(1-q) - 1)/((q-1) ln 2) = (Tq(o)/(W p(o)^q) - 1)/((q-1) ln 2),
 *   divided by ln 2 so that it is in bits and tends to PMI(o) as q -> 1.
 * All per-cell sums are updated view by view (pass 1, `AddView`). The
 * per-view quantities need the final p(o), so they are computed in a second
 * pass over the views (`ViewMeasures`):
 *   VMI(v) = sum_o p(o|v) log2(p(o|v)/p(o)),  H(v) = -sum_o p(o|v) log2 p(o|v),
 *   I(V,O) = sum_v p(v) VMI(v) = sum_o p(o) PMI(o).
 */
#ifndef itaoChannel_h
#define itaoChannel_h

#include "itaoTypes.h"
#include "itaoViewHistogram.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace itao
{

/// The per-view measures of the second pass.
struct ViewMeasures
{
  double VMI = 0.0;          ///< Shannon viewpoint mutual information I(v,O)
  double Entropy = 0.0;      ///< viewpoint entropy H(v)
  double GeneralizedMI = 0.0; ///< Iq(v,O) for the channel's entropic index (= VMI when q = 1)
};

class InformationChannel
{
public:
  /**
   * Starts a channel over `numberOfCells` polygons and `numberOfViews`
   * viewpoints. `entropicIndex` q > 0 selects the generalised measure that
   * `GetGeneralizedPMI` reports (q = 1: Shannon).
   */
  void Initialize(std::size_t numberOfCells, std::size_t numberOfViews, double entropicIndex = 1.0);

  /// Pass 1: adds viewpoint `v` with importance `weight` (unnormalised, >= 0).
  void AddView(std::size_t v, double weight, const ViewHistogram& h);

  /**
   * Between pass 1 and FinishCells, when the views were split across
   * processes: `sum` must replace each array it is given by its element-wise
   * sum over all processes. Every per-cell and per-view sum is additive over
   * views, so the channel then equals the one of a single process.
   */
  void SumAcrossProcesses(const std::function<void(double*, std::size_t)>& sum);

  /// Ends pass 1: computes W, p(v), p(o), PMI(o) and Iq(o).
  void FinishCells();

  /// Pass 2 (after FinishCells): the measures of a view from its histogram.
  ViewMeasures ComputeViewMeasures(const ViewHistogram& h) const;

  /**
   * The same for view `v`, whose histogram `h` must be the one AddView was
   * given: AddView kept sum_o p(o|v) log2 p(o|v) of the views with a
   * non-zero importance, so that (Shannon) only VMI(v) = sum_o p(o|v) log2
   * p(o|v) - sum_o p(o|v) log2 p(o) remains, with no logarithm per cell.
   */
  ViewMeasures ComputeViewMeasures(std::size_t v, const ViewHistogram& h) const;

  /// The same from a histogram held as `n` cells and areas in arrays of
  /// their own (the engine's cache), total a(v).
  ViewMeasures ComputeViewMeasures(std::size_t v, const uint32_t* cells, const double* areas,
    std::size_t n, double total) const;

  /**
   * Whether view `v` (total a(v) = `total`) gets its measures from
   * ComputeViewMeasuresFromDot: Shannon, w(v) > 0, after FinishCells. Then
   * only dot = sum_o a(o,v) log2 p(o) (GetLog2CellProbabilities) is needed,
   * which a store of the histograms can compute without unpacking them.
   */
  bool MeasuresFromDot(std::size_t v, double total) const;
  /// The measures of view `v` from dot = sum_o a(o,v) log2 p(o) (MeasuresFromDot).
  ViewMeasures ComputeViewMeasuresFromDot(std::size_t v, double dot, double total) const;
  /// log2 p(o) (0 for never-seen cells). Valid after FinishCells.
  const std::vector<double>& GetLog2CellProbabilities() const { return this->LPO; }

  std::size_t GetNumberOfCells() const { return this->S0.size(); }
  std::size_t GetNumberOfViews() const { return this->Weights.size(); }
  double GetEntropicIndex() const { return this->Q; }

  /// p(v) (0 for views that see nothing). Valid after FinishCells.
  const std::vector<double>& GetViewProbabilities() const { return this->PV; }
  /// a(v), the total weighted visible area of each view.
  const std::vector<double>& GetViewAreas() const { return this->ViewArea; }
  /// sum_v a(o,v); 0 = never seen.
  const std::vector<double>& GetVisibleArea() const { return this->VisibleArea; }
  /// p(o). Valid after FinishCells.
  const std::vector<double>& GetCellProbabilities() const { return this->PO; }
  /// PMI(o) in bits; NaN for never-seen cells. Valid after FinishCells.
  const std::vector<double>& GetPMI() const { return this->PMI; }
  /// Iq(o); equals PMI when q == 1; NaN for never-seen cells.
  const std::vector<double>& GetGeneralizedPMI() const { return this->IQ; }
  /// The per-cell arrays of the getters above and GetColorInformation's (TakeCellResults).
  struct CellResults
  {
    std::vector<double> PMI, GeneralizedPMI, VisibleArea, CellProbability, ColorInformation;
  };
  /**
   * Moves PMI, Iq, the visible area, p(o) and the colour information out
   * instead of copying them (32 or more bytes per cell that a copy would
   * touch afresh): their getters return empty arrays until the next
   * Initialize and FinishCells. Valid after FinishCells.
   */
  CellResults TakeCellResults();
  /// I(V,O) = sum_o p(o) PMI(o). Valid after FinishCells.
  double GetMutualInformation() const { return this->MI; }
  /// sum_o p(o) Iq(o).
  double GetGeneralizedMutualInformation() const { return this->MIQ; }

  /**
   * Colour ambient occlusion (paper section 4). Call after Initialize and
   * before the first AddView (Initialize drops the colours, so a channel that
   * is rebuilt must get them again): `rgb` holds c(v) in [0, 1], 3 per view.
   * Then AddView also accumulates, per cell and channel a,
   *   C0a(o) = sum_v q(o,v) (1 - c_a(v)),  C1a(o) = sum_v q(o,v) (1 - c_a(v)) log2 p(o|v)
   * and FinishCells gives
   *   I_a(o) = sum_v I(o,v) (1 - c_a(v)) = C1a(o)/S0(o) - log2 p(o) C0a(o)/S0(o),
   * I(o,v) = p(v|o) log2(p(v|o)/p(v)). With c = 0, I_a = PMI to rounding.
   * Returns false (and sets nothing) when rgb.size() != 3 * views.
   */
  bool SetViewColors(const std::vector<double>& rgb);
  bool HasViewColors() const { return !this->Colors.empty(); }
  /// I_a(o), 3 per cell (R, G, B), in bits; NaN for never-seen cells; empty without colours.
  const std::vector<double>& GetColorInformation() const { return this->ColorInfo; }

private:
  /// S0 from VisibleArea, which it equals while every view had w(v) = a(v).
  void SeparateS0();
  /**
   * AddView for Shannon measures without view colours, fused: per block of
   * entries p(o|v) = a(o,v) * inv and its log2 (vectorised), then the sums
   * while both are in L1; also records the view's sum of p log2 p.
   */
  void AddShannonView(std::size_t v, double w, double inv, bool areaWeighted, const ViewHistogram& h);
  /// AddView for generalised measures or view colours: p(o|v) and its log2
  /// for the whole view first (vectorised), then the sums.
  void AddGeneralView(std::size_t v, double w, double inv, bool areaWeighted, const ViewHistogram& h);

  double Q = 1.0;
  std::vector<double> Weights, ViewArea, PV;
  /// sum_o p(o|v) log2 p(o|v), from AddView (views with w(v) > 0).
  std::vector<double> ViewPLogP;
  std::vector<char> HasViewPLogP;
  std::vector<double> S0, S1, TQ, VisibleArea;
  /// S0 is not kept apart (yet): it equals VisibleArea (see SeparateS0).
  bool S0IsVisibleArea = true;
  std::vector<double> PO, LPO, PMI, IQ; ///< LPO = log2 p(o)
  double W = 0.0, MI = 0.0, MIQ = 0.0;
  std::vector<double> Colors;         ///< 3 per view, or empty
  std::vector<double> C0, C1, ColorInfo; ///< 3 per cell
};

/// The default NormalizationClip: the percent of the surface area clipped at each end.
constexpr double DefaultNormalizationClip = 1.0;

/**
 * The default range floor (bits): a mesh without occlusion (a sphere, whose
 * PMI spans a few hundredths of a bit) is not stretched into false contrast,
 * while real occlusion (a clipped range of 0.8 to 1.6 bits on the bundled
 * scans) is never flattened.
 */
constexpr double DefaultMinimumNormalizationRange = 0.5;

/**
 * The `clipPercent` (0..49) and 100 - `clipPercent` weighted percentiles
 * `lo` <= `hi` of the finite values values[stride * i + offset], value i
 * weighing weights[i] (`weights` empty or all zero: every value weighs 1).
 * With `clipPercent` 0 they are the minimum and the maximum. `lo` is the
 * smallest value with at least `clipPercent` % of the weight at or below it,
 * `hi` the largest with at least that share at or above it. Returns false
 * (lo, hi untouched) when no value is finite.
 */
bool WeightedPercentileRange(const std::vector<double>& values, const std::vector<double>& weights,
  double clipPercent, double& lo, double& hi, std::size_t stride = 1, std::size_t offset = 0);

/**
 * 1 - clamp((x - lo) / max(hi - lo, minimumRange), 0, 1) for each finite x of
 * `values`, 0 for the others: the AO of values normalised to [lo, hi].
 */
std::vector<float> AmbientOcclusionInRange(
  const std::vector<double>& values, double lo, double hi, double minimumRange);

/**
 * Maps PMI to an ambient-occlusion value in [0, 1] (1 = fully exposed):
 * AO = 1 - clamp((PMI - lo) / max(hi - lo, minimumRange), 0, 1), where lo and
 * hi are the `clipPercent` and 100 - `clipPercent` percentiles of the PMI of
 * the visible (finite PMI) cells, each cell weighing its `cellArea` (empty:
 * each cell weighs 1), so that a few barely visible cells (a small object in
 * a cavity, faces seen through a crack) cannot wash out the visible surface:
 * at most `clipPercent` % of the surface saturates at each end.
 * `clipPercent` 0 is the paper's plain min-max. NaN PMI (never seen) gives 0.
 */
std::vector<float> NormalizeToAmbientOcclusion(const std::vector<double>& pmi, double clipPercent,
  const std::vector<double>& cellArea = {},
  double minimumRange = DefaultMinimumNormalizationRange);

/**
 * The area of every cell: the sum of its triangles' areas in `scene`
 * (`triangleCell` maps triangle to cell; ids >= numberOfCells are ignored).
 */
std::vector<double> CellAreas(
  const Scene& scene, const std::vector<uint32_t>& triangleCell, std::size_t numberOfCells);

} // namespace itao

#endif
