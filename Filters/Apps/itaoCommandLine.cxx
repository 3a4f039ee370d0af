// SPDX-License-Identifier: BSD-3-Clause
#include "itaoCommandLine.h"

#include "vtkInformationAmbientOcclusion.h"

#include "itaoAtomicFile.h"
#include "itaoOptionTable.h"
#include "itaoShading.h"

#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <vtksys/CommandLineArguments.hxx>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace itao
{
namespace cli
{
namespace
{
namespace opt = itao::options;

// ---- The options only itao has ----
constexpr OptionChoice CompressionChoices[] = { { "None", "none" }, { "LZ4", "lz4" },
  { "ZLib", "zlib" } };
constexpr OptionSpec CompressionSpec = opt::MakeChoice("Compression", "--compression", "C",
  static_cast<int>(Compression::LZ4), CompressionChoices,
  "compression of the .vtp outputs (zlib: smaller, several times slower to write)", false);
constexpr OptionSpec PictureSizeSpec = opt::MakeNumber("PictureSize", "--png-size", "N",
  OptionType::Integer, 800, 16, 4096, "picture side in pixels", false);
constexpr OptionSpec ToonSpec = opt::MakeNumber("ToonBands", "--toon", "N", OptionType::Integer, 0,
  1, 64, "--png with N-band cel shading (headlight) times the (colour) AO; off by default", false);

/// The options of itao's own table, after the filter's, for --list-options.
constexpr const OptionSpec* OwnOptions[] = { &CompressionSpec, &PictureSizeSpec, &ToonSpec };

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// A parsed value: the number (Integer, Real), the choice's index, or the text.
struct Value
{
  double Number = 0.0;
  int Choice = 0;
  const char* Text = "";
};

/// What the flags' actions change.
struct Context
{
  vtkInformationAmbientOcclusion* Filter;
  Settings* S;
  int Status = Continue;   ///< set by an action that ends the parse
  bool Positional = false; ///< the parse stopped at an input file name
};

/// Sets what a flag means; false (with Status set, the reason printed) on failure.
using Action = bool (*)(Context&, const Value&);
/// A Choice flag's matching of its (lower-case) value: the choice's index, or -1.
using Matcher = int (*)(const OptionSpec&, const std::string&);

/**
 * One flag of itao. With a Spec of type Integer, Real or Choice it takes a
 * value parsed and checked against the spec; with a Boolean Spec or neither
 * Spec nor Metavar it is a switch; with only a Metavar it takes a text.
 */
struct Flag
{
  const OptionSpec* Spec; ///< the option's definition; nullptr: a flag of itao's own
  const char* Name;       ///< the flag when Spec is null ("--png")
  const char* Alias;      ///< a short form ("-o"), or nullptr
  const char* Metavar;    ///< a text value's name in the help ("FILE"); nullptr: none
  const char* Help;       ///< nullptr: the spec's
  const char* What;       ///< a Choice's noun in "unknown <What> 'x' (...)"
  Action Set;
  Matcher Match = nullptr; ///< nullptr: the choices' keywords, exactly
};

const char* FlagName(const Flag& f)
{
  return f.Spec && f.Spec->Flag ? f.Spec->Flag : f.Name;
}

bool TakesValue(const Flag& f)
{
  return f.Spec ? f.Spec->Type != OptionType::Boolean : f.Metavar != nullptr;
}

/// Parses "X,Y,Z" for `option` into `v`; false (with a message) otherwise.
bool ParseVector(const char* option, const char* text, double v[3])
{
  char end = 0;
  if (std::sscanf(text, "%lf,%lf,%lf%c", v, v + 1, v + 2, &end) != 3 || !std::isfinite(v[0]) ||
    !std::isfinite(v[1]) || !std::isfinite(v[2]))
  {
    std::cerr << "itao: " << option << " needs X,Y,Z, got '" << text << "'\n";
    return false;
  }
  return true;
}

/// Fails the parse with exit status 2; the message is printed by the caller.
bool Refuse(Context& c)
{
  c.Status = 2;
  return false;
}

bool SetUp(Context& c, const Value& v)
{
  double up[3];
  if (!ParseVector("--up", v.Text, up))
  {
    return Refuse(c);
  }
  if (up[0] == 0 && up[1] == 0 && up[2] == 0)
  {
    std::cerr << "itao: --up needs a non-zero direction\n";
    return Refuse(c);
  }
  c.Filter->SetViewUp(up);
  return true;
}

bool SetShadeRange(Context& c, const Value& v)
{
  ShadingOptions& o = c.S->Shading;
  char* end = nullptr;
  o.Range[0] = std::strtod(v.Text, &end);
  const bool comma = end && *end == ',';
  if (comma)
  {
    o.Range[1] = std::strtod(end + 1, &end);
  }
  if (!comma || !end || *end || !std::isfinite(o.Range[0]) || !std::isfinite(o.Range[1]) ||
    !(o.Range[0] < o.Range[1]))
  {
    std::cerr << "itao: --shade-range needs LO,HI with LO < HI, got '" << v.Text << "'\n";
    return Refuse(c);
  }
  o.HaveRange = true;
  return true;
}

bool ReadWeights(const std::string& file, vtkInformationAmbientOcclusion* filter,
  vtkSmartPointer<vtkPolyData>& points);

bool SetWeights(Context& c, const Value& v)
{
  c.S->WeightsFile = v.Text;
  if (const std::string why = itao::InputFileProblem(v.Text); !why.empty())
  {
    std::cerr << "itao: cannot read the weights file " << v.Text << ": " << why << "\n";
    return Refuse(c);
  }
  return ReadWeights(v.Text, c.Filter, c.S->CustomPoints) || Refuse(c);
}

bool ShowHelp(Context& c, const Value&)
{
  PrintUsage(std::cout);
  c.Status = 0;
  return false;
}

bool ShowOptions(Context& c, const Value&)
{
  PrintOptionList(std::cout);
  c.Status = 0;
  return false;
}

/// --colormap: the names itao::ColorMapFromName reads ("Cool to Warm", "greyscale", ...).
int MatchColorMap(const OptionSpec&, const std::string& value)
{
  itao::ColorMap map;
  return itao::ColorMapFromName(value, map) ? static_cast<int>(map) : -1;
}

/// --texture-up: "+x" .. "-z", and "x", "y", "z" for the positive axes.
int MatchAxis(const OptionSpec& spec, const std::string& value)
{
  for (std::size_t k = 0; k < spec.NumberOfChoices; ++k)
  {
    const char* axis = spec.Choices[k].Keyword;
    if (value == axis || (value.size() == 1 && value[0] == axis[1] && axis[0] == '+'))
    {
      return static_cast<int>(k);
    }
  }
  return -1;
}

using Filter = vtkInformationAmbientOcclusion;

// clang-format off
/// Every flag, in the order of the help text.
const Flag Flags[] = {
  { nullptr, "--output", "-o", "FILE", ".vtp or .vtk (all arrays), or .ply (AO as vertex colour "
    "and quality)", nullptr, [](Context& c, const Value& v) { c.S->Output = v.Text; return true; } },
  { nullptr, "--png", nullptr, "FILE", "picture of the mesh shaded by the point InformationAO, "
    "seen from above, upright (see --png-view, --up); .png or .jpg", nullptr,
    [](Context& c, const Value& v) { c.S->Picture = v.Text; return true; } },
  { &PictureSizeSpec, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.S->PictureSize = static_cast<int>(v.Number); return true; } },
  { nullptr, "--viewpoints", nullptr, "FILE", "also write the viewpoint sphere (VMI, p(v), ...) "
    "as .vtp", nullptr,
    [](Context& c, const Value& v) { c.S->ViewpointsFile = v.Text; return true; } },
  { &CompressionSpec, nullptr, nullptr, nullptr, nullptr, "compression",
    [](Context& c, const Value& v) { c.S->VTPCompression = static_cast<Compression>(v.Choice);
      return true; } },
  { &opt::ViewpointSubdivision, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetViewpointSubdivision(int(v.Number)); return true; } },
  { &opt::Resolution, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetResolution(int(v.Number)); return true; } },
  { &opt::Backend, nullptr, nullptr, nullptr, nullptr, "backend",
    [](Context& c, const Value& v) { c.Filter->SetBackend(v.Choice); return true; } },
  { &opt::DistanceFactor, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetDistanceFactor(v.Number); return true; } },
  { nullptr, "--orthographic", nullptr, nullptr, "orthographic cameras (default perspective)",
    nullptr, [](Context& c, const Value&) { c.Filter->SetProjection(Filter::ORTHOGRAPHIC);
      return true; } },
  { nullptr, "--pixel-count", nullptr, nullptr, "count pixels as 1 instead of their solid angle",
    nullptr, [](Context& c, const Value&) { c.Filter->SetPixelWeighting(Filter::PIXEL_COUNT);
      return true; } },
  { &opt::AreaEstimator, nullptr, nullptr, nullptr, nullptr, "area estimator",
    [](Context& c, const Value& v) { c.Filter->SetAreaEstimator(v.Choice); return true; } },
  { &opt::CullBackFaces, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value&) { c.Filter->CullBackFacesOn(); return true; } },
  { &opt::ImportanceMode, nullptr, nullptr, nullptr, nullptr, "importance",
    [](Context& c, const Value& v) { c.Filter->SetImportanceMode(v.Choice);
      c.S->ImportanceGiven = true; return true; } },
  { &opt::NumberOfBestViews, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetNumberOfBestViews(int(v.Number)); return true; } },
  { &opt::ImportanceFloor, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetImportanceFloor(v.Number); return true; } },
  { &opt::ViewSelectionThreshold, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetViewSelectionThreshold(v.Number); return true; } },
  { nullptr, "--weights", nullptr, "FILE", "custom importance (implies --importance custom): one "
    "weight per line (one per viewpoint, in the order of the viewpoint output), or 'x y z w' per "
    "line (a view direction and its importance, added to the nearest viewpoint), or "
    "'x y z w r g b' (also a colour in [0, 1]: colour AO from these colours, in place of "
    "--texture; with another --importance only the colours are used)", nullptr, SetWeights },
  { &opt::ComputeSaliency, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value&) { c.Filter->ComputeSaliencyOn(); return true; } },
  { nullptr, "--png-view", nullptr, "V", "picture from: picture (default: the lowest-VMI view 10 "
    "to 50 degrees above the horizon), best (the lowest VMI) or a viewpoint index", nullptr,
    [](Context& c, const Value& v) { c.S->PictureView = v.Text; return true; } },
  { nullptr, "--up", nullptr, "X,Y,Z", "the scene's up direction for pictures (default 0,1,0; "
    "0,0,1 for Z-up)", nullptr, SetUp },
  { &opt::NormalizationClip, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetNormalizationClip(v.Number); return true; } },
  { &opt::EntropicIndex, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetEntropicIndex(v.Number); return true; } },
  { &opt::NumberOfThreads, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetNumberOfThreads(int(v.Number)); return true; } },
  { nullptr, "--texture", nullptr, "FILE", "colour AO from a PNG/JPEG/TIFF/BMP environment "
    "texture on the viewpoint sphere; --png then shows the colour AO", nullptr,
    [](Context& c, const Value& v) { c.S->Texture = v.Text; return true; } },
  { &opt::TextureMapping, nullptr, nullptr, nullptr, nullptr, "texture mapping",
    [](Context& c, const Value& v) { c.S->TextureMapping = v.Choice; return true; } },
  { &opt::TextureUpAxis, nullptr, nullptr, nullptr, nullptr, "texture up axis",
    [](Context& c, const Value& v) { c.S->TextureUp = v.Choice; return true; }, MatchAxis },
  { &ToonSpec, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.S->ToonBands = static_cast<int>(v.Number); return true; } },
  { &opt::ComputeClassicAO, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value&) { c.Filter->ComputeClassicAOOn(); return true; } },
  { &opt::ClassicAOSamples, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetClassicAOSamples(int(v.Number)); return true; } },
  { &opt::ClassicAOMaxDistance, nullptr, nullptr, nullptr, nullptr, nullptr,
    [](Context& c, const Value& v) { c.Filter->SetClassicAOMaxDistance(v.Number); return true; } },
  { nullptr, "--png-array", nullptr, "NAME", "--png shaded by this point array (grey, [0,1]), "
    "e.g. ClassicAO", nullptr,
    [](Context& c, const Value& v) { c.S->PictureArray = v.Text; return true; } },
  { nullptr, "--png-cells", nullptr, nullptr, "--png shaded by the cell array (flat per cell) "
    "instead of the points", nullptr,
    [](Context& c, const Value&) { c.S->PictureCells = true; return true; } },
  { nullptr, "--png-wireframe", nullptr, nullptr, "--png shows the triangles' edges (black on "
    "white) instead", nullptr,
    [](Context& c, const Value&) { c.S->PictureWireframe = true; return true; } },
  { nullptr, "--png-direction", nullptr, "X,Y,Z", "--png from the viewpoint nearest this "
    "direction from the centre", nullptr, [](Context& c, const Value& v) {
      return ParseVector("--png-direction", v.Text, c.S->PictureDirection) || Refuse(c); } },
  { nullptr, "--shade", nullptr, "ARRAY", "colour a point (else cell) array through --colormap "
    "and multiply by the point InformationAO: point array 'ShadedScalar' (RGB)", nullptr,
    [](Context& c, const Value& v) { c.S->Shading.Array = v.Text; return true; } },
  { &opt::ShadeColorMap, nullptr, nullptr, nullptr, nullptr, "colour map",
    [](Context& c, const Value& v) { c.S->Shading.ColorMap = v.Choice; return true; },
    MatchColorMap },
  { nullptr, "--shade-range", nullptr, "LO,HI", "the values at the colour map's ends (default: "
    "the array's range)", nullptr, SetShadeRange },
  { nullptr, "--model-texture", nullptr, "FILE", "the model's texture (PNG/JPEG) at the points' "
    "texture coordinates times the point InformationAO: point array 'ShadedTexture' (RGB); --png "
    "then shows ShadedScalar, else ShadedTexture", nullptr,
    [](Context& c, const Value& v) { c.S->Shading.ModelTexture = v.Text; return true; } },
  { nullptr, "--quiet", "-q", nullptr, "no progress bar, no summary and no warnings", nullptr,
    [](Context& c, const Value&) { c.S->Quiet = true; return true; } },
  { nullptr, "--list-options", nullptr, nullptr, "the options' names, defaults and ranges, one "
    "per line (tab-separated)", nullptr, ShowOptions },
  { nullptr, "--help", "-h", nullptr, "this text", nullptr, ShowHelp },
};
// clang-format on

/**
 * A whole-token decimal number: no leading blank, nothing after it, finite
 * (no nan or inf), not hexadecimal; `integer`: digits only (an optional sign),
 * within long long.
 */
bool ParseNumber(const char* text, bool integer, double& value)
{
  if (!text || !*text || std::isspace(static_cast<unsigned char>(*text)) ||
    std::strpbrk(text, "xX") != nullptr)
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  if (integer)
  {
    const long long v = std::strtoll(text, &end, 10);
    value = static_cast<double>(v);
    return *end == 0 && errno != ERANGE;
  }
  value = std::strtod(text, &end);
  return *end == 0 && std::isfinite(value);
}

/// The range of an option as the messages state it: "16..4096".
std::string RangeText(const OptionSpec& spec)
{
  std::ostringstream s;
  s << spec.Min << ".." << spec.Max;
  return s.str();
}

/// The choices of a Choice as itao lists them: the default first, then the others in order.
std::vector<std::size_t> ListedChoices(const OptionSpec& spec)
{
  const auto first = spec.DefaultAs<std::size_t>();
  std::vector<std::size_t> order = { first };
  for (std::size_t k = 0; k < spec.NumberOfChoices; ++k)
  {
    if (k != first)
    {
      order.push_back(k);
    }
  }
  return order;
}

/// The keywords of a Choice, "a, b, c" (the default first).
std::string KeywordList(const OptionSpec& spec)
{
  std::string list;
  for (std::size_t k : ListedChoices(spec))
  {
    list += (list.empty() ? "" : ", ") + std::string(spec.Choices[k].Keyword);
  }
  return list;
}

/// Reads `text` as the value of `f` into `v`; false after printing why not.
bool ParseValue(const Flag& f, const char* text, Value& v)
{
  const OptionSpec* spec = f.Spec;
  v.Text = text;
  if (!spec || spec->Type == OptionType::Boolean)
  {
    return true;
  }
  if (spec->Type == OptionType::Choice)
  {
    const std::string m = Lower(text);
    v.Choice = f.Match ? f.Match(*spec, m) : -1;
    for (std::size_t k = 0; !f.Match && k < spec->NumberOfChoices; ++k)
    {
      v.Choice = m == spec->Choices[k].Keyword ? static_cast<int>(k) : v.Choice;
    }
    if (v.Choice < 0)
    {
      std::cerr << "itao: unknown " << f.What << " '" << m << "' (" << KeywordList(*spec) << ")\n";
    }
    return v.Choice >= 0;
  }
  const bool integer = spec->Type == OptionType::Integer;
  // Refused with the option and its range, never clamped.
  if (!ParseNumber(text, integer, v.Number) || v.Number < spec->Min || v.Number > spec->Max)
  {
    std::cerr << "itao: " << FlagName(f) << " needs " << (integer ? "an integer" : "a number")
              << " in " << RangeText(*spec) << ", got '" << text << "'\n";
    return false;
  }
  return true;
}

/// A flag bound to the parse it is part of (vtksys' call data).
struct Binding
{
  const Flag* F;
  Context* C;
};

int OnFlag(const char*, const char* text, void* data)
{
  const Binding& b = *static_cast<const Binding*>(data);
  Value v;
  if (!ParseValue(*b.F, text ? text : "", v))
  {
    b.C->Status = 2;
    return 0;
  }
  return b.F->Set(*b.C, v) ? 1 : 0;
}

/// An argument that is no flag: the input, or an unknown option.
int OnOther(const char* argument, void* data)
{
  Context& c = *static_cast<Context*>(data);
  if (argument[0] == '-')
  {
    std::cerr << "itao: unknown option " << argument << "\n";
    PrintUsage(std::cerr);
    c.Status = 2;
    return 0;
  }
  if (!c.S->Input.empty())
  {
    std::cerr << "itao: more than one input (" << c.S->Input << ", " << argument << ")\n";
    c.Status = 2;
    return 0;
  }
  c.S->Input = argument;
  c.Positional = true; // vtksys stops at an unknown argument: the parse goes on after it
  return 1;
}

/**
 * Parses argv[first..] with one vtksys parser over Flags. Returns the index
 * after an input file name where the parse stopped (vtksys stops there), or
 * argc when all was read, or -1 when it failed or ended (c.Status).
 */
int ParseFrom(int first, int argc, char* argv[], std::vector<Binding>& bindings, Context& c)
{
  vtksys::CommandLineArguments args;
  args.Initialize(argc - first + 1, argv + first - 1);
  for (Binding& b : bindings)
  {
    const auto type = TakesValue(*b.F) ? vtksys::CommandLineArguments::SPACE_ARGUMENT
                                       : vtksys::CommandLineArguments::NO_ARGUMENT;
    const char* help = b.F->Help ? b.F->Help : b.F->Spec->Help;
    args.AddCallback(FlagName(*b.F), type, OnFlag, &b, help);
    if (b.F->Alias)
    {
      args.AddCallback(b.F->Alias, type, OnFlag, &b, help);
    }
  }
  args.SetUnknownArgumentCallback(OnOther);
  args.SetClientData(&c);
  c.Positional = false;
  if (!args.Parse())
  {
    if (c.Status == Continue) // vtksys fails in silence on a last flag without its value
    {
      std::cerr << "itao: " << argv[argc - 1] << " needs a value\n";
      PrintUsage(std::cerr);
      c.Status = 2;
    }
    return -1;
  }
  return c.Positional ? first + static_cast<int>(args.GetLastArgument()) : argc;
}

/// The help text's left column: "  --resolution R".
std::string FlagColumn(const Flag& f)
{
  std::string s = "  ";
  if (f.Alias)
  {
    s += std::string(f.Alias) + ", ";
  }
  s += FlagName(f);
  const char* metavar = f.Spec ? f.Spec->Metavar : f.Metavar;
  if (TakesValue(f) && metavar)
  {
    s += std::string(" ") + metavar;
  }
  return s;
}

/// A flag's help: its phrase, and for a spec its range or choices and default.
std::string FlagHelp(const Flag& f)
{
  const OptionSpec* spec = f.Spec;
  std::ostringstream s;
  s << (f.Help ? f.Help : spec->Help);
  if (!spec || spec->Type == OptionType::Boolean)
  {
    return s.str();
  }
  if (spec->Type == OptionType::Choice)
  {
    const std::string list = KeywordList(*spec);
    const std::size_t comma = list.find(',');
    s << ": " << list.substr(0, comma) << " (default)"
      << (comma == std::string::npos ? std::string() : list.substr(comma));
    return s.str();
  }
  s << " (" << RangeText(*spec);
  if (spec->Default >= spec->Min && spec->Default <= spec->Max)
  {
    s << ", default " << spec->Default;
  }
  s << ")";
  return s.str();
}

/// Prints `column` and `text` wrapped at 94 characters, continued at column 24.
void PrintWrapped(std::ostream& os, const std::string& column, const std::string& text)
{
  const std::size_t indent = 24, width = 94;
  std::string line = column.size() + 2 <= indent ? column + std::string(indent - column.size(), ' ')
                                                 : column + "  ";
  std::istringstream words(text);
  std::string word;
  bool first = true;
  while (words >> word)
  {
    if (!first && line.size() + 1 + word.size() > width)
    {
      os << line << "\n";
      line = std::string(indent, ' ');
      first = true;
    }
    line += (first ? "" : " ") + word;
    first = false;
  }
  os << line << "\n";
}

const char* TypeName(OptionType type)
{
  switch (type)
  {
    case OptionType::Boolean:
      return "boolean";
    case OptionType::Integer:
      return "integer";
    case OptionType::Real:
      return "real";
    case OptionType::Choice:
      return "choice";
  }
  return "?";
}

void PrintOptionLine(std::ostream& os, const OptionSpec& spec)
{
  char numbers[80];
  std::snprintf(numbers, sizeof(numbers), "%.17g\t%.17g\t%.17g", spec.Default, spec.Min, spec.Max);
  std::string choices;
  for (std::size_t k = 0; k < spec.NumberOfChoices; ++k)
  {
    choices += (k ? "," : "") + std::string(spec.Choices[k].Name) + "=" + spec.Choices[k].Keyword;
  }
  os << "option\t" << spec.Name << "\t" << (spec.Flag ? spec.Flag : "-") << "\t"
     << TypeName(spec.Type) << "\t" << numbers << "\t" << (choices.empty() ? "-" : choices) << "\t"
     << (spec.FilterProperty ? "filter" : "itao") << "\n";
}

/**
 * Reads --weights: one number per line (per-viewpoint weights), or four
 * (direction x y z and importance), or seven (also the colour r g b in
 * [0, 1]). Blank lines and lines starting with '#' are skipped. False after
 * printing why the file is refused.
 */
bool ReadWeightRows(const std::string& file, std::vector<std::vector<double>>& rows)
{
  std::ifstream in(file);
  if (!in)
  {
    std::cerr << "itao: cannot read the weights file " << file << "\n";
    return false;
  }
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo)
  {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#')
    {
      continue;
    }
    std::vector<double> row;
    const char* c = line.c_str();
    for (char* end = nullptr;; c = end)
    {
      c += std::strspn(c, " \t,\r");
      if (!*c)
      {
        break;
      }
      row.push_back(std::strtod(c, &end)); // NaN and negative values are reported by the filter
      if (end == c)
      {
        std::cerr << "itao: " << file << ":" << lineNo << ": not a number: " << c << "\n";
        return false;
      }
    }
    const char* why = row.size() != 1 && row.size() != 4 && row.size() != 7 ? "count"
      : !rows.empty() && row.size() != rows[0].size()                     ? "mixed"
                                                                          : nullptr;
    for (std::size_t k = 4; !why && k < row.size(); ++k)
    {
      if (!(row[k] >= 0.0 && row[k] <= 1.0))
      {
        std::cerr << "itao: " << file << ":" << lineNo << ": colour " << row[k]
                  << " is not in [0, 1]\n";
        return false;
      }
    }
    if (why)
    {
      std::cerr << "itao: " << file << ":" << lineNo
                << (why[0] == 'c' ? ": expected 1 number (a weight), 4 (x y z importance) or 7 "
                                    "(x y z importance r g b), got " + std::to_string(row.size())
                                  : std::string(": mixes lines of different kinds (weights, "
                                                "directions, colours)"))
                << "\n";
      return false;
    }
    rows.push_back(row);
  }
  if (rows.empty())
  {
    std::cerr << "itao: the weights file " << file << " holds no weights\n";
    return false;
  }
  return true;
}

/**
 * --weights: per-viewpoint weights go to the filter; directions with their
 * importance (and colours, as the point array Color) to `points`, the
 * filter's input port 1.
 */
bool ReadWeights(const std::string& file, vtkInformationAmbientOcclusion* filter,
  vtkSmartPointer<vtkPolyData>& points)
{
  std::vector<std::vector<double>> rows;
  if (!ReadWeightRows(file, rows))
  {
    return false;
  }
  if (rows[0].size() == 1)
  {
    filter->SetNumberOfViewpointWeights(static_cast<int>(rows.size()));
    for (std::size_t v = 0; v < rows.size(); ++v)
    {
      filter->SetViewpointWeight(static_cast<int>(v), rows[v][0]);
    }
    return true;
  }
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> imp;
  imp->SetName("Importance");
  vtkNew<vtkDoubleArray> color;
  color->SetName("Color");
  color->SetNumberOfComponents(3);
  for (const auto& r : rows)
  {
    pts->InsertNextPoint(r[0], r[1], r[2]);
    imp->InsertNextValue(r[3]);
    if (r.size() == 7)
    {
      color->InsertNextTuple(&r[4]);
    }
  }
  points = vtkSmartPointer<vtkPolyData>::New();
  points->SetPoints(pts);
  points->GetPointData()->AddArray(imp);
  if (rows[0].size() == 7)
  {
    points->GetPointData()->AddArray(color);
  }
  return true;
}

} // namespace

Settings::Settings()
  : PictureSize(PictureSizeSpec.DefaultAs<int>())
  , ToonBands(ToonSpec.DefaultAs<int>())
  , TextureMapping(opt::TextureMapping.DefaultAs<int>())
  , TextureUp(opt::TextureUpAxis.DefaultAs<int>())
  , VTPCompression(static_cast<Compression>(CompressionSpec.DefaultAs<int>()))
{
}

int ParseCommandLine(
  int argc, char* argv[], vtkInformationAmbientOcclusion* filter, Settings& settings)
{
  Context c{ filter, &settings };
  std::vector<Binding> bindings;
  for (const Flag& f : Flags)
  {
    bindings.push_back({ &f, &c });
  }
  for (int first = 1; first < argc;)
  {
    first = ParseFrom(first, argc, argv, bindings, c);
    if (first < 0)
    {
      return c.Status;
    }
  }
  if (settings.Input.empty() || settings.Output.empty())
  {
    PrintUsage(std::cerr);
    return 2;
  }
  return Continue;
}

void PrintUsage(std::ostream& os)
{
  os << "usage: itao INPUT -o OUTPUT [options]\n"
        "Information-theoretic ambient occlusion of a polygonal mesh, or of the outer surface "
        "of\nany data set (the output is then that surface).\n";
  PrintWrapped(os, "  INPUT",
    ".obj .ply .stl .vtp (polygonal data), .vtu .vts .vtr .vti (VTK XML unstructured, "
    "structured, rectilinear grid, image), .vtk (legacy, any data set type)");
  for (const Flag& f : Flags)
  {
    PrintWrapped(os, FlagColumn(f), FlagHelp(f));
  }
  os << "Outputs are written completely or not at all (see Documentation/Reliability.md).\n"
        "Exit status: 0 success, 1 failure (nothing written), 2 wrong command line.\n";
}

void PrintOptionList(std::ostream& os)
{
  for (const OptionSpec* spec : opt::AllOptions)
  {
    PrintOptionLine(os, *spec);
  }
  for (const OptionSpec* spec : OwnOptions)
  {
    PrintOptionLine(os, *spec);
  }
}

} // namespace cli
} // namespace itao
