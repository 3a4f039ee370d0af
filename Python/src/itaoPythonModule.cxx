// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoPythonModule.cxx
 * @brief itao._itao: the nanobind module over the VTK-free core. The Python
 *        package (Python/itao) checks and converts the user's input and the
 *        options; this module takes contiguous arrays and plain values,
 *        releases the GIL while the core runs and returns NumPy arrays.
 */
#include "itaoPythonCompute.h"
#include "itaoWeld.h"

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace nb = nanobind;

namespace
{

using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Triangles = nb::ndarray<const uint32_t, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using Ids = nb::ndarray<const uint32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Indices = nb::ndarray<const int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Values = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// A NumPy array that owns `v`'s data, `columns` values per row (0: 1-D).
template <class T>
nb::object ToNumPy(std::vector<T>&& v, std::size_t columns = 0)
{
  auto* owned = new std::vector<T>(std::move(v));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  if (columns == 0)
  {
    std::size_t shape[1] = { owned->size() };
    return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), 1, shape, owner));
  }
  std::size_t shape[2] = { owned->size() / columns, columns };
  return nb::cast(nb::ndarray<nb::numpy, T>(owned->data(), 2, shape, owner));
}

template <class T>
T Get(const nb::dict& options, const char* name, T fallback)
{
  return options.contains(name) ? nb::cast<T>(options[name]) : fallback;
}

/// The options dict (the filter's names; enums as the filter numbers them).
itao::python::PythonOptions MakeOptions(const nb::dict& d)
{
  itao::python::PythonOptions o;
  itao::Options& e = o.Engine;
  e.ViewpointSubdivision = Get(d, "ViewpointSubdivision", e.ViewpointSubdivision);
  e.DistanceFactor = Get(d, "DistanceFactor", e.DistanceFactor);
  e.Proj = Get(d, "Projection", 0) == 1 ? itao::Projection::Orthographic
                                        : itao::Projection::Perspective;
  e.Resolution = Get(d, "Resolution", e.Resolution);
  e.SolidAngleWeighting = Get(d, "PixelWeighting", 0) == 0;
  e.Estimator = Get(d, "AreaEstimator", 1) == 0 ? itao::AreaEstimator::Pixels
                                                : itao::AreaEstimator::Analytic;
  e.CullBackFaces = Get(d, "CullBackFaces", e.CullBackFaces);
  switch (Get(d, "ImportanceMode", 0))
  {
    case 1: e.Importance = itao::ImportanceMode::Uniform; break;
    case 2: e.Importance = itao::ImportanceMode::BestViews; break;
    case 3: e.Importance = itao::ImportanceMode::SalientViews; break;
    case 4: e.Importance = itao::ImportanceMode::Custom; break;
    default: e.Importance = itao::ImportanceMode::ProjectedArea; break;
  }
  e.NumberOfBestViews = Get(d, "NumberOfBestViews", e.NumberOfBestViews);
  e.ImportanceFloor = Get(d, "ImportanceFloor", e.ImportanceFloor);
  e.ViewSelectionThreshold = Get(d, "ViewSelectionThreshold", e.ViewSelectionThreshold);
  e.ComputeSaliency = Get(d, "ComputeSaliency", e.ComputeSaliency);
  e.NormalizationClip = Get(d, "NormalizationClip", e.NormalizationClip);
  e.EntropicIndex = Get(d, "EntropicIndex", e.EntropicIndex);
  e.CacheLimitBytes = static_cast<std::size_t>(Get(d, "VisibilityCacheSize", 512)) << 20;
  if (d.contains("ViewpointWeights"))
  {
    Values w = nb::cast<Values>(d["ViewpointWeights"]);
    e.CustomWeights.assign(w.data(), w.data() + w.size());
  }
  if (d.contains("ViewpointColors"))
  {
    Values c = nb::cast<Values>(d["ViewpointColors"]);
    e.ViewColors.assign(c.data(), c.data() + c.size());
  }
  o.Backend = Get(d, "Backend", o.Backend);
  o.NumberOfThreads = Get(d, "NumberOfThreads", o.NumberOfThreads);
  o.Preview = Get(d, "Preview", o.Preview);
  o.ComputeClassicAO = Get(d, "ComputeClassicAO", o.ComputeClassicAO);
  o.ClassicAOSamples = Get(d, "ClassicAOSamples", o.ClassicAOSamples);
  o.ClassicAOMaxDistance = Get(d, "ClassicAOMaxDistance", o.ClassicAOMaxDistance);
  o.ColorTextureFileName = Get(d, "ColorTextureFileName", std::string());
  o.TextureMapping = Get(d, "TextureMapping", o.TextureMapping);
  o.TextureUpAxis = Get(d, "TextureUpAxis", o.TextureUpAxis);
  if (d.contains("ViewUp"))
  {
    nb::sequence up = nb::cast<nb::sequence>(d["ViewUp"]);
    for (int k = 0; k < 3; ++k)
    {
      o.ViewUp[k] = nb::cast<double>(up[k]);
    }
  }
  return o;
}

/// The results as a dict of NumPy arrays and plain values.
nb::dict MakeResult(itao::python::PythonResult&& r)
{
  itao::Result& c = r.Channel;
  nb::dict out;
  out["PMI"] = ToNumPy(std::move(c.PMI));
  out["InformationAO"] = ToNumPy(std::move(c.AmbientOcclusion));
  out["VisibleArea"] = ToNumPy(std::move(c.VisibleArea));
  out["GeneralizedPMI"] = ToNumPy(std::move(c.GeneralizedPMI));
  out["CellProbability"] = ToNumPy(std::move(c.CellProbability));
  out["Saliency"] = ToNumPy(std::move(c.Saliency));
  out["ClassicAO"] = ToNumPy(std::move(r.ClassicAO));
  out["ColorPMI"] = ToNumPy(std::move(c.ColorInformation), 3);
  out["ColorAOFloat"] = ToNumPy(std::move(c.ColorAmbientOcclusion), 3);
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
  out["Backend"] = r.BackendName;
  out["Centre"] = nb::make_tuple(r.Centre[0], r.Centre[1], r.Centre[2]);
  out["Radius"] = r.Radius;
  out["ClassicAOError"] = r.ClassicAOError;
  out["ColorError"] = r.ColorError;
  out["SetupSeconds"] = c.SetupSeconds;
  out["VisibilitySeconds"] = c.VisibilitySeconds;
  out["ChannelSeconds"] = c.ChannelSeconds;
  if (r.CrossChecked)
  {
    out["CrossCheckPixelAgreement"] = r.Stats.PixelAgreement;
    out["CrossCheckMaxPMIDifference"] = r.Stats.MaxPMIDifference;
    out["CrossCheckPMICorrelation"] = r.Stats.PMICorrelation;
  }
  return out;
}

nb::dict Compute(Points points, Triangles triangles, Ids triangleCell, std::size_t cells,
  const nb::dict& options, nb::object progress)
{
  if (triangleCell.size() != triangles.shape(0))
  {
    throw nb::value_error("triangle_cell must hold one cell per triangle.");
  }
  itao::python::PythonSurface s;
  s.Points = points.data();
  s.NumberOfPoints = points.shape(0);
  s.Triangles = triangles.data();
  s.NumberOfTriangles = triangles.shape(0);
  s.TriangleCell = triangleCell.data();
  s.NumberOfCells = cells;
  const itao::python::PythonOptions o = MakeOptions(options);

  // The callback runs with the GIL taken back; an exception in it, or a
  // KeyboardInterrupt, aborts the run and is raised once the core returns.
  nb::object pending;
  itao::ProgressCallback report = [&](double p) -> bool {
    nb::gil_scoped_acquire gil;
    if (pending.is_valid())
    {
      return false;
    }
    try
    {
      if (PyErr_CheckSignals() != 0)
      {
        throw nb::python_error();
      }
      if (progress.is_none())
      {
        return true;
      }
      nb::object answer = progress(p);
      return answer.is_none() || nb::cast<bool>(answer);
    }
    catch (nb::python_error& e)
    {
      pending = nb::steal(e.value().release());
      return false;
    }
  };

  itao::python::PythonResult r;
  bool aborted = false, ok = false;
  std::string error;
  {
    nb::gil_scoped_release nogil;
    try
    {
      ok = itao::python::Compute(s, o, report, r, aborted, error);
    }
    catch (const std::bad_alloc&)
    {
      error = "Out of memory in the visibility and information computation.";
    }
  }
  if (pending.is_valid())
  {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(pending.ptr())), pending.ptr());
    throw nb::python_error();
  }
  if (!ok)
  {
    nb::object module = nb::module_::import_("itao._errors");
    nb::object kind = module.attr(aborted ? "Aborted" : "ComputeError");
    PyErr_SetString(kind.ptr(), error.c_str());
    throw nb::python_error();
  }
  return MakeResult(std::move(r));
}

nb::object Weld(Points points)
{
  std::vector<double> xyz(points.data(), points.data() + points.size());
  return ToNumPy(itao::WeldPoints(xyz));
}

/**
 * Point values: the area-weighted average of the cells with a finite value
 * that use the point or a point welded to it (`weld`); NaN where none.
 * `offsets`/`connectivity` are a VTK-style cell array of the surface cells
 * (`cells[i]` the cell number of its i-th entry).
 */
nb::object CellToPoint(std::size_t numberOfPoints, Indices offsets, Indices connectivity,
  Indices cells, Values cellArea, Values cellValues, Ids weld)
{
  const std::size_t n = cells.size();
  if (offsets.size() != n + 1 || weld.size() != numberOfPoints ||
    cellArea.size() != cellValues.size())
  {
    throw nb::value_error("cell_to_point: inconsistent array sizes.");
  }
  std::vector<double> sum(numberOfPoints, 0.0), wsum(numberOfPoints, 0.0);
  std::vector<double> out(numberOfPoints, std::numeric_limits<double>::quiet_NaN());
  const uint32_t* w = weld.data();
  {
    nb::gil_scoped_release nogil;
    for (std::size_t i = 0; i < n; ++i)
    {
      const int64_t cell = cells.data()[i];
      const double v = cellValues.data()[cell];
      const double a = cellArea.data()[cell];
      if (!std::isfinite(v) || !(a > 0.0))
      {
        continue;
      }
      for (int64_t k = offsets.data()[i]; k < offsets.data()[i + 1]; ++k)
      {
        const uint32_t p = w[connectivity.data()[k]];
        sum[p] += a * v;
        wsum[p] += a;
      }
    }
    for (std::size_t p = 0; p < numberOfPoints; ++p)
    {
      if (wsum[w[p]] > 0.0)
      {
        out[p] = sum[w[p]] / wsum[w[p]];
      }
    }
  }
  return ToNumPy(std::move(out));
}

} // namespace

NB_MODULE(_itao, m)
{
  m.doc() = "itao._itao: the VTK-free ITAO core (use the itao package, not this module).";
  m.def("compute", &Compute, nb::arg("points"), nb::arg("triangles"), nb::arg("triangle_cell"),
    nb::arg("number_of_cells"), nb::arg("options"), nb::arg("progress").none(),
    "Runs the filter's computation on a triangulated surface; returns a dict.");
  m.def("weld_points", &Weld, nb::arg("points"),
    "The representative of every point among the points at the same position.");
  m.def("cell_to_point", &CellToPoint, nb::arg("number_of_points"), nb::arg("offsets"),
    nb::arg("connectivity"), nb::arg("cells"), nb::arg("cell_area"), nb::arg("cell_values"),
    nb::arg("weld"), "Area-weighted point averages of cell values.");
  m.def("icosphere_size", &itao::IcosphereSize, nb::arg("level"),
    "The number of viewpoints of subdivision level `level`.");
}
