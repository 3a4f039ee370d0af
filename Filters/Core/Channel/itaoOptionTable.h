// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoOptionTable.h
 * @brief Every option of ITAO, defined once: its name, itao's flag, its type,
 *        default, range and (for a choice) the names of its values.
 *
 * The specs below are the one definition that the rest reads:
 * - `itao::Options` (itaoOptions.h) takes its default initialisers from them;
 * - the engine clamps the resolution and the viewpoint level to their ranges;
 * - vtkInformationAmbientOcclusion's setters clamp to their ranges, its
 *   Get<Name>MinValue/MaxValue return them, its members start at their
 *   defaults and its PrintSelf names choices by them;
 * - the command-line program `itao` builds its parser and its help text from
 *   them (`itao --list-options` prints them, one line per option, which
 *   Testing/Python/TestPluginProxy.py compares with the plugin's XML and the
 *   class);
 * - a front-end in another language can iterate `AllOptions` for its
 *   keyword names, defaults, ranges and value names.
 *
 * A spec holds its numbers as doubles (every integer range here is exact in a
 * double); `DefaultAs<T>()`, `MinAs<T>()` and `MaxAs<T>()` give them in the
 * option's own type. A Choice's Min and Max are its first and last value,
 * and its values are 0, 1, ... in order, so the value is the index in
 * `Choices`. The header needs nothing but the standard library.
 */
#ifndef itaoOptionTable_h
#define itaoOptionTable_h

#include <cstddef>
#include <cstring>

namespace itao
{

/// How an option's value is read and stored.
enum class OptionType
{
  Boolean, ///< off (0) or on (1)
  Integer, ///< a whole number in [Min, Max]
  Real,    ///< a finite number in [Min, Max]
  Choice   ///< one of `Choices` (stored as its index, an int)
};

/// One value of a Choice option.
struct OptionChoice
{
  const char* Name;    ///< as the filter's property shows it ("ProjectedArea")
  const char* Keyword; ///< as itao reads it ("projected-area"), lower case
};

/// One option.
struct OptionSpec
{
  const char* Name;    ///< the filter's property, as in pvpython ("Resolution")
  const char* Flag;    ///< itao's flag taking the value ("--resolution"); nullptr: none
  const char* Metavar; ///< the value in itao's help text ("R")
  OptionType Type;
  double Default;
  double Min;
  double Max;
  const OptionChoice* Choices; ///< Choice: NumberOfChoices values; else nullptr
  std::size_t NumberOfChoices;
  const char* Help;         ///< one phrase; the help text adds the range and default
  bool FilterProperty;      ///< a property of vtkInformationAmbientOcclusion (else itao only)

  template <typename T>
  constexpr T DefaultAs() const
  {
    return static_cast<T>(this->Default);
  }
  template <typename T>
  constexpr T MinAs() const
  {
    return static_cast<T>(this->Min);
  }
  template <typename T>
  constexpr T MaxAs() const
  {
    return static_cast<T>(this->Max);
  }
  /// `value` clamped to [Min, Max].
  template <typename T>
  constexpr T Clamp(T value) const
  {
    return value < this->MinAs<T>() ? this->MinAs<T>()
                                    : (value > this->MaxAs<T>() ? this->MaxAs<T>() : value);
  }
  /// The name of choice `value`, or nullptr when it is not one.
  constexpr const char* ChoiceName(int value) const
  {
    return value >= 0 && static_cast<std::size_t>(value) < this->NumberOfChoices
      ? this->Choices[value].Name
      : nullptr;
  }
};

namespace options
{
/// A Choice spec over `choices` (values 0..N-1).
template <std::size_t N>
constexpr OptionSpec MakeChoice(const char* name, const char* flag, const char* metavar,
  int defaultValue, const OptionChoice (&choices)[N], const char* help, bool filterProperty = true)
{
  return OptionSpec{ name, flag, metavar, OptionType::Choice, static_cast<double>(defaultValue),
    0.0, static_cast<double>(N - 1), choices, N, help, filterProperty };
}
constexpr OptionSpec MakeNumber(const char* name, const char* flag, const char* metavar,
  OptionType type, double defaultValue, double min, double max, const char* help,
  bool filterProperty = true)
{
  return OptionSpec{ name, flag, metavar, type, defaultValue, min, max, nullptr, 0, help,
    filterProperty };
}
constexpr OptionSpec MakeBoolean(
  const char* name, const char* flag, bool defaultValue, const char* help)
{
  return OptionSpec{ name, flag, nullptr, OptionType::Boolean, defaultValue ? 1.0 : 0.0, 0.0, 1.0,
    nullptr, 0, help, true };
}

// The values of the Choice options, in the order of their numbers.
inline constexpr OptionChoice ProjectionChoices[] = { { "Perspective", "perspective" },
  { "Orthographic", "orthographic" } };
inline constexpr OptionChoice PixelWeightingChoices[] = { { "SolidAngle", "solid-angle" },
  { "PixelCount", "pixel-count" } };
inline constexpr OptionChoice AreaEstimatorChoices[] = { { "Pixels", "pixels" },
  { "Analytic", "analytic" } };
inline constexpr OptionChoice ImportanceModeChoices[] = { { "ProjectedArea", "projected-area" },
  { "Uniform", "uniform" }, { "BestViews", "best-views" }, { "SalientViews", "salient-views" },
  { "Custom", "custom" } };
inline constexpr OptionChoice BackendChoices[] = { { "OSMesa", "osmesa" },
  { "Embree", "embree" }, { "CrossCheck", "crosscheck" }, { "EGL", "egl" }, { "Auto", "auto" } };
inline constexpr OptionChoice TextureMappingChoices[] = { { "Equirectangular",
                                                            "equirectangular" },
  { "CubeMap", "cubemap" } };
inline constexpr OptionChoice TextureUpAxisChoices[] = { { "+X", "+x" }, { "-X", "-x" },
  { "+Y", "+y" }, { "-Y", "-y" }, { "+Z", "+z" }, { "-Z", "-z" } };
inline constexpr OptionChoice ShadeColorMapChoices[] = { { "CoolToWarm", "cool-to-warm" },
  { "Viridis", "viridis" }, { "Inferno", "inferno" }, { "Grayscale", "grayscale" } };

// ---- The viewpoints and the cameras ----
inline constexpr OptionSpec ViewpointSubdivision = MakeNumber("ViewpointSubdivision",
  "--subdivision", "S", OptionType::Integer, 3, 0, 5,
  "viewpoint icosphere level; 3: 642 viewpoints");
inline constexpr OptionSpec DistanceFactor = MakeNumber("DistanceFactor", "--distance", "D",
  OptionType::Real, 3.0, 1.001, 1000.0, "camera distance in bounding-sphere radii");
inline constexpr OptionSpec Projection = MakeChoice("Projection", nullptr, nullptr, 0,
  ProjectionChoices, "the cameras' projection");
inline constexpr OptionSpec Resolution = MakeNumber("Resolution", "--resolution", "R",
  OptionType::Integer, 256, 16, 4096, "image side per viewpoint");
inline constexpr OptionSpec PixelWeighting = MakeChoice("PixelWeighting", nullptr, nullptr, 0,
  PixelWeightingChoices, "what a pixel counts: its solid angle or 1");
inline constexpr OptionSpec AreaEstimator = MakeChoice("AreaEstimator", "--area-estimator", "E", 1,
  AreaEstimatorChoices,
  "how an id image becomes visible areas (analytic: projected area of each triangle x the "
  "visibility of its sample points; pixels: count the pixels)");
inline constexpr OptionSpec CullBackFaces =
  MakeBoolean("CullBackFaces", "--cull-back-faces", false, "back faces are invisible");
// ---- Rendering ----
inline constexpr OptionSpec Backend = MakeChoice("Backend", "--backend", "B", 4, BackendChoices,
  "visibility backend (auto: egl on a hardware GPU, else embree; osmesa: the software "
  "reference; egl: GPU via EGL)");
inline constexpr OptionSpec NumberOfThreads = MakeNumber("NumberOfThreads", "--threads", "N",
  OptionType::Integer, 0, 0, 1024, "threads for the Embree backend; 0: all");
inline constexpr OptionSpec VisibilityCacheSize = MakeNumber("VisibilityCacheSize", nullptr,
  nullptr, OptionType::Integer, 512, 0, 65536, "pass-2 histogram cache budget in MiB");
inline constexpr OptionSpec Preview = MakeBoolean(
  "Preview", nullptr, false, "at most 162 viewpoints and 128^2 pixels while tuning");
inline constexpr OptionSpec VisibilityReuseMemory = MakeNumber("VisibilityReuseMemory", nullptr,
  nullptr, OptionType::Integer, 256, 0, 65536,
  "MiB of visibility kept between executions");
// ---- Viewpoint importance ----
inline constexpr OptionSpec ImportanceMode = MakeChoice("ImportanceMode", "--importance", "M", 0,
  ImportanceModeChoices, "viewpoint importance p(v)");
inline constexpr OptionSpec NumberOfBestViews = MakeNumber("NumberOfBestViews", "--best-views",
  "N", OptionType::Integer, 4, 1, 64, "views selected by best-views/salient-views");
inline constexpr OptionSpec ImportanceFloor = MakeNumber("ImportanceFloor", "--importance-floor",
  "F", OptionType::Real, 0.01, 0.0, 1.0, "share of p(V) held by the views not selected");
inline constexpr OptionSpec ViewSelectionThreshold = MakeNumber("ViewSelectionThreshold",
  "--selection-threshold", "R", OptionType::Real, 0.0, 0.0, 1.0,
  "stop the best-view selection once I(merged view, O) <= R I(V,O); 0: always --best-views "
  "views");
inline constexpr OptionSpec ComputeSaliency = MakeBoolean("ComputeSaliency", "--saliency", false,
  "also output the polygonal saliency (cell and point 'Saliency')");
inline constexpr OptionSpec CustomViewpointPositionsAbsolute =
  MakeBoolean("CustomViewpointPositionsAbsolute", nullptr, false,
    "custom viewpoint positions are points, not directions from the centre");
// ---- Normalisation ----
inline constexpr OptionSpec NormalizationClip = MakeNumber("NormalizationClip", "--clip", "P",
  OptionType::Real, 1.0, 0.0, 49.0,
  "percent of the surface area clipped at each end of the PMI before normalising; 0: the "
  "paper's min-max");
inline constexpr OptionSpec EntropicIndex = MakeNumber("EntropicIndex", "--entropic-index", "Q",
  OptionType::Real, 1.0, 0.1, 3.0, "Tsallis index; 1: Shannon");
// ---- Colour AO ----
inline constexpr OptionSpec TextureMapping = MakeChoice("TextureMapping", "--texture-mapping",
  "M", 0, TextureMappingChoices,
  "how --texture covers the viewpoint sphere (cubemap: a horizontal 4x3 cross)");
inline constexpr OptionSpec TextureUpAxis = MakeChoice("TextureUpAxis", "--texture-up", "A", 4,
  TextureUpAxisChoices, "the texture's up axis");
// ---- Classic AO ----
inline constexpr OptionSpec ComputeClassicAO = MakeBoolean("ComputeClassicAO", "--classic-ao",
  false, "also compute classic (ray-traced, Embree) AO: arrays 'ClassicAO'");
inline constexpr OptionSpec ClassicAOSamples = MakeNumber("ClassicAOSamples",
  "--classic-ao-samples", "N", OptionType::Integer, 256, 1, 65536, "rays per cell for --classic-ao");
inline constexpr OptionSpec ClassicAOMaxDistance = MakeNumber("ClassicAOMaxDistance",
  "--classic-ao-max-distance", "D", OptionType::Real, 0.0, 0.0, 1e30,
  "rays longer than D (input units) are unoccluded; 0: infinite");
// ---- Shading ----
inline constexpr OptionSpec ShadeColorMap = MakeChoice("ShadeColorMap", "--colormap", "NAME", 0,
  ShadeColorMapChoices, "the colour map of --shade");
inline constexpr OptionSpec UseShadeRange = MakeBoolean("UseShadeRange", nullptr, false,
  "the colour map spans ShadeRange instead of the array's range");

/// Every option, in the order of the help text.
inline constexpr const OptionSpec* AllOptions[] = { &ViewpointSubdivision, &DistanceFactor,
  &Projection, &Resolution, &PixelWeighting, &AreaEstimator, &CullBackFaces, &Backend,
  &NumberOfThreads, &VisibilityCacheSize, &Preview, &VisibilityReuseMemory, &ImportanceMode,
  &NumberOfBestViews, &ImportanceFloor, &ViewSelectionThreshold, &ComputeSaliency,
  &CustomViewpointPositionsAbsolute, &NormalizationClip, &EntropicIndex, &TextureMapping,
  &TextureUpAxis, &ComputeClassicAO, &ClassicAOSamples, &ClassicAOMaxDistance, &ShadeColorMap,
  &UseShadeRange };

/// The spec named `name` (OptionSpec::Name), or nullptr.
inline const OptionSpec* FindOption(const char* name)
{
  for (const OptionSpec* spec : AllOptions)
  {
    if (std::strcmp(spec->Name, name) == 0)
    {
      return spec;
    }
  }
  return nullptr;
}
} // namespace options

} // namespace itao

#endif
