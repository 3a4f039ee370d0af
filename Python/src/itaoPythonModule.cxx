// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoPythonModule.cxx
 * @brief itao._itao: the nanobind module over the VTK-free core entry point
 *        itao::Compute (itaoCompute.h). The Python package (Python/itao)
 *        checks and converts the user's input and options; this module takes
 *        contiguous arrays and plain values, releases the GIL while the core
 *        runs and returns NumPy arrays and plain values.
 */
#include "itaoCompute.h"
#include "itaoOptionTable.h"
#include "itaoPointValues.h"
#include "itaoSceneNormalization.h"
#include "itaoWeld.h"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;

namespace
{

template <class T, class Shape>
using In = nb::ndarray<const T, Shape, nb::c_contig, nb::device::cpu>;
using Points = In<double, nb::shape<-1, 3>>;
using Triangles = In<uint32_t, nb::shape<-1, 3>>;
using Ids = In<uint32_t, nb::ndim<1>>;
using Values = In<double, nb::ndim<1>>;

/// A NumPy array that owns `v`'s data, `columns` values per row (0: 1-D).
template <class T>
nb::object ToNumPy(std::vector<T>&& v, std::size_t columns = 0)
{
  auto* owned = new std::vector<T>(std::move(v));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  std::size_t shape[2] = { columns ? owned->size() / columns : owned->size(), columns };
  return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), columns ? 2 : 1, shape, owner));
}

template <class T>
T Get(const nb::dict& d, const char* name, T fallback)
{
  return d.contains(name) ? nb::cast<T>(d[name]) : fallback;
}

template <class T>
std::vector<T> Vector(const nb::dict& d, const char* name)
{
  if (!d.contains(name))
  {
    return {};
  }
  auto a = nb::cast<In<T, nb::ndim<1>>>(d[name]);
  return std::vector<T>(a.data(), a.data() + a.size());
}

/// The options dict (the filter's names; choices as their numbers, checked in Python).
itao::ComputeOptions MakeOptions(const nb::dict& d)
{
  namespace o = itao::options;
  itao::ComputeOptions c;
  itao::Options& e = c.Engine;
  e.ViewpointSubdivision = Get(d, o::ViewpointSubdivision.Name, e.ViewpointSubdivision);
  e.DistanceFactor = Get(d, o::DistanceFactor.Name, e.DistanceFactor);
  e.Proj = static_cast<itao::Projection>(Get(d, o::Projection.Name, static_cast<int>(e.Proj)));
  e.Resolution = Get(d, o::Resolution.Name, e.Resolution);
  e.SolidAngleWeighting = Get(d, o::PixelWeighting.Name, e.SolidAngleWeighting ? 0 : 1) == 0;
  e.Estimator =
    static_cast<itao::AreaEstimator>(Get(d, o::AreaEstimator.Name, static_cast<int>(e.Estimator)));
  e.CullBackFaces = Get(d, o::CullBackFaces.Name, e.CullBackFaces);
  e.Importance = static_cast<itao::ImportanceMode>(
    Get(d, o::ImportanceMode.Name, static_cast<int>(e.Importance)));
  e.NumberOfBestViews = Get(d, o::NumberOfBestViews.Name, e.NumberOfBestViews);
  e.ImportanceFloor = Get(d, o::ImportanceFloor.Name, e.ImportanceFloor);
  e.ViewSelectionThreshold = Get(d, o::ViewSelectionThreshold.Name, e.ViewSelectionThreshold);
  e.ComputeSaliency = Get(d, o::ComputeSaliency.Name, e.ComputeSaliency);
  e.NormalizationClip = Get(d, o::NormalizationClip.Name, e.NormalizationClip);
  e.EntropicIndex = Get(d, o::EntropicIndex.Name, e.EntropicIndex);
  e.CacheLimitBytes = static_cast<std::size_t>(Get(d, o::VisibilityCacheSize.Name,
                        o::VisibilityCacheSize.DefaultAs<int>()))
    << 20;
  e.CustomWeights = Vector<double>(d, "ViewpointWeights");
  e.ViewColors = Vector<double>(d, "ViewpointColors");
  itao::BackendKindFromInt(Get(d, o::Backend.Name, o::Backend.DefaultAs<int>()), c.Backend);
  c.NumberOfThreads = Get(d, o::NumberOfThreads.Name, c.NumberOfThreads);
  c.Preview = Get(d, o::Preview.Name, c.Preview);
  c.ClassicAO.Enabled = Get(d, o::ComputeClassicAO.Name, c.ClassicAO.Enabled);
  c.ClassicAO.Samples = Get(d, o::ClassicAOSamples.Name, c.ClassicAO.Samples);
  c.ClassicAO.MaxDistance = Get(d, o::ClassicAOMaxDistance.Name, c.ClassicAO.MaxDistance);
  c.ColorTexture.FileName = Get(d, "ColorTextureFileName", std::string());
  c.ColorTexture.Mapping = static_cast<itao::TextureMapping>(Get(d, o::TextureMapping.Name, 0));
  c.ColorTexture.UpAxis = Get(d, o::TextureUpAxis.Name, c.ColorTexture.UpAxis);
  const double up[3] = { 0.0, 1.0, 0.0 }; // the filter's default (OBJ/PLY, ParaView)
  nb::object given = d.contains("ViewUp") ? nb::object(d["ViewUp"]) : nb::object();
  for (int k = 0; k < 3; ++k)
  {
    c.ViewUp[k] = given.is_valid() ? nb::cast<double>(given[k]) : up[k];
  }
  return c;
}

/// What the core reports while the GIL is released, raised or warned afterwards.
struct Reports
{
  std::mutex Lock;
  std::vector<std::string> Messages;
  nb::object Pending; ///< an exception of the progress callback (set with the GIL held)
  bool Stopped = false; ///< the callback returned False
  void Add(const std::string& m)
  {
    std::lock_guard<std::mutex> guard(this->Lock);
    this->Messages.push_back(m);
  }
};

/// Progress with the GIL taken back: an exception in the callback, or a
/// KeyboardInterrupt, aborts the run and is raised once the core returns.
/// `p` < 0: only polled (classic AO), the callback is not called.
bool Report(Reports& reports, const nb::object& progress, double p)
{
  nb::gil_scoped_acquire gil;
  if (reports.Pending.is_valid())
  {
    return false;
  }
  try
  {
    if (PyErr_CheckSignals() != 0)
    {
      throw nb::python_error();
    }
    if (progress.is_none() || p < 0.0)
    {
      return !reports.Stopped;
    }
    nb::object answer = progress(p);
    reports.Stopped = !(answer.is_none() || nb::cast<bool>(answer));
    return !reports.Stopped;
  }
  catch (nb::python_error& e)
  {
    reports.Pending = nb::borrow(e.value());
    return false;
  }
}

/// Area-weighted point averages of `values` over the surface's cells (itaoPointValues.h).
std::vector<double> PointValues(const itao::PreparedSurface& prepared,
  const std::vector<uint32_t>& weld, const std::vector<double>& values)
{
  const itao::Surface& s = *prepared.Source;
  auto forEachCell = [&s](auto&& f) {
    for (std::size_t c = 0; c + 1 < s.CellOffsets.size(); ++c)
    {
      f(c, std::size_t(s.CellOffsets[c + 1] - s.CellOffsets[c]),
        s.CellConnectivity.data() + s.CellOffsets[c]);
    }
  };
  return itao::CellToPointValues(s.Points.size() / 3, weld, prepared.CellArea, values, forEachCell);
}

/// The per-cell and per-point results (the filter's port 0 arrays).
void CellAndPointResults(itao::ComputeResult& r, const itao::PreparedSurface& prepared, nb::dict& out)
{
  itao::Result& c = r.Channel;
  const std::vector<uint32_t> weld = itao::WeldPoints(prepared.Source->Points);
  if (!c.Saliency.empty())
  {
    out["PointSaliency"] = ToNumPy(PointValues(prepared, weld, c.Saliency));
  }
  if (!r.ClassicAO.empty())
  {
    out["PointClassicAO"] = ToNumPy(PointValues(prepared, weld, r.ClassicAO));
  }
  if (!c.ColorAmbientOcclusion.empty())
  {
    const std::size_t nc = c.PMI.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> rgb;
    for (int k = 0; k < 3; ++k)
    {
      std::vector<double> channel(nc, nan);
      for (std::size_t i = 0; i < nc; ++i)
      {
        if (std::isfinite(c.ColorInformation[3 * i + k]))
        {
          channel[i] = c.ColorAmbientOcclusion[3 * i + k];
        }
      }
      const std::vector<double> pv = PointValues(prepared, weld, channel);
      rgb.resize(3 * pv.size());
      for (std::size_t p = 0; p < pv.size(); ++p)
      {
        rgb[3 * p + k] = std::isfinite(pv[p]) ? pv[p] : 0.0;
      }
    }
    out["PointColorAOFloat"] = ToNumPy(std::move(rgb), 3);
  }
  out["PMI"] = ToNumPy(std::move(c.PMI));
  out["InformationAO"] = ToNumPy(std::move(c.AmbientOcclusion));
  out["VisibleArea"] = ToNumPy(std::move(c.VisibleArea));
  out["GeneralizedPMI"] = ToNumPy(std::move(c.GeneralizedPMI));
  out["Saliency"] = ToNumPy(std::move(c.Saliency));
  out["ClassicAO"] = ToNumPy(std::move(r.ClassicAO));
  out["ColorPMI"] = ToNumPy(std::move(c.ColorInformation), 3);
  out["ColorAOFloat"] = ToNumPy(std::move(c.ColorAmbientOcclusion), 3);
  out["PointPMI"] = ToNumPy(std::move(r.PointPMI));
  out["PointInformationAO"] = ToNumPy(std::move(r.PointInformationAO));
}

/// The viewpoint sphere's arrays (the filter's port 1) and the field values.
void ViewAndFieldResults(itao::ComputeResult& r, nb::dict& out)
{
  itao::Result& c = r.Channel;
  out["ViewDirections"] = ToNumPy(std::move(c.ViewDirections), 3);
  out["ViewTriangles"] = ToNumPy(std::move(c.ViewTriangles), 3);
  out["VMI"] = ToNumPy(std::move(c.VMI));
  out["ViewpointProbability"] = ToNumPy(std::move(c.ViewProbability));
  out["ViewpointEntropy"] = ToNumPy(std::move(c.ViewEntropy));
  out["ProjectedArea"] = ToNumPy(std::move(c.ProjectedArea));
  out["GeneralizedVMI"] = ToNumPy(std::move(c.GeneralizedVMI));
  out["BestViewRank"] = ToNumPy(std::move(c.BestViewRank));
  out["Color"] = ToNumPy(std::move(c.ViewColors), 3);
  out["MutualInformation"] = c.MutualInformation;
  out["GeneralizedMutualInformation"] = c.GeneralizedMutualInformation;
  out["BestViewpoint"] = c.BestViewpoint;
  out["PictureViewpoint"] = r.PictureViewpoint;
  out["SetupSeconds"] = c.SetupSeconds;
  out["VisibilitySeconds"] = c.VisibilitySeconds;
  out["ChannelSeconds"] = c.ChannelSeconds;
  if (r.CrossChecked)
  {
    out["CrossCheckPixelAgreement"] = r.CrossCheck.PixelAgreement;
    out["CrossCheckMaxPMIDifference"] = r.CrossCheck.MaxPMIDifference;
    out["CrossCheckPMICorrelation"] = r.CrossCheck.PMICorrelation;
  }
}

/// The surface of the arrays: zero-area triangles left out (KeepTriangle), as the filter does.
itao::Surface MakeSurface(Points points, Triangles triangles, Ids triangleCell,
  std::size_t cells, Ids cellOffsets, Ids cellConnectivity)
{
  if (triangleCell.size() != triangles.shape(0))
  {
    throw nb::value_error("triangle_cell must hold one cell per triangle.");
  }
  itao::Surface s;
  s.Points.assign(points.data(), points.data() + points.size());
  s.NumberOfCells = cells;
  const std::size_t np = points.shape(0);
  for (std::size_t t = 0; t < triangles.shape(0); ++t)
  {
    const uint32_t* ids = triangles.data() + 3 * t;
    double area = 0.0;
    if (ids[0] < np && ids[1] < np && ids[2] < np &&
      !itao::KeepTriangle(&s.Points[3 * std::size_t(ids[0])], &s.Points[3 * std::size_t(ids[1])],
        &s.Points[3 * std::size_t(ids[2])], area))
    {
      continue; // ids out of range are left for CheckSurface to refuse
    }
    s.Triangles.insert(s.Triangles.end(), ids, ids + 3);
    s.TriangleCell.push_back(triangleCell.data()[t]);
  }
  s.CellOffsets.assign(cellOffsets.data(), cellOffsets.data() + cellOffsets.size());
  s.CellConnectivity.assign(
    cellConnectivity.data(), cellConnectivity.data() + cellConnectivity.size());
  return s;
}

nb::dict Compute(Points points, Triangles triangles, Ids triangleCell, std::size_t cells,
  Ids cellOffsets, Ids cellConnectivity, const nb::dict& options, nb::object progress)
{
  const itao::Surface s =
    MakeSurface(points, triangles, triangleCell, cells, cellOffsets, cellConnectivity);
  const itao::ComputeOptions o = MakeOptions(options);
  Reports reports;
  itao::Services services;
  services.Progress = [&](double p) { return Report(reports, progress, p); };
  services.ShouldAbort = [&] { return !Report(reports, progress, -1.0); };
  services.Warning = [&](const std::string& m) { reports.Add(m); };
  services.Error = [&](const std::string& m) { reports.Add(m); };

  itao::PreparedSurface prepared;
  itao::ComputeResult r;
  bool ok = false;
  std::string error;
  {
    nb::gil_scoped_release nogil;
    ok = itao::PrepareSurface(s, services, prepared, error) &&
      itao::Compute(prepared, o, services, r, error);
  }
  if (reports.Pending.is_valid())
  {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(reports.Pending.ptr())),
      reports.Pending.ptr());
    throw nb::python_error();
  }
  nb::dict out;
  nb::list messages;
  for (const std::string& m : reports.Messages)
  {
    messages.append(m);
  }
  out["Messages"] = messages;
  if (!ok)
  {
    out["Error"] = error;
    out["Aborted"] = r.Aborted;
    return out;
  }
  out["Computed"] = r.Computed;
  out["Backend"] = r.BackendName;
  out["Centre"] = nb::make_tuple(r.Centre[0], r.Centre[1], r.Centre[2]);
  out["Radius"] = r.Radius;
  out["Triangles"] = s.Triangles.size() / 3;
  if (r.Computed)
  {
    CellAndPointResults(r, prepared, out);
    ViewAndFieldResults(r, out);
  }
  return out;
}

/// The option table (itaoOptionTable.h) as a list of dicts, for the Python keywords.
nb::list OptionTable()
{
  static const char* const types[] = { "bool", "int", "float", "enum" };
  nb::list table;
  for (const itao::OptionSpec* spec : itao::options::AllOptions)
  {
    nb::dict d;
    d["name"] = spec->Name;
    d["kind"] = types[static_cast<int>(spec->Type)];
    d["default"] = spec->Default;
    d["minimum"] = spec->Min;
    d["maximum"] = spec->Max;
    nb::list names, keywords;
    for (std::size_t i = 0; i < spec->NumberOfChoices; ++i)
    {
      names.append(spec->Choices[i].Name);
      keywords.append(spec->Choices[i].Keyword);
    }
    d["values"] = nb::tuple(names);
    d["keywords"] = nb::tuple(keywords);
    d["doc"] = spec->Help;
    d["flag"] = spec->Flag ? nb::object(nb::str(spec->Flag)) : nb::none();
    d["filter_property"] = spec->FilterProperty;
    table.append(d);
  }
  return table;
}

} // namespace

NB_MODULE(_itao, m)
{
  m.doc() = "itao._itao: the VTK-free ITAO core (use the itao package, not this module).";
  m.def("compute", &Compute, nb::arg("points"), nb::arg("triangles"), nb::arg("triangle_cell"),
    nb::arg("number_of_cells"), nb::arg("cell_offsets"), nb::arg("cell_connectivity"),
    nb::arg("options"), nb::arg("progress").none(),
    "itao::Compute on a triangulated surface (the GIL released); returns a dict.");
  m.def("option_table", &OptionTable, "The core's option table (itaoOptionTable.h).");
  m.def("icosphere_size", &itao::IcosphereSize, nb::arg("level"),
    "The number of viewpoints of subdivision level `level`.");
}
