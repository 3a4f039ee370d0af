# SPDX-License-Identifier: BSD-3-Clause
"""pvpython helpers of the ITAO plugin (importable once the plugin is loaded).

    from paraview.simple import *
    LoadDistributedPlugin("ITAO", remote=False, ns=globals())
    import itao
    ao = InformationAmbientOcclusion(Input=OpenDataFile("Data/bunny.obj"))
    Show(ao)
    itao.camera_at_viewpoint(ao)            # the picture view, upright
    itao.camera_at_viewpoint(ao, which="best")
"""
import math

__all__ = ["viewpoint_camera", "camera_at_viewpoint"]


def _producer(source):
    """The filter proxy behind source (a proxy or one of its OutputPorts)."""
    proxy = getattr(source, "Proxy", None)  # servermanager.OutputPort
    proxy = proxy if proxy is not None else source
    if proxy is None or proxy.GetXMLName() != "InformationAmbientOcclusion":
        raise ValueError("camera_at_viewpoint needs an InformationAmbientOcclusion filter, not %r"
                         % (proxy.GetXMLLabel() if proxy is not None else None))
    return proxy


def _field(proxy, name, components=1):
    """A field-data array of port 0 as floats, from the data information (no data is fetched)."""
    info = proxy.GetDataInformation(0).DataInformation.GetFieldDataInformation()
    array = info.GetArrayInformation(name) if info is not None else None
    if array is None or array.GetNumberOfComponents() != components:
        raise ValueError("the filter's output has no field %s with %d component(s): "
                         "update the pipeline first" % (name, components))
    return [array.GetComponentRange(c)[0] for c in range(components)]


def _element(proxy, name):
    """The first element of a property as its raw number (not an enumeration's text)."""
    return proxy.SMProxy.GetProperty(name).GetElement(0)


def _index(proxy, which):
    if which in ("picture", "best"):
        name = "PictureViewpoint" if which == "picture" else "BestViewpoint"
        v = int(round(_field(proxy, name)[0]))
        if v < 0:
            raise ValueError("the filter computed no %s (empty or invalid input)" % name)
        return v
    if isinstance(which, bool) or not isinstance(which, int):
        raise ValueError('which must be "picture", "best" or a viewpoint index, not %r' % (which,))
    return which


def _sub(a, b):
    return [x - y for x, y in zip(a, b)]


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _unit(a):
    n = math.sqrt(_dot(a, a))
    return [x / n for x in a] if n > 0 else None


def _upright(up, forward):
    """up made orthogonal to the viewing direction forward (unit)."""
    for candidate in (up, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]):
        c = _unit(candidate)
        if c is None:
            continue
        ortho = _unit([c[i] - _dot(c, forward) * forward[i] for i in range(3)])
        if ortho is not None and abs(_dot(c, forward)) < 0.999:
            return ortho
    raise ValueError("no up direction")  # unreachable: the three axes cannot all be parallel


def viewpoint_camera(source, which="picture"):
    """The camera of one viewpoint of the filter, as a dict.

    which: "picture" (the field PictureViewpoint: the lowest-VMI view 10 to 50
    degrees above the horizon of ViewUp; the default), "best" (BestViewpoint,
    the lowest VMI) or a viewpoint index. Returns index, position (the point of
    port 1, the viewpoint sphere), focal_point (the sphere's centre), view_up
    (the field ViewUp made orthogonal to the viewing direction), view_angle
    (degrees: the filter's perspective frustum, which just holds the mesh's
    bounding sphere) and parallel_scale (its radius, for Orthographic).
    """
    from paraview import servermanager
    proxy = _producer(source)
    proxy.UpdatePipeline()
    v = _index(proxy, which)
    sphere = servermanager.Fetch(proxy, idx=1)  # one point per viewpoint: small
    n = 10 * 4 ** int(_element(proxy, "ViewpointSubdivision")) + 2
    if sphere is None or sphere.GetNumberOfPoints() < n:
        raise ValueError("the filter's viewpoint output is empty: update the pipeline first")
    if not 0 <= v < n:
        raise ValueError("viewpoint %d is not in 0..%d" % (v, n - 1))
    b = sphere.GetBounds()
    centre = [(b[0] + b[1]) / 2.0, (b[2] + b[3]) / 2.0, (b[4] + b[5]) / 2.0]
    position = list(sphere.GetPoint(v))
    distance = math.sqrt(_dot(_sub(position, centre), _sub(position, centre)))
    factor = _element(proxy, "DistanceFactor")
    radius = distance / factor
    forward = _unit(_sub(centre, position))
    up = _upright(_field(proxy, "ViewUp", 3), forward)
    return {"index": v, "position": position, "focal_point": centre, "view_up": up,
            "view_angle": math.degrees(2.0 * math.asin(1.0 / factor)),
            "parallel_scale": radius,
            "orthographic": int(_element(proxy, "Projection")) == 1}


def camera_at_viewpoint(source, view=None, which="picture", frame=True):
    """Puts the camera of a render view at one viewpoint of the filter, in one step.

    source: the InformationAmbientOcclusion filter (or one of its output
    ports); view: a render view (default: the active one, created if none);
    which: "picture" (default: upright, from above the horizon of the
    filter's ViewUp), "best" (the lowest VMI) or a viewpoint index.

    The camera goes to the viewpoint's position (the point of port 1), looks
    at the centre of the viewpoint sphere with the filter's ViewUp as up (made
    orthogonal to the viewing direction), and the view renders (which resets
    the clipping range to the scene).
    With frame (default), the view angle (or, for Orthographic, the parallel
    projection and its scale) is the filter's own camera's, which just holds
    the mesh's bounding sphere: the picture shows what that viewpoint saw.
    Returns the viewpoint index.
    """
    from paraview import simple
    camera = viewpoint_camera(source, which)
    if view is None:
        view = simple.GetActiveViewOrCreate("RenderView")
    view.CameraPosition = camera["position"]
    view.CameraFocalPoint = camera["focal_point"]
    view.CameraViewUp = camera["view_up"]
    if frame:
        view.CameraParallelProjection = 1 if camera["orthographic"] else 0
        view.CameraParallelScale = camera["parallel_scale"]
        view.CameraViewAngle = camera["view_angle"]
    # pvpython resets the camera on a process's first Render(); the camera set
    # here must stay (ParaView's own traces disable that reset the same way).
    simple._DisableFirstRenderCameraReset()
    simple.Render(view)  # a render view resets the clipping range to the scene on each render
    return camera["index"]
