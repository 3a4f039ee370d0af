"""The PyVista dataset accessor ``mesh.itao`` (PyVista >= 0.48).

Registered on every ``pyvista.DataSet`` when this module is imported: by
``import itao.pyvista_accessor``, or by PyVista itself on the first
``mesh.itao`` through the package's ``pyvista.accessors`` entry point::

    import pyvista as pv
    mesh = pv.read("bunny.obj").itao.ambient_occlusion(backend="embree")
    mesh.plot(scalars="InformationAO", cmap="gray")
"""

import pyvista

from ._frontends import ambient_occlusion as _ambient_occlusion


@pyvista.register_dataset_accessor("itao", pyvista.DataSet)
class ITAOAccessor:
    """``mesh.itao``: ITAO's filter on a PyVista data set."""

    def __init__(self, mesh):
        self._mesh = mesh

    def ambient_occlusion(self, progress=None, return_viewpoints=False, **options):
        """:func:`itao.ambient_occlusion` of this data set: a ``pyvista.PolyData``
        (its surface when it is not polydata) with the filter's arrays."""
        return _ambient_occlusion(self._mesh, progress=progress,
                                  return_viewpoints=return_viewpoints, **options)
