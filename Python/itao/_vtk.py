"""The front-end for the PyPI ``vtk`` package: vtkDataSet in, vtkPolyData out.

As the filter: polydata is used as it is, any other data set is replaced by
its outer surface (vtkGeometryFilter with merging, as ParaView's geometry
filter), and the output is that surface with the filter's arrays added.
"""

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkDataSet, vtkPolyData
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter

from ._compute import compute_surface
from ._surface import cell_array, triangulate


def surface_of(data):
    """`data` as polydata: itself, or its outer surface (vtkGeometryFilter, merging on)."""
    if isinstance(data, vtkPolyData):
        return data
    if not isinstance(data, vtkDataSet):
        raise TypeError(f"expected a vtkDataSet, got {type(data).__name__} (composite data sets "
                        "are not supported by the Python package: merge their blocks first).")
    geometry = vtkGeometryFilter()
    geometry.SetInputData(data)
    geometry.MergingOn()
    geometry.Update()
    out = vtkPolyData()
    out.ShallowCopy(geometry.GetOutput())
    return out


def _cells(cells):
    if cells is None or cells.GetNumberOfCells() == 0:
        return np.zeros(1, np.int64), np.zeros(0, np.int64)
    offsets = vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    connectivity = vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    return cell_array((offsets, connectivity))


def polydata_surface(pd):
    """The core's Surface of `pd` (polygons, then strips, numbered after verts and lines)."""
    pts = pd.GetPoints()
    points = (np.zeros((0, 3)) if pts is None or pts.GetNumberOfPoints() == 0
              else np.ascontiguousarray(vtk_to_numpy(pts.GetData()), dtype=np.float64).reshape(-1, 3))
    first = pd.GetNumberOfVerts() + pd.GetNumberOfLines()
    polys = _cells(pd.GetPolys())
    strips = _cells(pd.GetStrips())
    groups = [(polys[0], polys[1], first, False),
              (strips[0], strips[1], first + len(polys[0]) - 1, True)]
    return triangulate(points, groups, pd.GetNumberOfCells())


def _array(name, values):
    a = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
    a.SetName(name)
    return a


def _add_fields(fd, fields):
    for name, value in fields.items():
        if isinstance(value, str):
            a = vtkStringArray()
            a.SetName(name)
            a.InsertNextValue(value)
        elif isinstance(value, tuple):
            a = vtkDoubleArray()
            a.SetName(name)
            a.SetNumberOfComponents(len(value))
            a.InsertNextTuple(value)
        else:
            a = vtkIntArray() if isinstance(value, (int, np.integer)) else vtkDoubleArray()
            a.SetName(name)
            a.InsertNextValue(value)
        fd.AddArray(a)


def add_arrays(output, result):
    """The Result's cell, point and field data added to `output` (a vtkPolyData)."""
    for name, values in result.cell_data.items():
        output.GetCellData().AddArray(_array(name, values))
    for name, values in result.point_data.items():
        output.GetPointData().AddArray(_array(name, values))
    output.GetPointData().SetActiveScalars("InformationAO")
    _add_fields(output.GetFieldData(), result.field_data)


def viewpoint_sphere(result, sphere=None):
    """The viewpoint sphere (the filter's port 1) as a vtkPolyData."""
    sphere = sphere if sphere is not None else vtkPolyData()
    sphere.Initialize()
    vp = result.viewpoints
    if not vp:
        return sphere
    points = vtkPoints()
    points.SetData(_array("Points", vp["points"].astype(np.float64)))
    cells = vtkCellArray()
    tris = vp["triangles"].astype(np.int64)
    cells.SetData(numpy_to_vtk(np.arange(0, 3 * len(tris) + 1, 3, dtype=np.int64), deep=1),
                  numpy_to_vtk(tris.ravel(), deep=1))
    sphere.SetPoints(points)
    sphere.SetPolys(cells)
    for name, values in vp.items():
        if name not in ("points", "directions", "triangles"):
            sphere.GetPointData().AddArray(_array(name, values))
    sphere.GetPointData().SetActiveScalars("VMI")
    return sphere


def run(data, options, progress=None):
    """The filter on a vtkDataSet: (output vtkPolyData, Result)."""
    surface_pd = surface_of(data)
    result = compute_surface(polydata_surface(surface_pd), options, progress)
    output = vtkPolyData()
    output.ShallowCopy(surface_pd)
    add_arrays(output, result)
    return output, result


class InformationAmbientOcclusion(VTKPythonAlgorithmBase):
    """vtkInformationAmbientOcclusion for PyPI-VTK pipelines (a vtkPythonAlgorithm).

    Input port 0 takes any vtkDataSet; output port 0 is its surface with the filter's
    arrays, port 1 the viewpoint sphere. Options are attributes set with
    ``SetOption(name, value)``, ``Set<Name>(value)`` (``SetResolution(512)``), or the
    keywords of the constructor (the names of :data:`itao.OPTIONS`)::

        alg = itao.InformationAmbientOcclusion(backend="embree")
        alg.SetInputConnection(reader.GetOutputPort())
        alg.Update()
        out = alg.GetOutput()          # vtkPolyData with PMI, InformationAO, ...
        sphere = alg.GetOutput(1)      # viewpoints with VMI, p(v), ...

    Progress goes to VTK's ProgressEvent (UpdateProgress); ``SetAbortExecute(1)``
    from an observer stops the run (the output is then empty). An error of the
    computation is raised by this object's ``Update()`` (a downstream filter's
    Update only sees the request fail); ``Result`` holds the last :class:`itao.Result`.
    """

    def __init__(self, **options):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=1, inputType="vtkDataSet",
                                        nOutputPorts=2, outputType="vtkPolyData")
        from ._options import BY_NAME, resolve
        resolve(options)  # the names and values checked now
        self._options = {BY_NAME[k].name: v for k, v in options.items()}
        self._error = None
        self.Result = None

    def Update(self, *args):
        """Runs the pipeline; an error of the computation is raised here."""
        self._error = None
        ok = VTKPythonAlgorithmBase.Update(self, *args)
        if self._error is not None:
            error, self._error = self._error, None
            raise error
        return ok

    def SetOption(self, name, value):
        """Sets option `name` (the filter's name or its snake_case one), checked now."""
        from ._options import BY_NAME, resolve
        resolve({name: value})
        self._options[BY_NAME[name].name] = value
        self.Modified()

    def GetOption(self, name):
        """The value set for option `name`, or its default."""
        from ._options import BY_NAME
        option = BY_NAME[name]
        return self._options.get(option.name, option.default)

    def GetOutput(self, port=0):
        """Output `port`: 0 the surface with the arrays, 1 the viewpoint sphere."""
        return self.GetOutputDataObject(port)

    def __getattr__(self, name):
        from ._options import BY_NAME
        if name.startswith("Set") and name[3:] in BY_NAME:
            return lambda value: self.SetOption(name[3:], value)
        if name.startswith("Get") and name[3:] in BY_NAME:
            return lambda: self.GetOption(name[3:])
        raise AttributeError(name)

    def RequestData(self, request, inInfo, outInfo):
        data = vtkDataSet.GetData(inInfo[0], 0)
        output = vtkPolyData.GetData(outInfo, 0)
        sphere = vtkPolyData.GetData(outInfo, 1)

        def progress(p):
            self.UpdateProgress(p)
            return not self.GetAbortExecute()

        from ._errors import Aborted
        self._error = None
        try:
            result_pd, self.Result = run(data, self._options, progress)
        except Aborted:
            output.Initialize()
            sphere.Initialize()
            return 1
        except Exception as e:  # raised again by Update(); VTK would only print it
            self._error = e
            output.Initialize()
            sphere.Initialize()
            return 0
        output.ShallowCopy(result_pd)
        viewpoint_sphere(self.Result, sphere)
        return 1
