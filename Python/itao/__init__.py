"""ITAO: information-theoretic ambient occlusion for NumPy, VTK and PyVista meshes.

The VTK-free ITAO core (the C++ of the ParaView filter
``vtkInformationAmbientOcclusion``) bound with nanobind:

* :func:`compute` -- NumPy arrays in, a :class:`Result` of NumPy arrays out;
* :func:`ambient_occlusion` -- a NumPy ``(points, faces)`` pair, a ``vtkPolyData`` /
  ``vtkDataSet`` of the PyPI ``vtk`` package or a PyVista data set in, the same kind out
  with the filter's arrays added;
* ``mesh.itao.ambient_occlusion()`` on every PyVista data set (a dataset accessor);
* :class:`InformationAmbientOcclusion` -- a ``vtkPythonAlgorithm`` for VTK pipelines
  (imported lazily: ``itao.InformationAmbientOcclusion``).

Every option is a keyword argument named after the filter's property (see :data:`OPTIONS`).
"""

from ._errors import Aborted, ComputeError, ITAOError, ITAOWarning
from ._options import OPTIONS, Option, defaults
from ._compute import Result, compute
from ._frontends import ambient_occlusion

__version__ = "1.0.0"

__all__ = ["Aborted", "ComputeError", "ITAOError", "ITAOWarning", "OPTIONS", "Option",
           "Result", "ambient_occlusion", "compute", "defaults", "InformationAmbientOcclusion"]


def __getattr__(name):
    if name == "InformationAmbientOcclusion":
        from ._vtk import InformationAmbientOcclusion
        return InformationAmbientOcclusion
    raise AttributeError(f"module 'itao' has no attribute {name!r}")
