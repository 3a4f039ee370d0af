"""itao.compute: the filter's computation on NumPy arrays."""

import warnings

import numpy as np

from . import _itao
from ._errors import Aborted, ComputeError, ITAOWarning
from ._options import resolve
from ._surface import as_points, cell_array, triangulate

_NAN = float("nan")


class Result:
    """The filter's outputs for one mesh, as NumPy arrays and plain values.

    Attributes
    ----------
    points, faces
        The input as given (``faces`` as given to :func:`compute`).
    cell_data : dict
        Per cell: ``PMI`` (float64, bits, NaN where never seen), ``InformationAO``
        (float32 in [0, 1], 0 where never seen), ``VisibleArea`` (float64);
        ``GeneralizedPMI`` when ``entropic_index != 1``; ``Saliency`` with
        ``compute_saliency`` (or SalientViews); ``ClassicAO`` (float32) with
        ``compute_classic_ao``; ``ColorAO`` ((n, 3) uint8), ``ColorAOFloat``
        ((n, 3) float32) and ``ColorPMI`` ((n, 3) float64) with colour AO.
    point_data : dict
        Per point: ``PMI``, ``InformationAO`` and, when computed, ``Saliency``,
        ``ClassicAO``, ``ColorAO``, ``ColorAOFloat``: the area-weighted average of
        the adjacent polygons, as the filter makes its point arrays.
    field_data : dict
        ``MutualInformation`` I(V,O), ``BestViewpoint`` (lowest VMI),
        ``PictureViewpoint`` (lowest VMI 10 to 50 degrees above the horizon of
        ``view_up``), ``ViewUp``, ``Backend``, ``GeneralizedMutualInformation``
        when ``entropic_index != 1``, the ``CrossCheck*`` statistics with the
        CrossCheck backend, and ``SetupSeconds``/``VisibilitySeconds``/``ChannelSeconds``.
    viewpoints : dict
        ``points`` ((v, 3) camera positions), ``directions`` ((v, 3) unit),
        ``triangles`` ((f, 3) the icosphere), and per viewpoint ``VMI``,
        ``ViewpointProbability`` p(v), ``ViewpointEntropy``, ``ProjectedArea``,
        ``Importance`` (= p(v)), ``BestViewRank``, ``GeneralizedVMI`` (q != 1),
        ``Color`` (colour AO).
    """

    def __init__(self):
        self.points = None
        self.faces = None
        self.cell_data = {}
        self.point_data = {}
        self.field_data = {}
        self.viewpoints = {}

    @property
    def best_viewpoint(self):
        """The index of the viewpoint of lowest VMI (-1 when nothing was seen)."""
        return self.field_data["BestViewpoint"]

    @property
    def mutual_information(self):
        """I(V,O) in bits."""
        return self.field_data["MutualInformation"]

    def __repr__(self):
        return (f"<itao.Result: {len(self.cell_data.get('PMI', ()))} cells, "
                f"{len(self.viewpoints.get('VMI', ()))} viewpoints, "
                f"I(V,O) = {self.field_data.get('MutualInformation', _NAN):.6g} bits>")


def _check_progress(progress):
    if progress is not None and not callable(progress):
        raise TypeError("progress must be a callable taking a float in [0, 1], or None.")


def compute_surface(surface, options, progress=None):
    """Runs the core on a Surface (see _surface.triangulate); returns a Result
    with per-cell, per-point, field and viewpoint data."""
    _check_progress(progress)
    opts = resolve(options)
    nc = surface.number_of_cells
    res = Result()
    res.points = surface.points
    if (nc > 0 or len(surface.points) > 0) and surface.surface_cells == 0:
        warnings.warn("The input has no polygons: nothing to occlude.", ITAOWarning, stacklevel=3)
    out = _itao.compute(surface.points, surface.triangles, surface.triangle_cell, nc,
                        surface.cell_offsets, surface.cell_connectivity, opts, progress)
    if surface.surface_cells > 0 and out.get("Triangles", 1) == 0:
        warnings.warn("Every polygon has zero area (collinear or coincident points, or coordinates "
                      "too large for an area): nothing to occlude.", ITAOWarning, stacklevel=3)
    for message in out["Messages"]:
        warnings.warn(message, ITAOWarning, stacklevel=3)
    if "Error" in out:
        raise (Aborted if out["Aborted"] else ComputeError)(out["Error"])
    computed = out["Computed"]
    if computed:
        _cell_results(out, opts, res.cell_data, res.point_data)
        _view_results(out, opts, res.viewpoints)
    else:
        _never_seen(nc, len(surface.points), opts, res.cell_data, res.point_data)
    _field_results(out, opts, res.field_data)
    return res


def _never_seen(nc, np_, opts, cd, pd):
    cd["PMI"] = np.full(nc, _NAN)
    cd["InformationAO"] = np.zeros(nc, np.float32)
    cd["VisibleArea"] = np.zeros(nc)
    if opts.get("EntropicIndex", 1.0) != 1.0:
        cd["GeneralizedPMI"] = np.full(nc, _NAN)
    pd["PMI"] = np.full(np_, _NAN)
    pd["InformationAO"] = np.zeros(np_, np.float32)


def _cell_results(out, opts, cd, pd):
    cd["PMI"] = out["PMI"]
    cd["InformationAO"] = out["InformationAO"]
    cd["VisibleArea"] = out["VisibleArea"]
    if opts.get("EntropicIndex", 1.0) != 1.0:
        cd["GeneralizedPMI"] = out["GeneralizedPMI"]
    pd["PMI"] = out["PointPMI"]
    pd["InformationAO"] = out["PointInformationAO"]
    if "PointSaliency" in out:
        cd["Saliency"] = out["Saliency"]
        pd["Saliency"] = out["PointSaliency"]
    if "PointClassicAO" in out:
        cd["ClassicAO"] = out["ClassicAO"].astype(np.float32)
        pd["ClassicAO"] = out["PointClassicAO"].astype(np.float32)
    if "PointColorAOFloat" in out:
        cd["ColorAOFloat"], cd["ColorAO"] = _clamped(out["ColorAOFloat"])
        cd["ColorPMI"] = out["ColorPMI"]
        pd["ColorAOFloat"], pd["ColorAO"] = _clamped(out["PointColorAOFloat"])


def _clamped(rgb):
    """ColorAOFloat and ColorAO as the filter writes them: clamped to [0, 1]; bytes lround(255 c)."""
    c = np.clip(np.asarray(rgb, np.float32), np.float32(0), np.float32(1))
    x = (c * np.float32(255)).astype(np.float64)
    return c, np.floor(x + 0.5).astype(np.uint8)


def _view_results(out, opts, vp):
    d = opts.get("DistanceFactor", 3.0) * out["Radius"]
    vp["directions"] = out["ViewDirections"]
    vp["points"] = np.asarray(out["Centre"]) + d * out["ViewDirections"]
    vp["triangles"] = out["ViewTriangles"]
    for name in ("VMI", "ViewpointProbability", "ViewpointEntropy", "ProjectedArea"):
        vp[name] = out[name]
    vp["Importance"] = out["ViewpointProbability"]
    vp["BestViewRank"] = out["BestViewRank"]
    if opts.get("EntropicIndex", 1.0) != 1.0:
        vp["GeneralizedVMI"] = out["GeneralizedVMI"]
    if len(out["Color"]):
        vp["Color"] = out["Color"]


def _field_results(out, opts, fields):
    computed = out["Computed"]
    for name in ("CrossCheckPixelAgreement", "CrossCheckMaxPMIDifference", "CrossCheckPMICorrelation"):
        if name in out:
            fields[name] = out[name]
    fields["MutualInformation"] = out["MutualInformation"] if computed else 0.0
    fields["BestViewpoint"] = out["BestViewpoint"] if computed else -1
    fields["PictureViewpoint"] = out["PictureViewpoint"] if computed else -1
    fields["ViewUp"] = tuple(opts.get("ViewUp", (0.0, 1.0, 0.0)))
    if opts.get("EntropicIndex", 1.0) != 1.0:
        fields["GeneralizedMutualInformation"] = (
            out["GeneralizedMutualInformation"] if computed else 0.0)
    fields["Backend"] = out["Backend"]
    if computed:
        for name in ("SetupSeconds", "VisibilitySeconds", "ChannelSeconds"):
            fields[name] = out[name]


def compute(points, faces, progress=None, **options):
    """The ambient occlusion of a polygonal mesh given as NumPy arrays.

    Parameters
    ----------
    points : array_like, (n, 3)
        Point coordinates (any float or int dtype; used as float64).
    faces : array_like
        The polygons: an (m, 3) array of triangles, an (m, k) array of k-gons, a VTK
        legacy flat cell array ``[n0, i0, i1, ..., n1, ...]`` (PyVista's ``faces``), an
        ``(offsets, connectivity)`` pair, or a list of point-id lists.
    progress : callable, optional
        Called with the fraction done in [0, 1] from the computing thread (with the GIL
        held); returning False stops the run with :class:`itao.Aborted`.
    **options
        The filter's options (see :data:`itao.OPTIONS`), e.g. ``backend="embree"``,
        ``resolution=512``, ``importance_mode="best-views"``.

    Returns
    -------
    Result
        Per-cell, per-point, field and viewpoint data.

    Raises
    ------
    ValueError, TypeError
        Bad arrays or options (shapes, dtypes, NaN, unknown names).
    itao.ComputeError
        The computation failed; the message is the filter's.
    itao.Aborted
        ``progress`` returned False.
    """
    p = as_points(points)
    offsets, connectivity = cell_array(faces)
    surface = triangulate(p, [(offsets, connectivity, 0, False)], len(offsets) - 1)
    res = compute_surface(surface, options, progress)
    res.points, res.faces = points, faces
    return res
