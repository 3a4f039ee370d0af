// vtkInformationAmbientOcclusion with Backend = EGL. Under Mesa's software
// EGL the backend renders the same id images as OSMesa (TestEGLBackend), so
// the filter's output must be the same numbers, bit for bit.
#include "ITAOTestUtilities.h"
#include "itaoGPUProbe.h"

#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkFieldData.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

using itaotest::CellArray;
using itaotest::FieldValue;
using itaotest::PointArray;

namespace
{
/// Mesa's software EGL on any machine (surfaceless platform, no GPU driver).
struct SoftwareEGL
{
  SoftwareEGL()
  {
    setenv("ITAO_EGL_PLATFORM", "surfaceless", 1);
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
  }
  ~SoftwareEGL()
  {
    unsetenv("ITAO_EGL_PLATFORM");
    unsetenv("LIBGL_ALWAYS_SOFTWARE");
  }
};

vtkSmartPointer<vtkPolyData> RunFilter(int backend, vtkPolyData* input, bool cull, int projection)
{
  vtkNew<vtkInformationAmbientOcclusion> f;
  f->SetBackend(backend);
  f->SetViewpointSubdivision(1);
  f->SetResolution(128);
  f->SetCullBackFaces(cull);
  f->SetProjection(projection);
  f->SetInputData(input);
  f->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(f->GetOutput(0));
  return out;
}

std::string BackendField(vtkPolyData* pd)
{
  auto* names = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("Backend"));
  return names && names->GetNumberOfValues() > 0 ? names->GetValue(0) : "";
}
} // namespace

TEST(FilterEGL, SamePMIAsOSMesa)
{
  SoftwareEGL software;
  auto cup = itaotest::ReadOBJ("cup.obj");
  ASSERT_EQ(cup->GetNumberOfCells(), 6144);
  for (bool cull : { false, true })
  {
    for (int projection : { vtkInformationAmbientOcclusion::PERSPECTIVE,
           vtkInformationAmbientOcclusion::ORTHOGRAPHIC })
    {
      auto reference = RunFilter(vtkInformationAmbientOcclusion::OSMESA, cup, cull, projection);
      auto egl = RunFilter(vtkInformationAmbientOcclusion::EGL, cup, cull, projection);
      EXPECT_EQ(BackendField(egl), "EGL");
      const auto pmiRef = CellArray(reference, "PMI");
      const auto pmiEGL = CellArray(egl, "PMI");
      ASSERT_EQ(pmiRef.size(), 6144u);
      ASSERT_EQ(pmiEGL.size(), pmiRef.size()) << "EGL computed nothing";
      long differ = 0;
      for (std::size_t c = 0; c < pmiRef.size(); ++c)
      {
        differ += pmiRef[c] != pmiEGL[c] ? 1 : 0;
      }
      EXPECT_EQ(differ, 0) << "cull " << cull << " projection " << projection;
      EXPECT_EQ(CellArray(egl, "InformationAO"), CellArray(reference, "InformationAO"));
      EXPECT_EQ(PointArray(egl, "InformationAO"), PointArray(reference, "InformationAO"));
      const double mi = FieldValue(egl, "MutualInformation");
      EXPECT_EQ(mi, FieldValue(reference, "MutualInformation"));
      EXPECT_GT(mi, 0.1); // a real channel: the cup hides its inside from most views
      std::printf("cull %d projection %d: I(V,O) %.9f bits with both backends, %ld cells differ\n",
        cull, projection, mi, differ);
    }
  }
}

TEST(FilterEGL, BackendPropertyAndNames)
{
  vtkNew<vtkInformationAmbientOcclusion> f;
  EXPECT_EQ(f->GetBackend(), vtkInformationAmbientOcclusion::AUTO);
  EXPECT_EQ(f->GetBackend(), 4);
  EXPECT_STREQ(vtkInformationAmbientOcclusion::GetBackendName(f->GetBackend()), "Auto");
  f->SetBackendToEGL();
  EXPECT_EQ(f->GetBackend(), 3);
  EXPECT_STREQ(vtkInformationAmbientOcclusion::GetBackendName(f->GetBackend()), "EGL");
  f->SetBackend(99); // clamped to the last backend
  EXPECT_EQ(f->GetBackend(), vtkInformationAmbientOcclusion::AUTO);
  f->SetBackend(-4);
  EXPECT_EQ(f->GetBackend(), vtkInformationAmbientOcclusion::OSMESA);
  f->SetBackendToAuto();
  EXPECT_EQ(f->GetBackend(), vtkInformationAmbientOcclusion::AUTO);
}

// Auto (the default) runs EGL on a hardware GPU, Embree otherwise, and the
// field data names the backend that ran; an explicit OSMesa stays OSMesa.
TEST(FilterAuto, FieldDataNamesTheBackendThatRan)
{
  auto cup = itaotest::ReadOBJ("cup.obj");
  const itao::GPUProbeResult& probe = itao::CachedGPUProbe();
  std::printf("GPU probe: %s, GL_RENDERER '%s' %s\n",
    probe.HardwareGPU ? "hardware GPU" : "no hardware GPU", probe.Renderer.c_str(),
    probe.Why.c_str());
  const bool software = probe.Renderer.empty() || itao::IsSoftwareRenderer(probe.Renderer);
  const std::string expected = probe.HardwareGPU ? "EGL" : "Embree";
  if (software)
  {
    EXPECT_EQ(expected, "Embree") << "no hardware GPU here: Auto must be Embree";
  }
  vtkNew<vtkInformationAmbientOcclusion> defaults;
  ASSERT_EQ(defaults->GetBackend(), vtkInformationAmbientOcclusion::AUTO);
  auto autoRun = RunFilter(vtkInformationAmbientOcclusion::AUTO, cup, false,
    vtkInformationAmbientOcclusion::PERSPECTIVE);
  EXPECT_EQ(BackendField(autoRun), expected);
  ASSERT_EQ(CellArray(autoRun, "PMI").size(), 6144u) << "Auto computed nothing";
  EXPECT_GT(FieldValue(autoRun, "MutualInformation"), 0.1);
  const int explicitKind = probe.HardwareGPU ? vtkInformationAmbientOcclusion::EGL
                                             : vtkInformationAmbientOcclusion::EMBREE;
  auto explicitRun =
    RunFilter(explicitKind, cup, false, vtkInformationAmbientOcclusion::PERSPECTIVE);
  EXPECT_EQ(BackendField(explicitRun), expected);
  EXPECT_EQ(CellArray(autoRun, "PMI"), CellArray(explicitRun, "PMI")) << "Auto is " << expected;
  EXPECT_EQ(FieldValue(autoRun, "MutualInformation"), FieldValue(explicitRun, "MutualInformation"));
  auto osmesa = RunFilter(vtkInformationAmbientOcclusion::OSMESA, cup, false,
    vtkInformationAmbientOcclusion::PERSPECTIVE);
  EXPECT_EQ(BackendField(osmesa), "OSMesa");
  ASSERT_EQ(CellArray(osmesa, "PMI").size(), 6144u);
}

TEST(FilterEGL, MissingLibraryGivesErrorAndGeometry)
{
  setenv("ITAO_EGL_LIBRARY", "/nonexistent/libEGL.so.1", 1);
  auto cup = itaotest::ReadOBJ("cup.obj");
  vtkNew<vtkInformationAmbientOcclusion> f;
  f->SetBackendToEGL();
  f->SetViewpointSubdivision(0);
  f->SetResolution(64);
  f->SetInputData(cup);
  std::string message;
  vtkNew<vtkCallbackCommand> onError;
  onError->SetClientData(&message);
  onError->SetCallback([](vtkObject*, unsigned long, void* clientData, void* callData) {
    *static_cast<std::string*>(clientData) += static_cast<const char*>(callData);
  });
  f->AddObserver(vtkCommand::ErrorEvent, onError);
  f->Update();
  unsetenv("ITAO_EGL_LIBRARY");
  EXPECT_NE(message.find("EGL backend unavailable"), std::string::npos) << message;
  EXPECT_NE(message.find("libegl1"), std::string::npos) << message;
  vtkPolyData* out = f->GetOutput(0);
  EXPECT_EQ(out->GetNumberOfCells(), cup->GetNumberOfCells()); // geometry passes through
  EXPECT_EQ(out->GetCellData()->GetArray("PMI"), nullptr);     // nothing silently wrong
}
