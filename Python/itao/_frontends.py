"""itao.ambient_occlusion: one call for NumPy, PyPI-VTK and PyVista meshes."""

from ._compute import compute


def _is_pyvista(mesh):
    return any(c.__module__.split(".")[0] == "pyvista" for c in type(mesh).__mro__)


def _is_vtk(mesh):
    return hasattr(mesh, "IsA") and hasattr(mesh, "GetClassName") and mesh.IsA("vtkDataObject")


def ambient_occlusion(mesh, progress=None, return_viewpoints=False, **options):
    """The filter's ambient occlusion of `mesh`, returned as the same kind of data.

    Parameters
    ----------
    mesh
        * a ``(points, faces)`` pair of arrays (see :func:`itao.compute`): returns an
          :class:`itao.Result`;
        * a ``vtkPolyData`` or any ``vtkDataSet`` of the PyPI ``vtk`` package: returns a
          ``vtkPolyData`` (a data set that is not polydata is replaced by its outer surface,
          ``vtkGeometryFilter`` with merging, as the filter does);
        * a PyVista data set: returns a ``pyvista.PolyData`` (the same rule).

        The arrays of the filter are added to a shallow copy: cell ``PMI``,
        ``InformationAO``, ``VisibleArea``, point ``PMI`` and ``InformationAO`` (the
        active scalars), field ``MutualInformation``, ``BestViewpoint``,
        ``PictureViewpoint``, ``ViewUp``, ``Backend``, and those the options add
        (``Saliency``, ``ClassicAO``, ``ColorAO``, ``GeneralizedPMI``...).
    progress : callable, optional
        Called with the fraction done; returning False raises :class:`itao.Aborted`.
    return_viewpoints : bool
        Also return the viewpoint sphere (the filter's second output: points at the
        camera positions with ``VMI``, ``ViewpointProbability``, ``ViewpointEntropy``,
        ``ProjectedArea``, ``Importance``, ``BestViewRank``), as the same kind
        (for a NumPy pair: ``result.viewpoints``, a dict).
    **options
        The filter's options, as keywords (:data:`itao.OPTIONS`).

    Returns
    -------
    The mesh with the arrays, or ``(mesh, viewpoints)`` with ``return_viewpoints``.
    """
    if isinstance(mesh, (tuple, list)) and len(mesh) == 2:
        result = compute(mesh[0], mesh[1], progress=progress, **options)
        return (result, result.viewpoints) if return_viewpoints else result
    if _is_pyvista(mesh) or _is_vtk(mesh):
        from ._vtk import run, viewpoint_sphere
        output, result = run(mesh, options, progress)
        sphere = viewpoint_sphere(result) if return_viewpoints else None
        if _is_pyvista(mesh):
            import pyvista
            output = pyvista.wrap(output)
            sphere = pyvista.wrap(sphere) if sphere is not None else None
        return (output, sphere) if return_viewpoints else output
    raise TypeError("ambient_occlusion takes a (points, faces) pair, a VTK data set or a PyVista "
                    f"data set, got {type(mesh).__name__}.")
