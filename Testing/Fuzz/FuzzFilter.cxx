// SPDX-License-Identifier: BSD-3-Clause
// Fuzz driver for vtkInformationAmbientOcclusion.
//
// Every input is a byte string that is decoded into a small random mesh
// (points including NaN, infinities, coincident and huge ones; vertices,
// lines, triangles, quads, polygons and strips with random connectivity,
// sometimes out of range; sometimes split into a multiblock of two blocks)
// and random filter properties. The filter runs and the output is checked
// against the invariants every output must satisfy (see CheckOutput). A
// violation prints the reason and aborts, so that libFuzzer (or the caller)
// records the input.
//
// Two builds of the same file:
// - with clang and -fsanitize=fuzzer (ITAO_ENABLE_LIBFUZZER=ON): a libFuzzer
//   target, LLVMFuzzerTestOneInput;
// - otherwise a standalone program with its own main that feeds
//   pseudo-random byte strings from a seed:
//     itao_fuzz [--seed S] [--runs N] [--seconds T] [--verbose]
//   It prints the number of executions; a failing run prints its seed and
//   index, and `--seed S --skip I --runs 1` replays it.
#include "vtkInformationAmbientOcclusion.h"

#include "itaoTypes.h"
#include "itaoVisibility.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTypeInt64Array.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{

/// Reads the fuzz input; past its end every value is 0.
class Bytes
{
public:
  Bytes(const uint8_t* data, std::size_t size)
    : Data(data)
    , Size(size)
  {
  }
  uint8_t U8() { return this->Pos < this->Size ? this->Data[this->Pos++] : 0; }
  uint16_t U16() { return static_cast<uint16_t>(this->U8() | (this->U8() << 8)); }
  /// Integer in [lo, hi].
  int Range(int lo, int hi) { return lo + static_cast<int>(this->U16() % (hi - lo + 1)); }
  /// Real in [0, 1].
  double Unit() { return this->U16() / 65535.0; }
  bool Chance(int percent) { return this->U8() % 100 < percent; }

private:
  const uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
};

bool Verbose = false;

bool EmbreeAvailable()
{
  static const bool available = [] {
    std::string error;
    return itao::CreateEmbreeBackend(1, error) != nullptr;
  }();
  return available;
}

/// The standalone driver's seed and run, for the replay line of a violation (-1: libFuzzer).
unsigned long long ReplaySeed = 0;
long long ReplayRun = -1;

[[noreturn]] void Violation(const std::string& what)
{
  std::fprintf(stderr, "itao_fuzz: invariant violated: %s\n", what.c_str());
  if (ReplayRun >= 0)
  {
    std::fprintf(stderr, "itao_fuzz: replay with --seed %llu --skip %lld --runs 1\n", ReplaySeed,
      ReplayRun);
  }
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond, what)                                                                     \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      Violation(std::string(what) + "  [" #cond "]");                                              \
    }                                                                                              \
  } while (0)

struct Case
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<vtkSmartPointer<vtkPolyData>> Blocks; ///< non-empty: run as a multiblock
  std::vector<char> Surface;  ///< per cell of Mesh: polygonal with in-range, finite points
  std::vector<char> Valid;    ///< per cell: every point id in range
};

double Coordinate(Bytes& in, double scale, double offset)
{
  const int kind = in.U8() % 64;
  switch (kind)
  {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 1e30;
    case 4:
      return std::numeric_limits<double>::denorm_min();
    default:
      return offset + scale * (2.0 * in.Unit() - 1.0);
  }
}

Case MakeCase(Bytes& in)
{
  Case c;
  const double scales[] = { 1.0, 1e-6, 1e6, 1.0 };
  const double offsets[] = { 0.0, 0.0, 1e7, -3.0 };
  const int s = in.U8() % 4, o = in.U8() % 4;
  const int np = in.Range(0, 48);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int p = 0; p < np; ++p)
  {
    double x[3];
    if (p > 0 && in.Chance(8))
    {
      pts->GetPoint(in.Range(0, p - 1), x); // coincident with an earlier point
    }
    else
    {
      for (double& v : x)
      {
        v = Coordinate(in, scales[s], offsets[o]);
      }
    }
    pts->InsertNextPoint(x);
  }
  vtkNew<vtkCellArray> verts, lines, polys, strips;
  const int ncells = np > 0 ? in.Range(0, 40) : 0;
  std::vector<vtkIdType> ids;
  // Cells are numbered verts, lines, polys, strips by vtkPolyData; keep the
  // flags in the same order.
  std::vector<std::vector<char>> surface(4), valid(4);
  for (int k = 0; k < ncells; ++k)
  {
    const int type = in.U8() % 8;
    int n = 1;
    switch (type)
    {
      case 0: n = 1; break;               // vertex
      case 1: n = in.Range(1, 4); break;  // poly-vertex
      case 2: n = 2; break;               // line
      case 3: n = in.Range(2, 5); break;  // poly-line
      case 4: n = 3; break;               // triangle
      case 5: n = 4; break;               // quad
      case 6: n = in.Range(3, 8); break;  // polygon (maybe concave, self-intersecting)
      default: n = in.Range(3, 8); break; // strip
    }
    ids.assign(n, 0);
    bool inRange = true, finite = true;
    for (auto& id : ids)
    {
      id = in.Chance(2) ? np + in.Range(0, 3) : in.Range(0, np - 1);
      if (id >= np)
      {
        inRange = false;
        continue;
      }
      double x[3];
      pts->GetPoint(id, x);
      finite = finite && std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
    }
    const int group = type <= 1 ? 0 : type <= 3 ? 1 : type <= 6 ? 2 : 3;
    vtkCellArray* ca = group == 0 ? verts.Get() : group == 1 ? lines.Get() : group == 2 ? polys.Get() : strips.Get();
    ca->InsertNextCell(n, ids.data());
    surface[group].push_back(group >= 2 && inRange && finite);
    valid[group].push_back(inRange);
  }
  c.Mesh = vtkSmartPointer<vtkPolyData>::New();
  if (np > 0 || in.Chance(50))
  {
    c.Mesh->SetPoints(pts);
  }
  c.Mesh->SetVerts(verts);
  c.Mesh->SetLines(lines);
  c.Mesh->SetPolys(polys);
  c.Mesh->SetStrips(strips);
  for (int g = 0; g < 4; ++g)
  {
    c.Surface.insert(c.Surface.end(), surface[g].begin(), surface[g].end());
    c.Valid.insert(c.Valid.end(), valid[g].begin(), valid[g].end());
  }
  return c;
}

struct Settings
{
  int Subdivision, Resolution, Projection, Weighting, Importance, BestViews, Backend, Estimator;
  bool Cull;
  double Distance, Floor, Clip, Q;
};

Settings MakeSettings(Bytes& in)
{
  Settings s;
  s.Subdivision = in.Range(0, 1);
  const int resolutions[] = { 16, 17, 31, 64, 100, 128 };
  s.Resolution = resolutions[in.U8() % 6];
  s.Projection = in.Range(0, 1);
  s.Weighting = in.Range(0, 1);
  s.Importance = in.Range(0, 4);
  s.BestViews = in.Range(1, 64);
  s.Backend = EmbreeAvailable() ? in.Range(0, 2) : vtkInformationAmbientOcclusion::OSMESA;
  s.Cull = in.Chance(30);
  const double distances[] = { 1.001, 1.01, 1.5, 3.0, 10.0, 1000.0 };
  s.Distance = distances[in.U8() % 6];
  s.Floor = in.Unit();
  s.Clip = 49.0 * in.Unit() * in.Chance(30);
  s.Q = in.Chance(70) ? 1.0 : 0.1 + 2.9 * in.Unit();
  s.Estimator = in.Chance(25) ? vtkInformationAmbientOcclusion::PIXELS
                              : vtkInformationAmbientOcclusion::ANALYTIC;
  return s;
}

struct ErrorTrap
{
  int Errors = 0;
  std::string First;
};

vtkSmartPointer<vtkInformationAmbientOcclusion> MakeFilter(const Settings& s, ErrorTrap& trap,
  vtkCallbackCommand* cb)
{
  auto f = vtkSmartPointer<vtkInformationAmbientOcclusion>::New();
  f->SetViewpointSubdivision(s.Subdivision);
  f->SetResolution(s.Resolution);
  f->SetProjection(s.Projection);
  f->SetPixelWeighting(s.Weighting);
  f->SetAreaEstimator(s.Estimator);
  f->SetImportanceMode(s.Importance);
  f->SetNumberOfBestViews(s.BestViews);
  f->SetBackend(s.Backend);
  f->SetCullBackFaces(s.Cull);
  f->SetDistanceFactor(s.Distance);
  f->SetImportanceFloor(s.Floor);
  f->SetNormalizationClip(s.Clip);
  f->SetEntropicIndex(s.Q);
  f->SetNumberOfThreads(1);
  cb->SetClientData(&trap);
  f->AddObserver(vtkCommand::ErrorEvent, cb);
  // Warnings are expected (non-finite points, nothing to occlude): swallowed
  // by an observer; the global display must stay on or errors are dropped.
  vtkNew<vtkCallbackCommand> quiet;
  f->AddObserver(vtkCommand::WarningEvent, quiet);
  return f;
}

std::vector<double> Values(vtkDataArray* a)
{
  std::vector<double> v(a ? a->GetNumberOfTuples() : 0);
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    v[i] = a->GetComponent(static_cast<vtkIdType>(i), 0);
  }
  return v;
}

/// Output block b of `f` when `multiblock`, else its one output.
vtkPolyData* OutputBlock(vtkInformationAmbientOcclusion* f, bool multiblock, std::size_t b)
{
  return multiblock ? vtkPolyData::SafeDownCast(
                        vtkMultiBlockDataSet::SafeDownCast(f->GetOutputDataObject(0))
                          ->GetBlock(static_cast<unsigned>(b)))
                    : vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
}

/// The cell array `name` of every output block of `f` and `g` is the same to the bit (NaN = NaN).
void SameCellArrays(vtkInformationAmbientOcclusion* f, vtkInformationAmbientOcclusion* g,
  std::size_t blocks, bool multiblock, const char* name, const std::string& what)
{
  for (std::size_t b = 0; b < blocks; ++b)
  {
    const auto a1 = Values(OutputBlock(f, multiblock, b)->GetCellData()->GetArray(name));
    const auto a2 = Values(OutputBlock(g, multiblock, b)->GetCellData()->GetArray(name));
    FUZZ_CHECK(a1.size() == a2.size(), what + ": " + name + " size differs");
    for (std::size_t k = 0; k < a1.size(); ++k)
    {
      FUZZ_CHECK((std::isnan(a1[k]) && std::isnan(a2[k])) || a1[k] == a2[k],
        what + ": " + name + " differs at cell " + std::to_string(k));
    }
  }
}

/// The invariants of one output block; `surface`/`valid` are its cells' flags.
void CheckBlock(vtkPolyData* in, vtkPolyData* out, const char* surface, bool errored,
  const Settings& s)
{
  FUZZ_CHECK(out, "an output block is missing");
  FUZZ_CHECK(out->GetNumberOfCells() == in->GetNumberOfCells(), "cells not passed through");
  FUZZ_CHECK(out->GetNumberOfPoints() == in->GetNumberOfPoints(), "points not passed through");
  vtkDataArray* pmiA = out->GetCellData()->GetArray("PMI");
  if (errored && !pmiA)
  {
    return; // an error leaves the geometry without AO arrays
  }
  FUZZ_CHECK(pmiA, "no PMI array without an error");
  const vtkIdType nc = in->GetNumberOfCells(), np = in->GetNumberOfPoints();
  const auto pmi = Values(pmiA);
  const auto ao = Values(out->GetCellData()->GetArray("InformationAO"));
  const auto va = Values(out->GetCellData()->GetArray("VisibleArea"));
  const auto ppmi = Values(out->GetPointData()->GetArray("PMI"));
  const auto pao = Values(out->GetPointData()->GetArray("InformationAO"));
  FUZZ_CHECK(pmi.size() == static_cast<std::size_t>(nc), "PMI not sized to the cells");
  FUZZ_CHECK(ao.size() == static_cast<std::size_t>(nc), "InformationAO not sized to the cells");
  FUZZ_CHECK(va.size() == static_cast<std::size_t>(nc), "VisibleArea not sized to the cells");
  FUZZ_CHECK(ppmi.size() == static_cast<std::size_t>(np), "point PMI not sized to the points");
  FUZZ_CHECK(pao.size() == static_cast<std::size_t>(np), "point AO not sized to the points");
  if (s.Q != 1.0)
  {
    FUZZ_CHECK(out->GetCellData()->GetArray("GeneralizedPMI"), "no GeneralizedPMI for q != 1");
  }
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const std::string at = " at cell " + std::to_string(c);
    FUZZ_CHECK(ao[c] >= 0.0 && ao[c] <= 1.0, "cell InformationAO outside [0,1]" + at);
    FUZZ_CHECK(std::isfinite(va[c]) && va[c] >= 0.0, "VisibleArea negative or not finite" + at);
    FUZZ_CHECK(std::isnan(pmi[c]) == (va[c] == 0.0), "PMI NaN is not VisibleArea 0" + at);
    FUZZ_CHECK(std::isnan(pmi[c]) || pmi[c] >= -1e-9, "negative PMI" + at);
    FUZZ_CHECK(!std::isinf(pmi[c]), "infinite PMI" + at);
    if (!surface[c])
    {
      FUZZ_CHECK(va[c] == 0.0, "a vertex, line, invalid or non-finite cell was seen" + at);
      FUZZ_CHECK(ao[c] == 0.0, "a non-surface cell has InformationAO != 0" + at);
    }
  }
  for (vtkIdType p = 0; p < np; ++p)
  {
    FUZZ_CHECK(pao[p] >= 0.0 && pao[p] <= 1.0, "point InformationAO outside [0,1]");
    FUZZ_CHECK(!std::isinf(ppmi[p]), "infinite point PMI");
  }
  vtkDataArray* mi = vtkDataArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("MutualInformation"));
  FUZZ_CHECK(mi && mi->GetNumberOfTuples() == 1, "no MutualInformation field");
  FUZZ_CHECK(std::isfinite(mi->GetComponent(0, 0)) && mi->GetComponent(0, 0) >= -1e-9,
    "MutualInformation negative or not finite");
}

void CheckSphere(vtkPolyData* sphere, bool computed, const Settings& s)
{
  if (!computed)
  {
    return;
  }
  const vtkIdType nv = static_cast<vtkIdType>(itao::IcosphereSize(s.Subdivision));
  FUZZ_CHECK(sphere->GetNumberOfPoints() == nv, "viewpoint sphere has the wrong size");
  for (const char* name : { "VMI", "ViewpointProbability", "ViewpointEntropy", "ProjectedArea" })
  {
    vtkDataArray* a = sphere->GetPointData()->GetArray(name);
    FUZZ_CHECK(a && a->GetNumberOfTuples() == nv, std::string("viewpoint array ") + name);
  }
  const auto pv = Values(sphere->GetPointData()->GetArray("ViewpointProbability"));
  double sum = 0.0;
  for (double p : pv)
  {
    FUZZ_CHECK(std::isfinite(p) && p >= 0.0, "p(v) negative or not finite");
    sum += p;
  }
  FUZZ_CHECK(sum == 0.0 || std::fabs(sum - 1.0) < 1e-9, "p(v) does not sum to 1");
  for (double v : Values(sphere->GetPointData()->GetArray("VMI")))
  {
    FUZZ_CHECK(std::isfinite(v) && v >= -1e-9, "VMI negative or not finite");
  }
}

void vtkErrorToTrap(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* trap = static_cast<ErrorTrap*>(clientData);
  if (trap->Errors++ == 0 && callData)
  {
    trap->First = static_cast<const char*>(callData);
  }
}


/**
 * Hostile case (issue 24): the polygons of `mesh` given as offsets and
 * connectivity with one offset broken (first not 0, decreasing, negative,
 * past the end, last short of the end), as a legacy file with a negative
 * point count gives them. The filter must refuse the input with an error.
 */
void BreakOffsets(vtkPolyData* mesh, Bytes& in)
{
  vtkNew<vtkTypeInt64Array> offsets, conn;
  vtkCellArray* polys = mesh->GetPolys();
  for (vtkIdType i = 0; i <= polys->GetNumberOfCells(); ++i)
    offsets->InsertNextValue(polys->GetNumberOfCells() ? polys->GetOffsetsArray()->GetComponent(i, 0) : 0);
  for (vtkIdType i = 0; i < polys->GetNumberOfConnectivityIds(); ++i)
    conn->InsertNextValue(static_cast<vtkTypeInt64>(polys->GetConnectivityArray()->GetComponent(i, 0)));
  if (offsets->GetNumberOfValues() < 2)
  {
    offsets->InsertNextValue(3);
    for (int k = 0; k < 3; ++k)
      conn->InsertNextValue(0);
  }
  const vtkIdType n = offsets->GetNumberOfValues();
  const vtkIdType k = in.Range(0, static_cast<int>(std::min<vtkIdType>(n - 1, 30000)));
  const vtkTypeInt64 size = conn->GetNumberOfValues();
  // Each value breaks the array wherever it goes: negative, past the end, or
  // (the last choice) a first offset not 0 / an offset below the one before.
  const vtkTypeInt64 bad[] = { -2147483648LL, -1, size + 1, size + 1000000,
    k == 0 ? 1 : offsets->GetValue(k - 1) - 1 };
  offsets->SetValue(k, bad[in.U8() % 5]);
  vtkNew<vtkCellArray> broken;
  broken->SetData(offsets, conn);
  mesh->SetPolys(broken);
}

/// A property setting that the second run of the same input repeats.
using PropertySetter = std::function<void(vtkInformationAmbientOcclusion*)>;

/// Hostile case: one double property set to NaN, an infinity or an extreme
/// value; `what` names it. Returns the setting, for the second run.
PropertySetter HostileProperty(Bytes& in, std::string& what)
{
  const double values[] = { std::numeric_limits<double>::quiet_NaN(),
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 1e308,
    -1e308, std::numeric_limits<double>::denorm_min() };
  const char* const names[] = { "DistanceFactor", "ImportanceFloor", "NormalizationClip",
    "EntropicIndex", "ViewSelectionThreshold", "ClassicAOMaxDistance", "ViewUp" };
  const double v = values[in.U8() % 6];
  const int which = in.U8() % 7;
  what = std::string(names[which]) + "=" + std::to_string(v);
  return [v, which](vtkInformationAmbientOcclusion* f) {
    switch (which)
    {
      case 0: f->SetDistanceFactor(v); break;
      case 1: f->SetImportanceFloor(v); break;
      case 2: f->SetNormalizationClip(v); break;
      case 3: f->SetEntropicIndex(v); break;
      case 4: f->SetViewSelectionThreshold(v); break;
      case 5: f->SetClassicAOMaxDistance(v); f->ComputeClassicAOOn(); break;
      default: f->SetViewUp(v, 0, 1); break;
    }
  };
}

/// Whether every double property of `f` is finite (a setter refused the hostile value).
bool PropertiesFinite(vtkInformationAmbientOcclusion* f)
{
  const double* up = f->GetViewUp();
  for (double v : { f->GetDistanceFactor(), f->GetImportanceFloor(), f->GetNormalizationClip(),
         f->GetEntropicIndex(), f->GetViewSelectionThreshold(), f->GetClassicAOMaxDistance(),
         up[0], up[1], up[2] })
  {
    if (!std::isfinite(v))
      return false;
  }
  return f->GetDistanceFactor() <= 1e6 && f->GetClassicAOMaxDistance() <= 1e6;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  Bytes in(data, size);
  const Settings s = MakeSettings(in);
  Case c = MakeCase(in);
  const bool multiblock = c.Mesh->GetNumberOfCells() > 1 && in.Chance(25);
  const bool repeat = in.Chance(12);

  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(vtkErrorToTrap);
  ErrorTrap trap;
  auto f = MakeFilter(s, trap, cb);

  // Multiblock: the cells split into two blocks over the same points.
  std::vector<vtkSmartPointer<vtkPolyData>> inputs;
  std::vector<std::size_t> firstCell;
  vtkNew<vtkMultiBlockDataSet> mb;
  if (multiblock)
  {
    const vtkIdType nc = c.Mesh->GetNumberOfCells();
    const vtkIdType split = 1 + in.Range(0, static_cast<int>(nc - 2));
    for (int b = 0; b < 2; ++b)
    {
      const vtkIdType lo = b == 0 ? 0 : split, hi = b == 0 ? split : nc;
      auto pd = vtkSmartPointer<vtkPolyData>::New();
      pd->SetPoints(c.Mesh->GetPoints());
      pd->AllocateExact(hi - lo, 8 * (hi - lo));
      vtkNew<vtkIdList> ids;
      for (vtkIdType k = lo; k < hi; ++k)
      {
        c.Mesh->GetCellPoints(k, ids);
        pd->InsertNextCell(c.Mesh->GetCellType(k), ids);
      }
      inputs.push_back(pd);
      firstCell.push_back(static_cast<std::size_t>(lo));
      mb->SetBlock(b, pd);
    }
    f->SetInputData(mb);
  }
  else
  {
    inputs.push_back(c.Mesh);
    firstCell.push_back(0);
    f->SetInputData(c.Mesh);
  }
  // Hostile cases of issue 24 (read after everything above, so that the
  // other cases decode as before): broken offsets, a NaN/Inf property.
  const int hostile = in.U8() % 16;
  if (hostile == 0 && !multiblock)
  {
    BreakOffsets(c.Mesh, in);
    f->Update();
    FUZZ_CHECK(trap.Errors > 0 && trap.First.find("broken offsets") != std::string::npos,
      "broken offsets not refused: " + trap.First);
    return 0;
  }
  PropertySetter hostileSetting;
  if (hostile == 1)
  {
    std::string what;
    hostileSetting = HostileProperty(in, what);
    hostileSetting(f);
    if (Verbose)
    {
      std::fprintf(stderr, "  hostile property %s\n", what.c_str());
    }
    if (!PropertiesFinite(f))
    {
      // Accepted by the setter (the setters' NaN refusal is other work):
      // then at least no crash and the geometry passed through.
      f->Update();
      for (std::size_t b = 0; b < inputs.size(); ++b)
      {
        vtkPolyData* out = OutputBlock(f, multiblock, b);
        FUZZ_CHECK(out && out->GetNumberOfCells() == inputs[b]->GetNumberOfCells(),
          "cells not passed through with " + what);
      }
      return 0;
    }
    trap = ErrorTrap(); // the setter's refusal is an error of its own, before Update
  }
  if (Verbose)
  {
    std::fprintf(stderr, "  %lld points, %lld cells%s, subdiv %d res %d backend %d imp %d q %g d %g\n",
      static_cast<long long>(c.Mesh->GetNumberOfPoints()),
      static_cast<long long>(c.Mesh->GetNumberOfCells()), multiblock ? " (2 blocks)" : "",
      s.Subdivision, s.Resolution, s.Backend, s.Importance, s.Q, s.Distance);
  }
  f->Update();

  // Errors are allowed only where the input asks for what cannot be done.
  const bool errored = trap.Errors > 0;
  // (Custom importance without weights; BestViews/SalientViews when no view
  // sees the mesh - tiny triangles between the pixel centres -, where the
  // other modes give NaN PMI without an error; and features that report
  // themselves as "not available yet".)
  if (errored && s.Importance != vtkInformationAmbientOcclusion::CUSTOM &&
    trap.First.find("no viewpoint sees the mesh") == std::string::npos &&
    trap.First.find("not available yet") == std::string::npos)
  {
    Violation("unexpected error: " + trap.First);
  }
  bool computed = false;
  for (std::size_t b = 0; b < inputs.size(); ++b)
  {
    vtkPolyData* out = OutputBlock(f, multiblock, b);
    // A cell that is not in range in the block's own numbering is still
    // the same cell of the mesh: the flags are the mesh's.
    CheckBlock(inputs[b], out, c.Surface.data() + firstCell[b], errored, s);
    vtkDataArray* va = out->GetCellData()->GetArray("VisibleArea");
    for (vtkIdType k = 0; va && k < va->GetNumberOfTuples(); ++k)
    {
      computed = computed || va->GetComponent(k, 0) > 0.0;
    }
  }
  CheckSphere(f->GetOutput(1), computed, s);

  if (repeat && !errored)
  {
    // The same input gives the same arrays (bitwise) on a second run.
    ErrorTrap trap2;
    auto g = MakeFilter(s, trap2, cb);
    if (hostileSetting)
    {
      hostileSetting(g); // as clamped for the first run
      trap2 = ErrorTrap(); // and its refusal, as there
    }
    g->SetInputData(f->GetInputDataObject(0, 0));
    g->Update();
    cb->SetClientData(&trap);
    FUZZ_CHECK(trap2.Errors == 0, "error on the second run: " + trap2.First);
    SameCellArrays(f, g, inputs.size(), multiblock, "PMI", "second run");
    // A new NormalizationClip on the first filter (a run on its kept
    // channel) gives the AO of a fresh run with it, to the bit.
    const double clip = f->GetNormalizationClip() == 4.0 ? 1.0 : 4.0;
    f->SetNormalizationClip(clip);
    f->Update();
    g->ReleaseVisibility();
    g->SetNormalizationClip(clip);
    g->Update();
    FUZZ_CHECK(trap.Errors == 0 && trap2.Errors == 0, "error after the new clip");
    SameCellArrays(f, g, inputs.size(), multiblock, "InformationAO", "new clip against a fresh run");
  }
  return 0;
}

#ifndef ITAO_LIBFUZZER
int main(int argc, char** argv)
{
  uint64_t seed = 1;
  long long runs = -1, skip = 0;
  double seconds = -1;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? argv[++i] : "0"; };
    if (a == "--seed")
      seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--runs")
      runs = std::atoll(next());
    else if (a == "--skip")
      skip = std::atoll(next());
    else if (a == "--seconds")
      seconds = std::atof(next());
    else if (a == "--verbose")
      Verbose = true;
    else
    {
      std::fprintf(stderr,
        "usage: itao_fuzz [--seed S] [--runs N] [--seconds T] [--skip I] [--verbose]\n");
      return 2;
    }
  }
  if (runs < 0 && seconds < 0)
  {
    runs = 100;
  }
  std::mt19937_64 rng(seed);
  std::vector<uint8_t> buf;
  const auto t0 = std::chrono::steady_clock::now();
  long long done = 0;
  for (long long i = 0;; ++i)
  {
    const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if ((runs >= 0 && done >= runs) || (seconds >= 0 && elapsed >= seconds))
    {
      break;
    }
    buf.resize(16 + rng() % 1024);
    for (auto& b : buf)
    {
      b = static_cast<uint8_t>(rng());
    }
    if (i < skip)
    {
      continue;
    }
    if (Verbose)
    {
      std::fprintf(stderr, "run %lld (seed %llu)\n", i, static_cast<unsigned long long>(seed));
    }
    else
    {
      if (i % 100 == 0)
      {
        std::fprintf(stderr, "\rrun %lld", i);
      }
    }
    ReplaySeed = static_cast<unsigned long long>(seed);
    ReplayRun = i;
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
    ++done;
  }
  std::printf("\nitao_fuzz: %lld executions in %.1f s (seed %llu), no invariant violated\n", done,
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
    static_cast<unsigned long long>(seed));
  return 0;
}
#endif
