// itao::Compute, the VTK-free entry point: on a surface far from the origin
// and not of unit size it gives, to the bit, what the engine gives on the
// surface normalised by hand; its point values are the area-weighted
// averages of the cells around each point; classic AO runs in the input's
// units; the kept visibility, the cross-check and the colour texture work
// through it; invalid surfaces, missing weights and aborts are reported; the
// backend kinds convert only from their own values.
#include "itaoBackendFactory.h"
#include "itaoClassicAO.h"
#include "itaoCompute.h"
#include "itaoEngine.h"
#include "itaoGPUProbe.h"
#include "itaoSceneNormalization.h"
#include "itaoTypes.h"
#include "itaoVisibility.h"
#include "itaoVisibilityCache.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <numeric>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{

/// Two icospheres of `level` (one cell per triangle) around (1000, -20, 5),
/// 40 units across: the second smaller and beside the first.
itao::Surface Spheres(int level)
{
  itao::Surface s;
  std::vector<double> pts;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(level, pts, tris);
  const double centre[2][3] = { { 988.0, -20.0, 5.0 }, { 1018.0, -16.0, 5.0 } };
  const double radius[2] = { 20.0, 12.0 };
  for (int k = 0; k < 2; ++k)
  {
    const uint32_t first = static_cast<uint32_t>(s.Points.size() / 3);
    for (std::size_t p = 0; p < pts.size(); ++p)
    {
      s.Points.push_back(centre[k][p % 3] + radius[k] * pts[p]);
    }
    for (const uint32_t t : tris)
    {
      s.Triangles.push_back(first + t);
    }
  }
  return s;
}

itao::ComputeOptions EmbreeOptions()
{
  itao::ComputeOptions o;
  o.Backend = itao::BackendKind::Embree;
  o.NumberOfThreads = 1;
  o.Engine.ViewpointSubdivision = 1;
  o.Engine.Resolution = 64;
  return o;
}

template <typename T>
void ExpectSameBits(const std::vector<T>& a, const std::vector<T>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  if (!a.empty())
  {
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what << " differs";
  }
}

} // namespace

TEST(Compute, EqualsTheEngineOnTheSurfaceNormalisedByHand)
{
  const itao::Surface s = Spheres(2);
  itao::ComputeResult r;
  std::string error;
  ASSERT_TRUE(itao::Compute(s, EmbreeOptions(), {}, r, error)) << error;
  ASSERT_TRUE(r.Computed);
  EXPECT_EQ(r.BackendName, "Embree");
  EXPECT_FALSE(r.CrossChecked);
  EXPECT_TRUE(r.ClassicAO.empty());
  EXPECT_TRUE(r.PointPMI.empty());

  double centre[3], radius = 0.0;
  ASSERT_TRUE(itao::BoundingSphere(s.Points, s.Triangles, centre, radius));
  EXPECT_NEAR(centre[0], 999.0, 2.0); // x from about 968 to 1030
  EXPECT_NEAR(radius, 32.0, 2.0);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(r.Centre[k], centre[k]);
  }
  EXPECT_EQ(r.Radius, radius);
  itao::SurfaceInput in;
  in.Triangles.Points = itao::NormalizePoints(s.Points, centre, radius);
  in.Triangles.Triangles = s.Triangles;
  in.NumberOfCells = s.Triangles.size() / 3;
  in.TriangleCell.resize(in.NumberOfCells);
  std::iota(in.TriangleCell.begin(), in.TriangleCell.end(), 0u);
  auto backend = itao::CreateBackend(itao::BackendKind::Embree, 1, error);
  ASSERT_TRUE(backend) << error;
  itao::Result expected;
  itao::EngineServices services;
  services.Primary = backend.get();
  ASSERT_TRUE(itao::RunEngine(in, EmbreeOptions().Engine, services, expected, error)) << error;
  ExpectSameBits(r.Channel.PMI, expected.PMI, "PMI");
  ExpectSameBits(r.Channel.AmbientOcclusion, expected.AmbientOcclusion, "AO");
  ExpectSameBits(r.Channel.VMI, expected.VMI, "VMI");
  EXPECT_EQ(r.Channel.MutualInformation, expected.MutualInformation);
  EXPECT_GT(r.Channel.MutualInformation, 0.0);
  const double up[3] = { 0.0, 1.0, 0.0 }; // ComputeOptions::ViewUp by default
  EXPECT_EQ(r.PictureViewpoint, itao::PictureViewpoint(expected.ViewDirections, expected.VMI, up));
  EXPECT_GE(r.PictureViewpoint, 0);
}

TEST(Compute, PointValuesAreAreaWeightedAveragesOfTheCellsAround)
{
  itao::Surface s = Spheres(2);
  const std::size_t nt = s.Triangles.size() / 3;
  for (std::size_t t = 0; t <= nt; ++t)
  {
    s.CellOffsets.push_back(static_cast<uint32_t>(3 * t));
  }
  s.CellConnectivity = s.Triangles;
  itao::ComputeResult r;
  std::string error;
  ASSERT_TRUE(itao::Compute(s, EmbreeOptions(), {}, r, error)) << error;
  const std::size_t np = s.Points.size() / 3;
  ASSERT_EQ(r.PointPMI.size(), np);
  ASSERT_EQ(r.PointInformationAO.size(), np);
  std::vector<double> sum(np, 0.0), wsum(np, 0.0), aoSum(np, 0.0), aoWsum(np, 0.0);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const uint32_t* ids = &s.Triangles[3 * t];
    double area = 0.0;
    itao::KeepTriangle(&s.Points[3 * ids[0]], &s.Points[3 * ids[1]], &s.Points[3 * ids[2]], area);
    const double pmi = r.Channel.PMI[t];
    if (!std::isfinite(pmi))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      sum[ids[k]] += area * pmi;
      wsum[ids[k]] += area;
      aoSum[ids[k]] += area * r.Channel.AmbientOcclusion[t];
      aoWsum[ids[k]] += area;
    }
  }
  std::size_t finite = 0;
  for (std::size_t p = 0; p < np; ++p)
  {
    if (wsum[p] > 0.0)
    {
      ++finite;
      EXPECT_NEAR(r.PointPMI[p], sum[p] / wsum[p], 1e-12 * (1.0 + std::abs(sum[p] / wsum[p])));
      EXPECT_NEAR(r.PointInformationAO[p], aoSum[p] / aoWsum[p], 1e-6);
    }
    else
    {
      EXPECT_TRUE(std::isnan(r.PointPMI[p]));
      EXPECT_EQ(r.PointInformationAO[p], 0.0f);
    }
  }
  EXPECT_GT(finite, np / 2);
}

TEST(Compute, ClassicAOInTheInputsUnits)
{
  const itao::Surface s = Spheres(1);
  itao::ComputeOptions o = EmbreeOptions();
  o.ClassicAO.Enabled = true;
  o.ClassicAO.Samples = 32;
  o.ClassicAO.MaxDistance = 10.0; // input units
  itao::ComputeResult r;
  std::string error;
  ASSERT_TRUE(itao::Compute(s, o, {}, r, error)) << error;
  ASSERT_EQ(r.ClassicAO.size(), s.Triangles.size() / 3);

  itao::PreparedSurface prepared;
  ASSERT_TRUE(itao::PrepareSurface(s, {}, prepared, error)) << error;
  itao::ClassicAOOptions classic;
  classic.Samples = 32;
  classic.MaxDistance = 10.0 / prepared.Radius;
  classic.NumberOfThreads = 1;
  std::vector<double> expected;
  ASSERT_TRUE(itao::ComputeClassicAO(prepared.Normalized.Triangles, prepared.Normalized.TriangleCell,
    prepared.Normalized.NumberOfCells, classic, expected, error))
    << error;
  ExpectSameBits(r.ClassicAO, expected, "ClassicAO");
  double lo = 1.0;
  for (double a : r.ClassicAO)
  {
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
    lo = std::min(lo, a);
  }
  EXPECT_LT(lo, 1.0) << "the spheres occlude each other";
}

TEST(Compute, NothingToOccludeIsNoError)
{
  itao::ComputeResult r;
  std::string error;
  ASSERT_TRUE(itao::Compute(itao::Surface(), EmbreeOptions(), {}, r, error)) << error;
  EXPECT_FALSE(r.Computed);

  itao::Surface collapsed;
  collapsed.Points = { 1, 2, 3, 1, 2, 3, 1, 2, 3 };
  collapsed.Triangles = { 0, 1, 2 };
  std::vector<std::string> warnings;
  itao::Services services;
  services.Warning = [&warnings](const std::string& w) { warnings.push_back(w); };
  ASSERT_TRUE(itao::Compute(collapsed, EmbreeOptions(), services, r, error)) << error;
  EXPECT_FALSE(r.Computed);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no extent"), std::string::npos) << warnings[0];
}

TEST(Compute, InvalidInputsAreErrors)
{
  itao::ComputeResult r;
  std::string error;
  itao::Surface s = Spheres(0);
  s.Triangles.back() = 1000;
  EXPECT_FALSE(itao::Compute(s, EmbreeOptions(), {}, r, error));
  EXPECT_NE(error.find("point index is out of range"), std::string::npos) << error;

  s = Spheres(0);
  s.TriangleCell.assign(s.Triangles.size() / 3, 0u);
  s.TriangleCell.back() = 7;
  s.NumberOfCells = 5;
  EXPECT_FALSE(itao::Compute(s, EmbreeOptions(), {}, r, error));
  EXPECT_NE(error.find("cell is out of range"), std::string::npos) << error;

  s = Spheres(0);
  s.CellOffsets = { 0, 3 };
  EXPECT_FALSE(itao::Compute(s, EmbreeOptions(), {}, r, error));
  EXPECT_NE(error.find("CellOffsets"), std::string::npos) << error;

  itao::ComputeOptions o = EmbreeOptions();
  o.Engine.Importance = itao::ImportanceMode::Custom;
  EXPECT_FALSE(itao::Compute(Spheres(0), o, {}, r, error));
  EXPECT_NE(error.find("no weights"), std::string::npos) << error;
}

TEST(Compute, AnAbortIsReported)
{
  itao::Services services;
  services.Progress = [](double) { return false; };
  itao::ComputeResult r;
  std::string error;
  EXPECT_FALSE(itao::Compute(Spheres(1), EmbreeOptions(), services, r, error));
  EXPECT_TRUE(r.Aborted);
}

TEST(Compute, CustomWeightsFromPointsGoToTheNearestViewpoint)
{
  std::vector<double> dirs;
  std::vector<uint32_t> tris;
  itao::MakeIcosphere(1, dirs, tris);
  // Two points near viewpoint 3, one near viewpoint 7; positions about a centre.
  const double c[3] = { 10.0, 0.0, 0.0 };
  std::vector<double> points;
  for (int v : { 3, 3, 7 })
  {
    for (int k = 0; k < 3; ++k)
    {
      points.push_back(c[k] + 5.0 * dirs[3 * v + k]);
    }
  }
  std::vector<double> weights;
  std::string error;
  ASSERT_TRUE(itao::CustomWeightsFromPoints(points, { 1.0, 2.0, 0.5 }, c, 1, weights, error))
    << error;
  ASSERT_EQ(weights.size(), dirs.size() / 3);
  EXPECT_EQ(weights[3], 3.0);
  EXPECT_EQ(weights[7], 0.5);
  EXPECT_EQ(std::accumulate(weights.begin(), weights.end(), 0.0), 3.5);
  points[0] = c[0];
  points[1] = c[1];
  points[2] = c[2];
  EXPECT_FALSE(itao::CustomWeightsFromPoints(points, { 1.0, 2.0, 0.5 }, c, 1, weights, error));
  EXPECT_NE(error.find("point 0"), std::string::npos) << error;
}

TEST(BackendFactory, KindsConvertOnlyFromTheirValuesAndNames)
{
  for (int v = 0; v < 5; ++v)
  {
    itao::BackendKind k = itao::BackendKind::Embree;
    ASSERT_TRUE(itao::BackendKindFromInt(v, k));
    EXPECT_EQ(static_cast<int>(k), v);
    itao::BackendKind byName = itao::BackendKind::OSMesa;
    ASSERT_TRUE(itao::BackendKindFromName(itao::BackendKindName(k), byName));
    EXPECT_EQ(byName, k);
  }
  itao::BackendKind k = itao::BackendKind::EGL;
  EXPECT_FALSE(itao::BackendKindFromInt(5, k));
  EXPECT_FALSE(itao::BackendKindFromInt(-1, k));
  EXPECT_FALSE(itao::BackendKindFromName("vulkan", k));
  EXPECT_EQ(k, itao::BackendKind::EGL);
  ASSERT_TRUE(itao::BackendKindFromName("crosscheck", k));
  EXPECT_EQ(k, itao::BackendKind::CrossCheck);
  ASSERT_TRUE(itao::BackendKindFromName("AUTO", k));
  EXPECT_EQ(k, itao::BackendKind::Auto);
  EXPECT_EQ(static_cast<int>(itao::BackendKind::Auto), 4);
  EXPECT_EQ(itao::DefaultBackendKind, itao::BackendKind::Auto);
  std::string error;
  EXPECT_FALSE(itao::CreateBackend(itao::BackendKind::CrossCheck, 1, error));
  EXPECT_FALSE(error.empty());
  itao::Backends backends;
  std::vector<std::string> errors;
  ASSERT_TRUE(itao::CreateBackends(itao::BackendKind::Embree, 1, backends, errors));
  EXPECT_TRUE(errors.empty());
  EXPECT_STREQ(backends.Primary->GetName(), "Embree");
  EXPECT_FALSE(backends.Secondary);
}

TEST(GPUProbe, SoftwareRasterisersAreNoHardwareGPU)
{
  for (const char* software : { "llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe", "Mesa X11 swrast",
         "Software Rasterizer", "lavapipe", "Google SwiftShader",
         "D3D12 (Microsoft Basic Render Driver)", "GDI Generic", "", "  ",
         "zink (llvmpipe (LLVM 15.0.6, 256 bits))", "LLVMPIPE" })
  {
    EXPECT_TRUE(itao::IsSoftwareRenderer(software)) << software;
  }
  for (const char* hardware : { "NVIDIA H100 80GB HBM3/PCIe/SSE2", "NVIDIA GeForce RTX 4090/PCIe/SSE2",
         "AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.6, DRM 3.54)",
         "Mesa Intel(R) UHD Graphics 630 (CFL GT2)", "Apple M2" })
  {
    EXPECT_FALSE(itao::IsSoftwareRenderer(hardware)) << hardware;
  }
}

TEST(GPUProbe, RendererFromAGLBackendDescription)
{
  EXPECT_EQ(itao::RendererFromDescription("EGL (libEGL.so.1, EGL device 0 of 1 [NVIDIA]; "
                                          "GL_RENDERER NVIDIA H100/PCIe/SSE2, GL_VERSION 4.6.0)"),
    "NVIDIA H100/PCIe/SSE2");
  EXPECT_EQ(itao::RendererFromDescription("EGL (x; GL_RENDERER llvmpipe (LLVM 15.0.6, 256 bits))"),
    "llvmpipe (LLVM 15.0.6, 256 bits))");
  EXPECT_EQ(itao::RendererFromDescription("Embree"), "");
}

TEST(GPUProbe, NoLibEGLIsNoHardwareGPU)
{
  const char* before = std::getenv("ITAO_EGL_LIBRARY");
  const std::string saved = before ? before : "";
  setenv("ITAO_EGL_LIBRARY", "/nonexistent/libEGL.so.1", 1);
  const itao::GPUProbeResult r = itao::ProbeEGL();
  if (before)
  {
    setenv("ITAO_EGL_LIBRARY", saved.c_str(), 1);
  }
  else
  {
    unsetenv("ITAO_EGL_LIBRARY");
  }
  EXPECT_FALSE(r.HardwareGPU);
  EXPECT_TRUE(r.Renderer.empty()) << r.Renderer;
  EXPECT_NE(r.Why.find("/nonexistent/libEGL.so.1"), std::string::npos) << r.Why;
}

// On the EGL this machine has: a hardware GPU exactly when GL_RENDERER names
// none of the software rasterisers (Mesa's llvmpipe without a GPU).
TEST(GPUProbe, EGLProbeClassifiesItsRenderer)
{
  const itao::GPUProbeResult r = itao::ProbeEGL();
  std::cout << "EGL probe: GL_RENDERER '" << r.Renderer << "' " << r.Why << "\n";
  if (r.Renderer.empty())
  {
    EXPECT_FALSE(r.HardwareGPU) << "no EGL backend here: " << r.Why;
    return;
  }
  if (itao::IsSoftwareRenderer(r.Renderer))
  {
    EXPECT_FALSE(r.HardwareGPU);
    EXPECT_NE(r.Why.find("software rasteriser"), std::string::npos) << r.Why;
  }
  else
  {
    EXPECT_TRUE(r.HardwareGPU) << r.Why;
  }
}

TEST(GPUProbe, DeviceNodes)
{
  const std::string root = "/tmp/itao-gpu-probe-dev-" + std::to_string(getpid());
  std::system(("rm -rf " + root + " && mkdir -p " + root + "/dri").c_str());
  EXPECT_FALSE(itao::HasGPUDeviceNode(root));
  std::system(("touch " + root + "/nvidiactl " + root + "/dri/by-path").c_str());
  EXPECT_FALSE(itao::HasGPUDeviceNode(root)) << "no GPU without nvidia0.. or a DRM node";
  for (const char* node : { "/dri/renderD128", "/dri/card0", "/nvidia0", "/dxg" })
  {
    std::system(("touch " + root + node).c_str());
    EXPECT_TRUE(itao::HasGPUDeviceNode(root)) << node;
    std::system(("rm -f " + root + node).c_str());
  }
  EXPECT_FALSE(itao::HasGPUDeviceNode(root));
  std::system(("rm -rf " + root).c_str());
}

TEST(BackendFactory, AutoIsEGLOnAHardwareGPUElseEmbree)
{
  const itao::GPUProbeResult& probe = itao::CachedGPUProbe();
  std::cout << "GPU probe: " << (probe.HardwareGPU ? "hardware GPU" : "no hardware GPU")
            << ", GL_RENDERER '" << probe.Renderer << "'" << (probe.Why.empty() ? "" : ": ")
            << probe.Why << "\n";
  EXPECT_EQ(&probe, &itao::CachedGPUProbe()) << "probed once per process";
  EXPECT_EQ(probe.HardwareGPU, !probe.Renderer.empty() && !itao::IsSoftwareRenderer(probe.Renderer) &&
      probe.Why.empty());
  const itao::BackendKind autoKind = itao::ResolveBackendKind(itao::BackendKind::Auto);
  EXPECT_EQ(autoKind, probe.HardwareGPU ? itao::BackendKind::EGL : itao::BackendKind::Embree);
  for (itao::BackendKind k : { itao::BackendKind::OSMesa, itao::BackendKind::Embree,
         itao::BackendKind::CrossCheck, itao::BackendKind::EGL })
  {
    EXPECT_EQ(itao::ResolveBackendKind(k), k) << itao::BackendKindName(k);
  }
  itao::Backends backends;
  std::vector<std::string> errors;
  ASSERT_TRUE(itao::CreateBackends(itao::BackendKind::Auto, 1, backends, errors));
  EXPECT_STREQ(backends.Primary->GetName(), itao::BackendKindName(autoKind));
  EXPECT_FALSE(backends.Secondary);
  std::string error;
  auto one = itao::CreateBackend(itao::BackendKind::Auto, 1, error);
  ASSERT_TRUE(one) << error;
  EXPECT_STREQ(one->GetName(), itao::BackendKindName(autoKind));
}

TEST(Compute, AutoReportsTheBackendThatRan)
{
  const itao::Surface s = Spheres(2);
  itao::ComputeOptions o = EmbreeOptions();
  o.Backend = itao::BackendKind::Auto;
  itao::ComputeResult autoRun, embreeRun;
  std::string error;
  ASSERT_TRUE(itao::Compute(s, o, itao::Services(), autoRun, error)) << error;
  const itao::BackendKind ran = itao::ResolveBackendKind(itao::BackendKind::Auto);
  EXPECT_EQ(autoRun.BackendName, itao::BackendKindName(ran));
  if (ran == itao::BackendKind::Embree)
  {
    // Without a hardware GPU, Auto is Embree bit for bit.
    o.Backend = itao::BackendKind::Embree;
    ASSERT_TRUE(itao::Compute(s, o, itao::Services(), embreeRun, error)) << error;
    EXPECT_EQ(embreeRun.BackendName, "Embree");
    ExpectSameBits(autoRun.Channel.PMI, embreeRun.Channel.PMI, "PMI");
    EXPECT_EQ(autoRun.Channel.MutualInformation, embreeRun.Channel.MutualInformation);
  }
}

TEST(Compute, KeptVisibilityGivesTheSameResultsWithoutRendering)
{
  const itao::Surface s = Spheres(2);
  itao::VisibilityCache cache;
  itao::Services services;
  services.Cache = &cache;
  itao::ComputeOptions o = EmbreeOptions();
  o.ReuseVisibility = true;
  itao::ComputeResult first, second;
  std::string error;
  ASSERT_TRUE(itao::Compute(s, o, services, first, error)) << error;
  EXPECT_FALSE(first.Channel.VisibilityReused);
  EXPECT_GT(cache.GetMemoryBytes(), 0u);
  ASSERT_TRUE(itao::Compute(s, o, services, second, error)) << error;
  EXPECT_TRUE(second.Channel.VisibilityReused);
  ExpectSameBits(second.Channel.PMI, first.Channel.PMI, "PMI");
  ExpectSameBits(second.Channel.VMI, first.Channel.VMI, "VMI");

  o.ReuseVisibility = false; // the cache is released, nothing is reused
  ASSERT_TRUE(itao::Compute(s, o, services, second, error)) << error;
  EXPECT_FALSE(second.Channel.VisibilityReused);
  EXPECT_EQ(cache.GetMemoryBytes(), 0u);
  ExpectSameBits(second.Channel.PMI, first.Channel.PMI, "PMI");
}

TEST(Compute, CrossCheckRunsBothBackends)
{
  itao::ComputeOptions o = EmbreeOptions();
  o.Backend = itao::BackendKind::CrossCheck;
  itao::ComputeResult r;
  std::string error;
  std::vector<std::string> errors;
  itao::Services services;
  services.Error = [&errors](const std::string& e) { errors.push_back(e); };
  ASSERT_TRUE(itao::Compute(Spheres(2), o, services, r, error)) << error;
  EXPECT_TRUE(errors.empty());
  EXPECT_TRUE(r.CrossChecked);
  EXPECT_EQ(r.BackendName, "CrossCheck");
  EXPECT_GT(r.CrossCheck.Pixels, 0u);
  EXPECT_GE(r.CrossCheck.PixelAgreement, 0.99);
  EXPECT_GT(r.CrossCheck.PMICorrelation, 0.99);
}

TEST(Compute, ColourTextureGivesColourAOAndABadFileAnError)
{
  itao::ComputeOptions o = EmbreeOptions();
  o.ColorTexture.FileName = std::string(ITAO_DATA_DIR) + "/spot-texture.png";
  itao::ComputeResult r;
  std::string error;
  std::vector<std::string> errors;
  itao::Services services;
  services.Error = [&errors](const std::string& e) { errors.push_back(e); };
  const itao::Surface s = Spheres(1);
  ASSERT_TRUE(itao::Compute(s, o, services, r, error)) << error;
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(r.Channel.ViewColors.size(), 3 * r.Channel.VMI.size());
  EXPECT_EQ(r.Channel.ColorAmbientOcclusion.size(), 3 * (s.Triangles.size() / 3));

  o.ColorTexture.FileName = "/nonexistent/texture.png";
  ASSERT_TRUE(itao::Compute(s, o, services, r, error)) << error;
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("ColorTextureFileName: ", 0), 0u) << errors[0];
  EXPECT_TRUE(r.Channel.ColorAmbientOcclusion.empty());
  EXPECT_FALSE(r.Channel.PMI.empty());
}
