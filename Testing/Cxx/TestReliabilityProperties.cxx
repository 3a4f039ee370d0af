// Issue 24, the filter's side: NaN properties are refused (error, value kept),
// out-of-range ones clamped with a warning that says so; std::bad_alloc inside
// the engine is an error, not the end of the application; a mesh that no
// view can see says why.
#include "ITAOTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkPoints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <new>
#include <string>
#include <vector>

namespace
{

/// The texts of the errors and warnings a filter raises.
struct Messages
{
  std::vector<std::string> Errors, Warnings;
  vtkNew<vtkCallbackCommand> Error, Warning;
  explicit Messages(vtkObject* o)
  {
    this->Error->SetClientData(&this->Errors);
    this->Warning->SetClientData(&this->Warnings);
    for (vtkCallbackCommand* c : { this->Error.Get(), this->Warning.Get() })
    {
      c->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
        static_cast<std::vector<std::string>*>(cd)->push_back(static_cast<const char*>(data));
      });
    }
    o->AddObserver(vtkCommand::ErrorEvent, this->Error);
    o->AddObserver(vtkCommand::WarningEvent, this->Warning);
  }
  void Clear()
  {
    this->Errors.clear();
    this->Warnings.clear();
  }
};

struct DoubleProperty
{
  const char* Name;
  std::function<void(vtkInformationAmbientOcclusion*, double)> Set;
  std::function<double(vtkInformationAmbientOcclusion*)> Get;
  double Min, Max;
};

#define ITAO_PROPERTY(name, lo, hi)                                                                \
  DoubleProperty                                                                                   \
  {                                                                                                \
    #name, [](vtkInformationAmbientOcclusion* f, double v) { f->Set##name(v); },                   \
      [](vtkInformationAmbientOcclusion* f) { return f->Get##name(); }, lo, hi                     \
  }

const std::vector<DoubleProperty>& DoubleProperties()
{
  static const std::vector<DoubleProperty> all = { ITAO_PROPERTY(DistanceFactor, 1.001, 1000.0),
    ITAO_PROPERTY(ImportanceFloor, 0.0, 1.0), ITAO_PROPERTY(ViewSelectionThreshold, 0.0, 1.0),
    ITAO_PROPERTY(NormalizationClip, 0.0, 49.0), ITAO_PROPERTY(EntropicIndex, 0.1, 3.0),
    ITAO_PROPERTY(ClassicAOMaxDistance, 0.0, 1e30) };
  return all;
}

} // namespace

TEST(ReliabilityProperties, NaNIsRefusedAndTheValueKept)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const DoubleProperty& p : DoubleProperties())
  {
    vtkNew<vtkInformationAmbientOcclusion> f;
    Messages m(f);
    const double before = p.Get(f);
    const vtkMTimeType t = f->GetMTime();
    p.Set(f, nan);
    EXPECT_EQ(p.Get(f), before) << p.Name;
    EXPECT_EQ(f->GetMTime(), t) << p.Name;
    ASSERT_EQ(m.Errors.size(), 1u) << p.Name;
    EXPECT_NE(m.Errors[0].find(std::string(p.Name) + " must be a number in"), std::string::npos)
      << m.Errors[0];
    EXPECT_NE(m.Errors[0].find("got NaN"), std::string::npos) << m.Errors[0];
    EXPECT_TRUE(m.Warnings.empty()) << p.Name;
  }
}

TEST(ReliabilityProperties, OutOfRangeIsClampedWithAWarning)
{
  for (const DoubleProperty& p : DoubleProperties())
  {
    vtkNew<vtkInformationAmbientOcclusion> f;
    Messages m(f);
    p.Set(f, p.Max * 2 + 1);
    EXPECT_EQ(p.Get(f), p.Max) << p.Name;
    p.Set(f, -std::numeric_limits<double>::infinity());
    EXPECT_EQ(p.Get(f), p.Min) << p.Name;
    ASSERT_EQ(m.Warnings.size(), 2u) << p.Name;
    EXPECT_NE(m.Warnings[1].find(std::string(p.Name) + " -inf is outside"), std::string::npos)
      << m.Warnings[1];
    EXPECT_NE(m.Warnings[1].find("clamped to"), std::string::npos) << m.Warnings[1];
    m.Clear();
    const double inside = 0.5 * (p.Min + std::min(p.Max, 2.0));
    p.Set(f, inside);
    EXPECT_EQ(p.Get(f), inside) << p.Name;
    EXPECT_TRUE(m.Warnings.empty() && m.Errors.empty()) << p.Name;
  }
  // Integer properties too; their ranges are the getters' (what itao checks).
  vtkNew<vtkInformationAmbientOcclusion> f;
  Messages m(f);
  f->SetResolution(99999);
  EXPECT_EQ(f->GetResolution(), 4096);
  EXPECT_EQ(f->GetResolutionMaxValue(), 4096);
  EXPECT_EQ(f->GetResolutionMinValue(), 16);
  ASSERT_EQ(m.Warnings.size(), 1u);
  EXPECT_NE(m.Warnings[0].find("Resolution 99999 is outside 16..4096: clamped to 4096"),
    std::string::npos)
    << m.Warnings[0];
  EXPECT_EQ(f->GetDistanceFactorMinValue(), 1.001);
  EXPECT_EQ(f->GetDistanceFactorMaxValue(), 1000.0);
}

// A std::bad_alloc thrown inside the engine (here by a progress observer,
// which the engine calls after each view) is one error; Update returns, and
// the geometry passes through without AO arrays. The next run works.
TEST(ReliabilityProperties, BadAllocInTheEngineIsAnError)
{
  for (const int backend :
    { vtkInformationAmbientOcclusion::OSMESA, vtkInformationAmbientOcclusion::EMBREE })
  {
    auto f = itaotest::MakeFilter(backend, 1, 32);
    f->SetInputData(itaotest::Icosphere(2));
    Messages m(f);
    vtkNew<vtkCallbackCommand> thrower;
    thrower->SetCallback([](vtkObject*, unsigned long, void*, void* data) {
      if (*static_cast<double*>(data) > 0.0 && *static_cast<double*>(data) < 1.0)
        throw std::bad_alloc();
    });
    const unsigned long tag = f->AddObserver(vtkCommand::ProgressEvent, thrower);
    f->Update();
    ASSERT_EQ(m.Errors.size(), 1u) << backend;
    EXPECT_NE(m.Errors[0].find("ran out of memory"), std::string::npos) << m.Errors[0];
    EXPECT_EQ(f->GetOutput()->GetCellData()->GetArray("PMI"), nullptr);
    EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), 320);

    f->RemoveObserver(tag);
    m.Clear();
    f->Modified();
    f->Update();
    EXPECT_TRUE(m.Errors.empty());
    EXPECT_NE(f->GetOutput()->GetCellData()->GetArray("PMI"), nullptr);
  }
}

// Collinear points (every polygon of zero area) and 1e200 coordinates (whose
// areas overflow; also reported as non-finite): the last warning says why
// nothing was computed.
TEST(ReliabilityProperties, NothingToSeeSaysWhy)
{
  for (const double scale : { 1.0, 1e200 })
  {
    vtkNew<vtkPolyData> pd;
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> polys;
    if (scale == 1.0)
    {
      pts->InsertNextPoint(0, 0, 0);
      pts->InsertNextPoint(1, 0, 0);
      pts->InsertNextPoint(2, 0, 0);
    }
    else
    {
      pts->InsertNextPoint(scale, 0, 0);
      pts->InsertNextPoint(0, scale, 0);
      pts->InsertNextPoint(0, 0, scale);
    }
    const vtkIdType tri[3] = { 0, 1, 2 };
    polys->InsertNextCell(3, tri);
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::OSMESA, 0, 16);
    f->SetInputData(pd);
    Messages m(f);
    f->Update();
    EXPECT_TRUE(m.Errors.empty());
    ASSERT_FALSE(m.Warnings.empty()) << scale;
    EXPECT_NE(m.Warnings.back().find("Every polygon has zero area"), std::string::npos)
      << m.Warnings.back();

    EXPECT_TRUE(std::isnan(itaotest::CellArray(f->GetOutput(), "PMI").at(0)));
  }
}
