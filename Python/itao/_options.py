"""The filter's options: names, defaults, ranges and enum values.

Every option of ``vtkInformationAmbientOcclusion`` that acts on a mesh given
in memory is a keyword argument of :func:`itao.ambient_occlusion` and
:func:`itao.compute`, under its snake_case name (``viewpoint_subdivision``)
or the filter's own (``ViewpointSubdivision``). Numbers outside their range
are clamped with an :class:`itao.ITAOWarning` whose message is the filter's;
NaN is a :class:`ValueError`. Enums take the filter's value (an int) or its
name in any case, with or without ``-`` and ``_`` (``"best-views"``,
``"BestViews"``, ``"BEST_VIEWS"``).
"""

import math
import re
import warnings
from dataclasses import dataclass

import numpy as np

from ._errors import ITAOWarning


@dataclass(frozen=True)
class Option:
    """One option: the filter's name, its kind, default and range."""

    name: str
    kind: str  # "int", "float", "bool", "enum", "str", "vector3", "weights", "colors"
    default: object
    minimum: object = None
    maximum: object = None
    values: tuple = ()  # enum names, in the filter's numbering
    doc: str = ""

    @property
    def python_name(self):
        return snake_case(self.name)


def snake_case(name):
    """ViewpointSubdivision -> viewpoint_subdivision, ClassicAOSamples -> classic_ao_samples."""
    s = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1_\2", name)
    s = re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", s)
    return s.lower()


OPTIONS = (
    Option("ViewpointSubdivision", "int", 3, 0, 5,
           doc="Icosphere level of the viewpoint sphere: 12, 42, 162, 642, 2562, 10242 viewpoints."),
    Option("DistanceFactor", "float", 3.0, 1.001, 1000.0,
           doc="Camera distance from the bounding-sphere centre, in bounding-sphere radii."),
    Option("Projection", "enum", 0, values=("Perspective", "Orthographic"),
           doc="Perspective or orthographic cameras."),
    Option("Resolution", "int", 256, 16, 4096, doc="Image side in pixels."),
    Option("PixelWeighting", "enum", 0, values=("SolidAngle", "PixelCount"),
           doc="A pixel counts its solid angle, or 1."),
    Option("AreaEstimator", "enum", 1, values=("Pixels", "Analytic"),
           doc="How an id image becomes the visible areas a(o,v)."),
    Option("CullBackFaces", "bool", False, doc="Back faces are invisible."),
    Option("ImportanceMode", "enum", 0,
           values=("ProjectedArea", "Uniform", "BestViews", "SalientViews", "Custom"),
           doc="Viewpoint importance p(V)."),
    Option("NumberOfBestViews", "int", 4, 1, 64, doc="Views selected by BestViews/SalientViews."),
    Option("ImportanceFloor", "float", 0.01, 0.0, 1.0,
           doc="BestViews/SalientViews: the share of p(V) of the views not selected."),
    Option("ViewSelectionThreshold", "float", 0.0, 0.0, 1.0,
           doc="BestViews/SalientViews: stop once I(v_hat,O) <= this x I(V,O) (0: off)."),
    Option("NormalizationClip", "float", 1.0, 0.0, 49.0,
           doc="Percent of the visible area clipped at each end before PMI -> InformationAO."),
    Option("EntropicIndex", "float", 1.0, 0.1, 3.0,
           doc="Havrda-Charvat/Tsallis index q (1: Shannon); q != 1 adds the Generalized arrays."),
    Option("Backend", "enum", 0, values=("OSMesa", "Embree", "CrossCheck", "EGL"),
           doc="Visibility backend."),
    Option("NumberOfThreads", "int", 0, 0, 1024,
           doc="Threads for the Embree backend and ClassicAO, 0 = all hardware threads."),
    Option("VisibilityCacheSize", "int", 512, 0, 65536,
           doc="MiB for the second pass's histograms before views are rendered again."),
    Option("ComputeSaliency", "bool", False, doc="Also the polygonal saliency (Saliency)."),
    Option("ColorTextureFileName", "str", "",
           doc="Colour AO from this environment texture (PNG, JPEG, TIFF, BMP)."),
    Option("TextureMapping", "enum", 0, values=("Equirectangular", "CubeMap"),
           doc="How the texture wraps the viewpoint sphere."),
    Option("TextureUpAxis", "enum", 4, values=("PlusX", "MinusX", "PlusY", "MinusY", "PlusZ", "MinusZ"),
           doc="The world axis that is up in the texture (also '+x', '-z'...)."),
    Option("ComputeClassicAO", "bool", False, doc="Also classic ray-traced AO (ClassicAO)."),
    Option("ClassicAOSamples", "int", 256, 1, 65536, doc="Rays per cell and hemisphere for ClassicAO."),
    Option("ClassicAOMaxDistance", "float", 0.0, 0.0, 1e30,
           doc="Longest ClassicAO ray in the input's units, 0 = infinite."),
    Option("ViewUp", "vector3", (0.0, 1.0, 0.0),
           doc="The scene's up direction: it chooses PictureViewpoint, no measure."),
    Option("ViewpointWeights", "weights", None,
           doc="Custom importance: one weight >= 0 per viewpoint, not all zero."),
    Option("ViewpointColors", "colors", None,
           doc="Colour AO from one colour in [0, 1]^3 per viewpoint (the filter's port-1 'Color')."),
    Option("Preview", "bool", False, doc="At most 162 viewpoints and resolution 128."),
)

BY_NAME = {}
for _o in OPTIONS:
    BY_NAME[_o.name] = _o
    BY_NAME[_o.python_name] = _o

_AXES = {"+x": 0, "-x": 1, "+y": 2, "-y": 3, "+z": 4, "-z": 5}


def _key(text):
    return re.sub(r"[-_ ]", "", str(text)).lower()


def _enum(option, value):
    if isinstance(value, str):
        if option.name == "TextureUpAxis" and value.lower() in _AXES:
            return _AXES[value.lower()]
        for i, name in enumerate(option.values):
            if _key(name) == _key(value):
                return i
        raise ValueError(f"{option.name} must be one of {', '.join(option.values)}, got {value!r}.")
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{option.name} must be a name ({', '.join(option.values)}) or an int, "
                        f"got {value!r}.")
    return _clamp(option, int(value), 0, len(option.values) - 1)


def _clamp(option, value, lo, hi):
    if isinstance(value, float) and math.isnan(value):
        raise ValueError(f"{option.name} must be a number in {lo}..{hi}, got NaN.")
    clamped = min(max(value, lo), hi)
    if clamped != value:
        warnings.warn(f"{option.name} {value} is outside {lo}..{hi}: clamped to {clamped}.",
                      ITAOWarning, stacklevel=4)
    return clamped


def _number(option, value):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{option.name} must be a number, got {value!r}.")
    if option.kind == "int":
        if isinstance(value, (float, np.floating)):
            if math.isnan(value):
                raise ValueError(f"{option.name} must be a number in {option.minimum}..{option.maximum}, got NaN.")
            if value != int(value):
                raise TypeError(f"{option.name} must be an integer, got {value!r}.")
        value = int(value)
    else:
        value = float(value)
    return _clamp(option, value, option.minimum, option.maximum)


def _vector(option, value):
    v = np.asarray(value, dtype=float).ravel()
    if v.size != 3 or not np.all(np.isfinite(v)) or not np.any(v != 0):
        raise ValueError(f"{option.name} must be three finite numbers, not all zero, got {value!r}.")
    return tuple(float(x) for x in v)


def _weights(option, value, columns):
    a = np.ascontiguousarray(value, dtype=np.float64)
    if columns == 3 and (a.ndim != 2 or a.shape[1] != 3):
        raise ValueError(f"{option.name} must be an (n, 3) array of colours in [0, 1].")
    if columns == 1 and a.ndim != 1:
        raise ValueError(f"{option.name} must be a 1-D array, one weight per viewpoint.")
    return a.ravel()


def resolve(options):
    """The options as the extension takes them: the filter's names, enums as ints,
    numbers clamped to their ranges. Unknown names are a TypeError."""
    out = {}
    for key, value in options.items():
        option = BY_NAME.get(key)
        if option is None:
            raise TypeError(f"unknown option {key!r}; the options are "
                            f"{', '.join(o.python_name for o in OPTIONS)}.")
        if option.name in out:
            raise TypeError(f"option {option.name} given twice.")
        if value is None:
            continue
        if option.kind == "enum":
            out[option.name] = _enum(option, value)
        elif option.kind in ("int", "float"):
            out[option.name] = _number(option, value)
        elif option.kind == "bool":
            out[option.name] = bool(value)
        elif option.kind == "str":
            out[option.name] = str(value)
        elif option.kind == "vector3":
            out[option.name] = _vector(option, value)
        else:
            out[option.name] = _weights(option, value, 3 if option.kind == "colors" else 1)
    return out


def defaults():
    """{python_name: default} of every option."""
    return {o.python_name: o.default for o in OPTIONS}
