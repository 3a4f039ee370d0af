// SPDX-License-Identifier: BSD-3-Clause
// itao_benchmark: time the filter against the bare cost of visibility.
//
//   itao_benchmark MESH [--backend osmesa|embree|egl|auto] [--subdivision S] [--resolution R]
//                       [--threads N] [--refine K] [--decimate N]
//                       [--mode filter|bare|bare-depth|stages|stages-live|accuracy|reuse]
//                       [--estimator analytic|pixels] [--reference-resolution R2]
//                       [--reference-estimator analytic|pixels]
//
// One measurement per process (so that the peak resident memory is its own):
// --mode filter runs vtkInformationAmbientOcclusion and prints its split
// (setup, visibility, channel, output) and seconds per viewpoint; --mode bare
// runs only the visibility loop of the same backend and cameras (one Render per
// viewpoint into the same target, no histogram; bare-depth: with the depth
// image too, for backends that return one). Both print the wall time of the
// measured span (total=) and the CPU time of all the process's threads over the
// same span (cpu=, user + system: it leaves out the time a shared machine's
// other guests take from the cores, which the wall time counts).
// run_benchmarks.sh runs both and prints filter / bare. --mode stages times the
// analytic estimator's per-view work on one thread, stage by stage (the block
// marking, the histogram, the channel's sums, the copy into a cache, and the
// second pass's view measures), on the views rendered beforehand: the minimum
// over five rounds of each stage's sum over the views; stages-live renders each
// view again just before its stages, as the filter does. --mode accuracy prints
// the RMS difference of InformationAO between the resolution and a reference
// run (by default 4x the resolution with the same estimator). --refine K splits
// every triangle into 4, K times (vtkLinearSubdivisionFilter); --decimate N
// reduces to about N triangles.
#include "vtkInformationAmbientOcclusion.h"

#include "itaoAreaEstimator.h"
#include "itaoBackendFactory.h"
#include "itaoChannel.h"
#include "itaoEngine.h"
#include "itaoTypes.h"
#include "itaoVisibility.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkIdList.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkQuadricDecimation.h"
#include "vtkSmartPointer.h"
#include "vtkTriangleFilter.h"
#include "vtkXMLPolyDataReader.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <utility>
#include <numeric>
#include <string>
#include <sys/resource.h>
#include <vector>

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// CPU seconds (user + system) of the whole process so far, every thread.
double CpuSeconds()
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec +
    1e-6 * ru.ru_stime.tv_usec;
}

double PeakRSSMiB()
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0; // kB on Linux
}

vtkSmartPointer<vtkPolyData> Load(const std::string& file)
{
  vtkSmartPointer<vtkAlgorithm> reader;
  const std::string ext = file.size() > 4 ? file.substr(file.size() - 4) : "";
  if (ext == ".ply")
  {
    auto r = vtkSmartPointer<vtkPLYReader>::New();
    r->SetFileName(file.c_str());
    reader = r;
  }
  else if (ext == ".vtp")
  {
    auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    r->SetFileName(file.c_str());
    reader = r;
  }
  else
  {
    auto r = vtkSmartPointer<vtkOBJReader>::New();
    r->SetFileName(file.c_str());
    reader = r;
  }
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(reader->GetOutputPort());
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  vtkSmartPointer<vtkPolyData> pd = tri->GetOutput();
  return pd;
}

/*
 * --mode stages: the analytic estimator's per-view work of the filter's
 * default path, on this thread, each stage timed on its own. The views are
 * rendered first (with depth, as the filter does), and every round runs both
 * passes over all of them. `live` (--mode stages-live): each view is rendered
 * again just before its stages in every round (not timed), so that they run
 * as in the filter, right after the tracing has filled the caches and run
 * AVX-512 code on both cores.
 */
int Stages(const itao::Scene& scene, itao::VisibilityBackend& be, const std::vector<double>& dirs,
  int views, int resolution, bool live)
{
  const std::size_t nt = scene.GetNumberOfTriangles();
  const std::size_t pixels = static_cast<std::size_t>(resolution) * resolution;
  auto camera = [&](int v) {
    return itao::MakeCamera(&dirs[3 * v], 3.0, itao::Projection::Perspective, resolution);
  };
  // The depth images of backends that have them (the estimator computes the
  // others' from the triangles' planes).
  const bool withDepth = be.ProvidesDepth();
  // (live: one image, rendered again for every view)
  const std::size_t stored = live ? 1 : static_cast<std::size_t>(views);
  std::vector<uint32_t> images(pixels * stored);
  std::vector<float> depths(withDepth ? pixels * stored : 0);
  auto slot = [&](int v) { return live ? std::size_t(0) : static_cast<std::size_t>(v); };
  auto depthOf = [&](int v) { return withDepth ? &depths[pixels * slot(v)] : nullptr; };
  auto imageOf = [&](int v) { return &images[pixels * slot(v)]; };
  std::string error;
  auto render = [&](int v) {
    if (!be.RenderWithDepth(camera(v), imageOf(v), depthOf(v), error))
    {
      std::fprintf(stderr, "itao_benchmark: %s\n", error.c_str());
      return false;
    }
    return true;
  };
  for (int v = 0; v < views && !live; ++v)
  {
    if (!render(v))
    {
      return 1;
    }
  }
  std::vector<uint32_t> identity(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    identity[t] = static_cast<uint32_t>(t);
  }
  itao::AnalyticAreaEstimator estimator;
  estimator.Initialize(scene, identity, nt, camera(0), true, false);
  const std::size_t words = estimator.GetNumberOfVisibilityWords();
  std::vector<uint64_t> bits(words * views);
  std::vector<double> scratch(nt, 0.0);
  std::vector<uint8_t> blocks;
  std::vector<uint32_t> samplePixels; // as in the filter: the marking's pixels go to Build
  itao::ViewHistogram h;
  itao::InformationChannel channel;
  // the cache: every view's areas and cells, one after the other
  std::vector<double> areas;
  std::vector<uint32_t> cells;
  std::vector<std::size_t> offset(views + 1, 0);
  std::vector<double> totals(views, 0.0);
  const char* names[] = { "mark", "build", "add_view", "cache_copy", "finish_cells",
    "view_measures" };
  constexpr int Stages = 6;
  double best[Stages];
  std::fill(best, best + Stages, 1e300);
  double checksum = 0.0;
  for (int round = 0; round < 5; ++round)
  {
    double sum[Stages] = { 0, 0, 0, 0, 0, 0 };
    channel.Initialize(nt, views);
    for (int v = 0; v < views; ++v)
    {
      const itao::Camera cam = camera(v);
      if (live && !render(v))
      {
        return 1;
      }
      double t = Now();
      estimator.MarkBlocks(cam, be.GetBlockSize() > 0 ? be.GetBlockSize() : 4, blocks, &samplePixels);
      double u = Now();
      sum[0] += u - t;
      estimator.Build(cam, imageOf(v), depthOf(v), scratch, h, &bits[words * v],
        samplePixels.empty() ? nullptr : samplePixels.data());
      t = Now();
      sum[1] += t - u;
      channel.AddView(v, h.Total, h);
      u = Now();
      sum[2] += u - t;
      if (round == 0)
      {
        areas.insert(areas.end(), h.Areas.begin(), h.Areas.end());
        cells.insert(cells.end(), h.Cells.begin(), h.Cells.end());
        offset[v + 1] = areas.size();
        totals[v] = h.Total;
      }
      else
      {
        std::copy(h.Areas.begin(), h.Areas.end(), areas.begin() + offset[v]);
        std::copy(h.Cells.begin(), h.Cells.end(), cells.begin() + offset[v]);
      }
      sum[3] += Now() - u;
    }
    double t = Now();
    channel.FinishCells();
    double u = Now();
    sum[4] += u - t;
    for (int v = 0; v < views; ++v)
    {
      checksum += channel
                    .ComputeViewMeasures(v, &cells[offset[v]], &areas[offset[v]],
                      offset[v + 1] - offset[v], totals[v])
                    .VMI;
    }
    sum[5] += Now() - u;
    for (int k = 0; k < Stages; ++k)
    {
      best[k] = std::min(best[k], sum[k]);
    }
  }
  // The share of the blocks of 64 samples that Build computes (the others
  // face away from the eye in views of a closed mesh, or lie behind nearer
  // surfaces of the view's image).
  double liveBlocks = 0.0;
  for (int v = 0; v < views; ++v)
  {
    liveBlocks += static_cast<double>(estimator.CountLiveBlocks(camera(v), imageOf(v), depthOf(v)));
  }
  liveBlocks /= static_cast<double>(views) * std::max<std::size_t>(1, estimator.GetNumberOfSampleBlocks());
  double all = 0.0;
  std::printf("%s cells=%zu views=%d res=%d samples=%zu entries=%zu live_blocks=%.3f",
    live ? "stages-live" : "stages", nt, views, resolution,
    estimator.GetNumberOfSamples(), areas.size(), liveBlocks);
  for (int k = 0; k < Stages; ++k)
  {
    std::printf(" %s=%.4f", names[k], best[k]);
    all += best[k];
  }
  std::printf(" sum=%.4f I(V,O)=%.6f (checksum %.6g)\n", all, channel.GetMutualInformation(),
    checksum);
  return 0;
}
}

/**
 * --mode reuse: one full run of the filter, then one re-execution per change
 * downstream of the visibility, each from the default settings and undone
 * afterwards (NormalizationClip 3, ImportanceMode Uniform, ViewUp +Z, the
 * colour texture MESH's directory/palettes/gradient-sky.png when there is
 * one, ComputeSaliency, and EntropicIndex 2, whose generalised measures cost
 * more maths); none renders. Prints each one's wall time and its ratio to the
 * full run's, measured in this process.
 */
int Reuse(vtkSmartPointer<vtkInformationAmbientOcclusion> f, const std::string& mesh,
  const std::string& backend, long long cells, int views)
{
  using Filter = vtkInformationAmbientOcclusion;
  double t = Now();
  f->Update();
  const double full = Now() - t;
  std::printf("reuse %s cells=%lld views=%d full=%.3f kept_mib=%.1f\n", backend.c_str(), cells,
    views, full, f->GetVisibilityReuseBytes() / 1048576.0);
  const std::string dir = mesh.find('/') == std::string::npos ? "." : mesh.substr(0, mesh.rfind('/'));
  const std::string texture = dir + "/palettes/gradient-sky.png";
  struct Change
  {
    const char* Name;
    std::function<void()> Do, Undo;
  };
  const Change changes[] = {
    { "NormalizationClip", [&]() { f->SetNormalizationClip(3.0); },
      [&]() { f->SetNormalizationClip(1.0); } },
    { "Uniform", [&]() { f->SetImportanceMode(Filter::UNIFORM); },
      [&]() { f->SetImportanceMode(Filter::PROJECTED_AREA); } },
    { "ViewUp", [&]() { f->SetViewUp(0.0, 0.0, 1.0); }, [&]() { f->SetViewUp(0.0, 1.0, 0.0); } },
    { "ColorTexture", [&]() { f->SetColorTextureFileName(texture.c_str()); },
      [&]() { f->SetColorTextureFileName(""); } },
    { "ComputeSaliency", [&]() { f->SetComputeSaliency(true); },
      [&]() { f->SetComputeSaliency(false); } },
    { "EntropicIndex2", [&]() { f->SetEntropicIndex(2.0); }, [&]() { f->SetEntropicIndex(1.0); } },
  };
  double worst = 0.0;
  for (const Change& change : changes)
  {
    change.Do();
    t = Now();
    f->Update();
    const double again = Now() - t;
    if (std::string(change.Name) != "EntropicIndex2")
    {
      worst = std::max(worst, again / full);
    }
    std::printf("  %s: %.3f s (engine %.3f s), reused=%d, ratio=%.4f\n", change.Name, again,
      f->GetChannelTime(), f->GetVisibilityReused() ? 1 : 0, again / full);
    change.Undo();
    f->Update(); // untimed: the next change is one from a run at the defaults
  }
  std::printf("reuse worst ratio at entropic index 1=%.4f (target <= 0.10)\n", worst);
  return 0;
}

/// The filter's Backend value of a single backend kind.
int FilterBackend(itao::BackendKind kind)
{
  switch (kind)
  {
    case itao::BackendKind::OSMesa:
      return vtkInformationAmbientOcclusion::OSMESA;
    case itao::BackendKind::EGL:
      return vtkInformationAmbientOcclusion::EGL;
    case itao::BackendKind::CrossCheck:
      return vtkInformationAmbientOcclusion::CROSS_CHECK;
    case itao::BackendKind::Auto:
      return vtkInformationAmbientOcclusion::AUTO;
    case itao::BackendKind::Embree:
      break;
  }
  return vtkInformationAmbientOcclusion::EMBREE;
}

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: itao_benchmark MESH [--backend osmesa|embree|egl|auto] [--subdivision S] "
                         "[--resolution R] [--threads N] [--refine K] [--decimate N] "
                         "[--mode filter|bare|bare-depth|stages|stages-live|accuracy|reuse] [--estimator analytic|pixels] "
                         "[--reference-resolution R2] [--reference-estimator analytic|pixels] "
                         "[--cache-mib MB]\n");
    return 2;
  }
  std::string mesh = argv[1], backend = "embree", mode = "filter";
  std::string estimator = "analytic", referenceEstimator;
  int subdivision = 3, resolution = 256, threads = 0, refine = 0, decimate = 0;
  int referenceResolution = 0;
  int cacheMiB = -1; // the filter's default VisibilityCacheSize
  for (int i = 2; i + 1 < argc; i += 2)
  {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--backend")
      backend = v;
    else if (a == "--mode")
      mode = v;
    else if (a == "--estimator")
      estimator = v;
    else if (a == "--reference-estimator")
      referenceEstimator = v;
    else if (a == "--reference-resolution")
      referenceResolution = std::atoi(v.c_str());
    else if (a == "--subdivision")
      subdivision = std::atoi(v.c_str());
    else if (a == "--resolution")
      resolution = std::atoi(v.c_str());
    else if (a == "--threads")
      threads = std::atoi(v.c_str());
    else if (a == "--refine")
      refine = std::atoi(v.c_str());
    else if (a == "--decimate")
      decimate = std::atoi(v.c_str());
    else if (a == "--cache-mib")
      cacheMiB = std::atoi(v.c_str());
  }
  itao::BackendKind backendKind = itao::BackendKind::Embree;
  if (!itao::BackendKindFromName(backend, backendKind) ||
    backendKind == itao::BackendKind::CrossCheck)
  {
    std::fprintf(stderr, "itao_benchmark: unknown backend %s (osmesa, embree, egl or auto)\n",
      backend.c_str());
    return 2;
  }
  // auto: the backend it resolves to here (egl on a hardware GPU, else embree), by that name.
  backendKind = itao::ResolveBackendKind(backendKind);
  backend = itao::BackendKindName(backendKind);
  std::transform(backend.begin(), backend.end(), backend.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });

  vtkSmartPointer<vtkPolyData> pd = Load(mesh);
  if (decimate > 0 && decimate < pd->GetNumberOfCells())
  {
    vtkNew<vtkQuadricDecimation> d;
    d->SetInputData(pd);
    d->SetTargetReduction(1.0 - static_cast<double>(decimate) / pd->GetNumberOfCells());
    d->Update();
    pd = d->GetOutput();
  }
  if (refine > 0)
  {
    vtkNew<vtkLinearSubdivisionFilter> s;
    s->SetInputData(pd);
    s->SetNumberOfSubdivisions(refine);
    s->Update();
    pd = s->GetOutput();
  }
  const long long cells = pd->GetNumberOfCells();
  const int views = static_cast<int>(itao::IcosphereSize(subdivision));
  const double rssLoaded = PeakRSSMiB();

  // The filter on the mesh with the command line's settings.
  auto makeFilter = [&](int res, const std::string& est) {
    auto f = vtkSmartPointer<vtkInformationAmbientOcclusion>::New();
    f->SetInputData(pd);
    f->SetViewpointSubdivision(subdivision);
    f->SetResolution(res);
    f->SetAreaEstimator(est == "pixels" ? vtkInformationAmbientOcclusion::PIXELS
                                        : vtkInformationAmbientOcclusion::ANALYTIC);
    f->SetNumberOfThreads(threads);
    if (cacheMiB >= 0)
    {
      f->SetVisibilityCacheSize(cacheMiB);
    }
    f->SetBackend(FilterBackend(backendKind));
    return f;
  };

  if (mode == "bare" || mode == "bare-depth" || mode == "stages" || mode == "stages-live")
  {
    // The same normalised scene and cameras as the filter, no histogram.
    const double t0 = Now(), c0 = CpuSeconds();
    itao::Scene scene;
    double b[6];
    pd->GetBounds(b);
    const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    double r2 = 0.0, x[3];
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      pd->GetPoint(p, x);
      r2 = std::max(r2, (x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
          (x[2] - c[2]) * (x[2] - c[2]));
    }
    const double r = std::sqrt(r2);
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      pd->GetPoint(p, x);
      for (int k = 0; k < 3; ++k)
      {
        scene.Points.push_back(static_cast<float>((x[k] - c[k]) / r));
      }
    }
    vtkNew<vtkIdList> ids;
    for (vtkIdType cell = 0; cell < pd->GetNumberOfCells(); ++cell)
    {
      pd->GetCellPoints(cell, ids);
      for (int k = 0; k < 3; ++k)
      {
        scene.Triangles.push_back(static_cast<uint32_t>(ids->GetId(k)));
      }
    }
    if (mode == "stages" || mode == "stages-live")
    {
      // The per-view work as the filter does it: on the triangles in the
      // engine's spatial order (RunEngine's ReorderSpatially).
      itao::SurfaceInput given, reordered;
      given.Triangles = scene;
      given.NumberOfCells = scene.GetNumberOfTriangles();
      given.TriangleCell.resize(given.NumberOfCells);
      std::iota(given.TriangleCell.begin(), given.TriangleCell.end(), 0u);
      std::vector<uint32_t> oldCell;
      if (itao::ReorderSpatially(given, reordered, oldCell))
      {
        scene = reordered.Triangles;
      }
    }
    std::string error;
    std::unique_ptr<itao::VisibilityBackend> be = itao::CreateBackend(backendKind, threads, error);
    if (!be || !be->SetScene(scene, false, error))
    {
      std::fprintf(stderr, "itao_benchmark: %s\n", error.c_str());
      return 1;
    }
    std::fprintf(stderr, "itao_benchmark: %s\n", be->GetDescription().c_str());
    const double t1 = Now();
    std::vector<double> dirs;
    std::vector<uint32_t> tris;
    itao::MakeIcosphere(subdivision, dirs, tris);
    std::vector<uint32_t> image(static_cast<std::size_t>(resolution) * resolution);
    // bare-depth: also the depth image that the analytic estimator reads
    // (backends with ProvidesDepth; the others compute it in the estimator).
    const bool depth = mode == "bare-depth" && be->ProvidesDepth();
    if (mode == "stages" || mode == "stages-live")
    {
      return Stages(scene, *be, dirs, views, resolution, mode == "stages-live");
    }
    std::vector<float> depths(depth ? image.size() : 0);
    for (int v = 0; v < views; ++v)
    {
      const itao::Camera cam =
        itao::MakeCamera(&dirs[3 * v], 3.0, itao::Projection::Perspective, resolution);
      if (!be->RenderWithDepth(cam, image.data(), depth ? depths.data() : nullptr, error))
      {
        std::fprintf(stderr, "itao_benchmark: %s\n", error.c_str());
        return 1;
      }
    }
    const double t2 = Now(), c2 = CpuSeconds();
    std::printf("%s %s cells=%lld views=%d res=%d threads=%d setup=%.3f visibility=%.3f "
                "total=%.3f cpu=%.3f per_view_ms=%.3f peak_rss_mib=%.0f\n",
      mode.c_str(), backend.c_str(), cells, views, resolution, threads, t1 - t0, t2 - t1, t2 - t0,
      c2 - c0, 1000.0 * (t2 - t1) / views, PeakRSSMiB());
    return 0;
  }

  if (mode == "accuracy")
  {
    // InformationAO at the given resolution against 4x that resolution.
    auto run = [&](int res, const std::string& est) {
      auto a = makeFilter(res, est);
      const double t = Now();
      a->Update();
      auto values = [](vtkDataArray* x) {
        std::vector<double> v(static_cast<std::size_t>(x->GetNumberOfTuples()));
        for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
          v[static_cast<std::size_t>(i)] = x->GetComponent(i, 0);
        return v;
      };
      std::fprintf(stderr, "  resolution %d (%s): %.2f s\n", res, est.c_str(), Now() - t);
      struct Arrays
      {
        std::vector<double> cellAO, pointAO, pmi;
      };
      vtkPolyData* out = a->GetOutput();
      return Arrays{ values(out->GetCellData()->GetArray("InformationAO")),
        values(out->GetPointData()->GetArray("InformationAO")),
        values(out->GetCellData()->GetArray("PMI")) };
    };
    if (referenceResolution <= 0)
      referenceResolution = 4 * resolution;
    if (referenceEstimator.empty())
      referenceEstimator = estimator;
    const auto lo = run(resolution, estimator);
    const auto hi = run(referenceResolution, referenceEstimator);
    auto rms = [](const std::vector<double>& a, const std::vector<double>& b) {
      double s2 = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i)
        s2 += (a[i] - b[i]) * (a[i] - b[i]);
      return std::sqrt(s2 / a.size());
    };
    // PMI over the cells both runs saw: RMS difference (bits) and Pearson's r.
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, d2 = 0;
    std::size_t both = 0;
    for (std::size_t i = 0; i < lo.pmi.size(); ++i)
    {
      const double x = lo.pmi[i], y = hi.pmi[i];
      if (std::isfinite(x) && std::isfinite(y))
      {
        sa += x;
        sb += y;
        saa += x * x;
        sbb += y * y;
        sab += x * y;
        d2 += (x - y) * (x - y);
        ++both;
      }
    }
    const double nb = static_cast<double>(both);
    const double r = (sab - sa * sb / nb) / std::sqrt((saa - sa * sa / nb) * (sbb - sb * sb / nb));
    std::printf("accuracy %s cells=%lld views=%d res=%d (%s) vs res=%d (%s): InformationAO RMS "
                "cell=%.4f point=%.4f; PMI RMS=%.4f bits r=%.5f\n",
      backend.c_str(), cells, views, resolution, estimator.c_str(), referenceResolution,
      referenceEstimator.c_str(), rms(lo.cellAO, hi.cellAO), rms(lo.pointAO, hi.pointAO),
      std::sqrt(d2 / nb), r);
    return 0;
  }

  if (mode == "reuse")
  {
    return Reuse(makeFilter(resolution, estimator), mesh, backend, cells, views);
  }

  auto f = makeFilter(resolution, estimator);
  const double t0 = Now(), c0 = CpuSeconds();
  f->Update();
  const double total = Now() - t0, cpu = CpuSeconds() - c0;
  const double output = f->GetExecuteTime() - f->GetSetupTime() - f->GetVisibilityTime() -
    f->GetChannelTime();
  std::printf("filter %s cells=%lld views=%d res=%d threads=%d setup=%.3f visibility=%.3f "
              "channel=%.3f output=%.3f total=%.3f cpu=%.3f per_view_ms=%.3f peak_rss_mib=%.0f "
              "mesh_rss_mib=%.0f\n",
    backend.c_str(), cells, views, resolution, threads, f->GetSetupTime(), f->GetVisibilityTime(),
    f->GetChannelTime(), output, total, cpu, 1000.0 * total / views, PeakRSSMiB(), rssLoaded);
  return 0;
}
