// vtkInformationAmbientOcclusion keeps the visibility of its last execution
// (issue 21): an execution that changes only what lies downstream of the
// visibility, or a time step with the same points and cells, renders nothing
// and gives every array of a fresh run bit for bit; a change of the geometry
// or of a visibility setting renders again; an abort leaves nothing kept.
#include "ITAOTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

using Filter = vtkInformationAmbientOcclusion;

namespace
{

/// The field-data arrays that say what an execution cost, not what it computed.
const std::set<std::string> CostFields = { "ExecutionSeconds", "VisibilityReused",
  "VisibilityCacheBytes" };

/// Every array of `a` is in `b` with the same bits, and the other way round.
void ExpectSameArrays(vtkFieldData* a, vtkFieldData* b, const std::string& where)
{
  std::set<std::string> namesA, namesB;
  for (int i = 0; i < a->GetNumberOfArrays(); ++i)
  {
    namesA.insert(a->GetAbstractArray(i)->GetName());
  }
  for (int i = 0; i < b->GetNumberOfArrays(); ++i)
  {
    namesB.insert(b->GetAbstractArray(i)->GetName());
  }
  EXPECT_EQ(namesA, namesB) << where;
  for (const std::string& name : namesA)
  {
    if (CostFields.count(name) || !namesB.count(name))
    {
      continue;
    }
    vtkAbstractArray* x = a->GetAbstractArray(name.c_str());
    vtkAbstractArray* y = b->GetAbstractArray(name.c_str());
    ASSERT_EQ(x->GetDataType(), y->GetDataType()) << where << " " << name;
    ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << where << " " << name;
    if (auto* sx = vtkStringArray::SafeDownCast(x))
    {
      auto* sy = vtkStringArray::SafeDownCast(y);
      for (vtkIdType k = 0; k < sx->GetNumberOfValues(); ++k)
      {
        EXPECT_EQ(sx->GetValue(k), sy->GetValue(k)) << where << " " << name;
      }
      continue;
    }
    const std::size_t bytes =
      static_cast<std::size_t>(x->GetNumberOfValues()) * static_cast<std::size_t>(x->GetDataTypeSize());
    EXPECT_EQ(std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0), bytes), 0)
      << where << ": array " << name << " differs";
  }
}

/// Both outputs of two filters: every array, bit for bit (the cost fields aside).
void ExpectSameOutputs(Filter* a, Filter* b, const std::string& what)
{
  for (int port = 0; port < 2; ++port)
  {
    vtkPolyData* x = a->GetOutput(port);
    vtkPolyData* y = b->GetOutput(port);
    ASSERT_EQ(x->GetNumberOfCells(), y->GetNumberOfCells()) << what;
    ASSERT_EQ(x->GetNumberOfPoints(), y->GetNumberOfPoints()) << what;
    const std::string where = what + ", port " + std::to_string(port);
    ExpectSameArrays(x->GetCellData(), y->GetCellData(), where + " cells");
    ExpectSameArrays(x->GetPointData(), y->GetPointData(), where + " points");
    ExpectSameArrays(x->GetFieldData(), y->GetFieldData(), where + " field");
  }
}

double Field(Filter* f, const char* name)
{
  return itaotest::FieldValue(f->GetOutput(0), name);
}

/// The cup with a point array "Height" (for the shading): z + tilt x.
vtkSmartPointer<vtkPolyData> Cup(double tilt = 0.0)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  vtkNew<vtkDoubleArray> height;
  height->SetName("Height");
  for (vtkIdType p = 0; p < cup->GetNumberOfPoints(); ++p)
  {
    const double* x = cup->GetPoint(p);
    height->InsertNextValue(x[2] + tilt * x[0]);
  }
  cup->GetPointData()->AddArray(height);
  return cup;
}

using Change = std::pair<const char*, std::function<void(Filter*)>>;

/// Changes downstream of the visibility: none of them needs a view rendered.
std::vector<Change> DownstreamChanges()
{
  return {
    { "NormalizationClip", [](Filter* f) { f->SetNormalizationClip(5.0); } },
    { "Uniform", [](Filter* f) { f->SetImportanceMode(Filter::UNIFORM); } },
    { "BestViews",
      [](Filter* f) {
        f->SetImportanceMode(Filter::BEST_VIEWS);
        f->SetNumberOfBestViews(3);
      } },
    { "Custom",
      [](Filter* f) {
        f->SetImportanceMode(Filter::CUSTOM);
        f->SetNumberOfViewpointWeights(162);
        for (int v = 0; v < 162; ++v)
        {
          f->SetViewpointWeight(v, 1.0 + v % 3);
        }
      } },
    { "EntropicIndex", [](Filter* f) { f->SetEntropicIndex(2.0); } },
    { "ComputeSaliency", [](Filter* f) { f->SetComputeSaliency(true); } },
    { "ViewUp", [](Filter* f) { f->SetViewUp(0.0, 0.0, 1.0); } },
    { "ColorTexture",
      [](Filter* f) {
        f->SetColorTextureFileName(itaotest::DataFile("palettes/gradient-sky.png").c_str());
        f->SetTextureUpAxis(Filter::PLUS_Y);
      } },
    { "ShadedScalar",
      [](Filter* f) {
        f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Height");
        f->SetShadeColorMap(Filter::VIRIDIS);
      } },
  };
}

class Reuse : public ::testing::TestWithParam<int>
{
protected:
  vtkSmartPointer<Filter> Make()
  {
    auto f = itaotest::MakeFilter(this->GetParam(), 2, 128); // 162 views
    return f;
  }
};

} // namespace

// A change downstream of the visibility: nothing rendered, every array that
// of a fresh run with the same settings, bit for bit.
TEST_P(Reuse, DownstreamChangesGiveTheFreshRunsArrays)
{
  auto cup = Cup();
  auto kept = this->Make();
  kept->SetInputData(cup);
  kept->Update();
  ASSERT_EQ(Field(kept, "VisibilityReused"), 0.0);
  ASSERT_GT(kept->GetVisibilityReuseBytes(), 0.0);
  EXPECT_EQ(Field(kept, "VisibilityCacheBytes"), kept->GetVisibilityReuseBytes());
  for (const Change& change : DownstreamChanges())
  {
    auto tuned = this->Make();
    tuned->SetInputData(cup);
    change.second(tuned);
    // `kept` from its base settings to this change, the way a user tunes
    auto base = this->Make();
    kept->SetNormalizationClip(base->GetNormalizationClip());
    kept->SetImportanceMode(base->GetImportanceMode());
    kept->SetNumberOfBestViews(base->GetNumberOfBestViews());
    kept->SetEntropicIndex(base->GetEntropicIndex());
    kept->SetComputeSaliency(false);
    kept->SetViewUp(base->GetViewUp());
    kept->SetColorTextureFileName("");
    kept->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "None");
    change.second(kept);
    kept->Update();
    EXPECT_EQ(Field(kept, "VisibilityReused"), 1.0) << change.first;
    EXPECT_TRUE(kept->GetVisibilityReused()) << change.first;
    EXPECT_EQ(kept->GetVisibilityTime(), 0.0) << change.first << ": rendered";
    tuned->Update();
    EXPECT_EQ(Field(tuned, "VisibilityReused"), 0.0) << change.first;
    ASSERT_NE(tuned->GetOutput(0)->GetCellData()->GetArray("PMI"), nullptr) << change.first;
    ExpectSameOutputs(kept, tuned, change.first);
  }
}

// A change of a visibility setting renders again (and keeps the new visibility).
TEST_P(Reuse, VisibilitySettingsRenderAgain)
{
  auto f = this->Make();
  f->SetInputData(Cup());
  f->Update();
  const std::vector<Change> changes = {
    { "Resolution", [](Filter* g) { g->SetResolution(96); } },
    { "ViewpointSubdivision", [](Filter* g) { g->SetViewpointSubdivision(1); } },
    { "DistanceFactor", [](Filter* g) { g->SetDistanceFactor(4.0); } },
    { "Projection", [](Filter* g) { g->SetProjection(Filter::ORTHOGRAPHIC); } },
    { "PixelWeighting", [](Filter* g) { g->SetPixelWeighting(Filter::PIXEL_COUNT); } },
    { "AreaEstimator", [](Filter* g) { g->SetAreaEstimator(Filter::PIXELS); } },
    { "CullBackFaces", [](Filter* g) { g->SetCullBackFaces(true); } },
  };
  for (const Change& change : changes)
  {
    change.second(f);
    f->Update();
    EXPECT_EQ(Field(f, "VisibilityReused"), 0.0) << change.first;
    EXPECT_GT(f->GetVisibilityTime(), 0.0) << change.first;
    f->SetNormalizationClip(f->GetNormalizationClip() + 0.5);
    f->Update();
    EXPECT_EQ(Field(f, "VisibilityReused"), 1.0) << change.first << " then a downstream change";
  }
}

// Preview: 162 views at a resolution of at most 128, the fresh run of those settings.
TEST_P(Reuse, PreviewIsTheRunAt162ViewsAndResolution128)
{
  auto cup = Cup();
  auto preview = itaotest::MakeFilter(this->GetParam(), 3, 256);
  preview->SetPreview(true);
  preview->SetInputData(cup);
  preview->Update();
  auto small = this->Make(); // 2, 128
  small->SetInputData(cup);
  small->Update();
  EXPECT_EQ(preview->GetOutput(1)->GetNumberOfPoints(), 162);
  EXPECT_EQ(Field(preview, "Preview"), 1.0);
  const std::vector<double> a = itaotest::CellArray(preview->GetOutput(0), "PMI");
  const std::vector<double> b = itaotest::CellArray(small->GetOutput(0), "PMI");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

// Release on demand, a budget of 0 and a budget below the entry keep nothing.
TEST_P(Reuse, ReleaseAndBudget)
{
  auto f = this->Make();
  f->SetInputData(Cup());
  f->Update();
  const double bytes = f->GetVisibilityReuseBytes();
  ASSERT_GT(bytes, 0.0);
  f->ReleaseVisibility();
  EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0);
  f->SetNormalizationClip(3.0);
  f->Update();
  EXPECT_EQ(Field(f, "VisibilityReused"), 0.0) << "released, yet reused";
  EXPECT_EQ(f->GetVisibilityReuseBytes(), bytes) << "the same run keeps the same bytes";

  f->SetVisibilityReuseMemory(0);
  EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0);
  f->SetNormalizationClip(2.0);
  f->Update();
  EXPECT_EQ(Field(f, "VisibilityReused"), 0.0);
  EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0);
  EXPECT_EQ(Field(f, "VisibilityCacheBytes"), 0.0);

  // A budget of whole MiB just below the entry keeps the visibility without
  // the channel (VisibilityCache), one below that nothing; just above, all.
  const int below = static_cast<int>(bytes / (1 << 20));
  ASSERT_LT(below * double(1 << 20), bytes);
  f->SetVisibilityReuseMemory(below);
  f->Update();
  EXPECT_EQ(Field(f, "VisibilityReused"), 0.0);
  const double visibility = f->GetVisibilityReuseBytes();
  EXPECT_GT(visibility, 0.0) << "the visibility fits without the channel";
  EXPECT_LT(visibility, bytes);
  EXPECT_LE(visibility, below * double(1 << 20)) << "kept past the budget";
  f->SetVisibilityReuseMemory(static_cast<int>(visibility / (1 << 20)));
  EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0) << "kept past the budget";
  f->Modified();
  f->Update();
  EXPECT_EQ(Field(f, "VisibilityReused"), 0.0);
  EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0) << "kept past the budget";
  f->SetVisibilityReuseMemory(below + 1);
  f->Update();
  EXPECT_EQ(f->GetVisibilityReuseBytes(), bytes);
  EXPECT_EQ(Field(f, "VisibilityCacheBytes"), bytes);
}

// An abort (from a progress observer) in a fresh run and in one on kept
// visibility: an empty output, nothing kept, and the next run renders anew.
namespace
{
struct AbortAt
{
  vtkAlgorithm* Filter = nullptr;
  double At = 2.0;
  std::vector<double> Values;
};
void OnProgress(vtkObject*, unsigned long, void* cd, void* data)
{
  auto* a = static_cast<AbortAt*>(cd);
  const double p = *static_cast<double*>(data);
  a->Values.push_back(p);
  if (p >= a->At)
  {
    a->Filter->SetAbortExecute(1);
  }
}
} // namespace

TEST_P(Reuse, AbortLeavesNothingKept)
{
  auto f = this->Make();
  AbortAt abort;
  abort.Filter = f;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(OnProgress);
  cb->SetClientData(&abort);
  f->AddObserver(vtkCommand::ProgressEvent, cb);
  f->SetInputData(Cup());
  for (const bool onKept : { false, true })
  {
    const char* what = onKept ? "abort of a run on kept visibility" : "abort of a fresh run";
    abort.At = 2.0;
    f->SetAbortExecute(0);
    f->Modified();
    f->Update();
    ASSERT_GT(f->GetVisibilityReuseBytes(), 0.0);
    if (!onKept)
    {
      f->ReleaseVisibility();
    }
    abort.At = 0.25;
    abort.Values.clear();
    f->SetNormalizationClip(f->GetNormalizationClip() + 0.5);
    // and a change that the kept channel cannot stand for: the views are read again
    f->SetImportanceMode(f->GetImportanceMode() == Filter::UNIFORM ? Filter::PROJECTED_AREA
                                                                  : Filter::UNIFORM);
    f->Update();
    EXPECT_EQ(f->GetOutput(0)->GetNumberOfCells(), 0) << what;
    EXPECT_EQ(f->GetOutput(0)->GetCellData()->GetNumberOfArrays(), 0) << what;
    EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 0) << what;
    EXPECT_EQ(f->GetVisibilityReuseBytes(), 0.0) << what << ": something kept";
    // stopped within one view's progress of the request (162 views, 2 units each)
    std::size_t asked = 0;
    while (asked < abort.Values.size() && abort.Values[asked] < 0.25)
    {
      ++asked;
    }
    ASSERT_LT(asked, abort.Values.size()) << what;
    EXPECT_LT(abort.Values[asked], 0.25 + 1.0 / 324 + 1e-12) << what;
    for (std::size_t i = asked + 1; i < abort.Values.size(); ++i)
    {
      EXPECT_EQ(abort.Values[i], 1.0) << what << ": work went on, event " << i;
    }
    abort.At = 2.0;
    f->SetAbortExecute(0);
    f->Modified();
    f->Update();
    EXPECT_EQ(Field(f, "VisibilityReused"), 0.0) << what;
    EXPECT_EQ(itaotest::CellArray(f->GetOutput(0), "PMI").size(),
      static_cast<std::size_t>(f->GetOutput(0)->GetNumberOfCells()));
  }
}

// ---- Time steps ----
namespace
{

/// Three time steps of the cup: 0 and 1 with the same points and cells (only
/// the point array "Height" differs), 2 with the points moved (stretched in z).
class CupSteps : public vtkPolyDataAlgorithm
{
public:
  static CupSteps* New();
  vtkTypeMacro(CupSteps, vtkPolyDataAlgorithm);
  int Executions = 0;

protected:
  CupSteps() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const double steps[3] = { 0.0, 1.0, 2.0 }, range[2] = { 0.0, 2.0 };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps, 3);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      : 0.0;
    ++this->Executions;
    auto cup = Cup(t);
    if (t > 1.5)
    {
      vtkPoints* pts = cup->GetPoints();
      for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p)
      {
        double x[3];
        pts->GetPoint(p, x);
        x[2] *= 1.5;
        pts->SetPoint(p, x);
      }
    }
    vtkPolyData::GetData(out, 0)->ShallowCopy(cup);
    vtkPolyData::GetData(out, 0)->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    return 1;
  }
};
vtkStandardNewMacro(CupSteps);

} // namespace

// Step 1 has step 0's points and cells: nothing rendered, the arrays of a
// fresh run of step 1; step 2 moves the points: rendered again.
TEST_P(Reuse, TimeStepsWithTheSameGeometryRenderNothing)
{
  vtkNew<CupSteps> source;
  auto f = this->Make();
  f->SetInputConnection(source->GetOutputPort());
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Height");
  auto at = [&](Filter* g, double t) {
    g->UpdateTimeStep(t);
    return Field(g, "VisibilityReused");
  };
  EXPECT_EQ(at(f, 0.0), 0.0);
  EXPECT_EQ(at(f, 1.0), 1.0) << "only the attributes changed";
  EXPECT_EQ(source->Executions, 2);
  {
    vtkNew<CupSteps> freshSource;
    auto fresh = this->Make();
    fresh->SetInputConnection(freshSource->GetOutputPort());
    fresh->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Height");
    EXPECT_EQ(at(fresh, 1.0), 0.0);
    ExpectSameOutputs(f, fresh, "time step 1");
    // the shading follows the step's attribute: step 0's differs
    f->UpdateTimeStep(0.0);
    ASSERT_NE(f->GetOutput(0)->GetPointData()->GetArray("ShadedScalar"), nullptr);
    EXPECT_EQ(Field(f, "VisibilityReused"), 1.0);
    EXPECT_NE(itaotest::PointArray(f->GetOutput(0), "ShadedScalar"),
      itaotest::PointArray(fresh->GetOutput(0), "ShadedScalar"));
  }
  EXPECT_EQ(at(f, 2.0), 0.0) << "the points moved";
  EXPECT_GT(f->GetVisibilityTime(), 0.0);
  EXPECT_EQ(at(f, 0.0), 0.0) << "one entry: back at step 0 after step 2 renders again";
}

INSTANTIATE_TEST_SUITE_P(Backends, Reuse,
  ::testing::Values(vtkInformationAmbientOcclusion::EMBREE, vtkInformationAmbientOcclusion::OSMESA),
  itaotest::BackendParamName);
