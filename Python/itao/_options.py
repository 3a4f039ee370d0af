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
    keywords: tuple = ()  # enum names as the itao program reads them

    @property
    def python_name(self):
        return snake_case(self.name)


def snake_case(name):
    """ViewpointSubdivision -> viewpoint_subdivision, ClassicAOSamples -> classic_ao_samples."""
    s = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1_\2", name)
    s = re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", s)
    return s.lower()


from . import _itao

# Options of the filter that do not apply to one call on data in memory.
_NOT_HERE = {"VisibilityReuseMemory", "CustomViewpointPositionsAbsolute", "ShadeColorMap",
             "UseShadeRange"}


def _from_table():
    """The options of the core's table (itaoOptionTable.h): the one definition."""
    out = []
    for spec in _itao.option_table():
        if not spec["filter_property"] or spec["name"] in _NOT_HERE:
            continue
        kind = spec["kind"]
        default = spec["default"]
        if kind in ("int", "enum"):
            default = int(default)
        elif kind == "bool":
            default = bool(default)
        lo, hi = spec["minimum"], spec["maximum"]
        if kind == "int":
            lo, hi = int(lo), int(hi)
        out.append(Option(spec["name"], kind, default, lo, hi, spec["values"], spec["doc"],
                          spec["keywords"]))
    return out


OPTIONS = tuple(_from_table()) + (
    Option("ColorTextureFileName", "str", "",
           doc="colour AO from this environment texture (PNG, JPEG, TIFF, BMP)"),
    Option("ViewUp", "vector3", (0.0, 1.0, 0.0),
           doc="the scene's up direction: it chooses PictureViewpoint, no measure"),
    Option("ViewpointWeights", "weights", None,
           doc="Custom importance: one weight >= 0 per viewpoint, not all zero"),
    Option("ViewpointColors", "colors", None,
           doc="colour AO from one colour in [0, 1]^3 per viewpoint (the filter's port-1 'Color')"),
)

BY_NAME = {}
for _o in OPTIONS:
    BY_NAME[_o.name] = _o
    BY_NAME[_o.python_name] = _o


def _key(text):
    return re.sub(r"(?<=\w)[-_ ](?=\w)", "", str(text)).lower()


def _enum(option, value):
    if isinstance(value, str):
        for i, name in enumerate(option.values):
            if _key(name) == _key(value) or (option.keywords and option.keywords[i] == value.lower()):
                return i
        raise ValueError(f"{option.name} must be one of {', '.join(option.values)}, got {value!r}.")
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{option.name} must be a name ({', '.join(option.values)}) or an int, "
                        f"got {value!r}.")
    return _clamp(option, int(value), 0, len(option.values) - 1)


def _g(x):
    """A number as C++'s ostream writes it (the filter's messages)."""
    return f"{x:g}"


def _clamp(option, value, lo, hi):
    if isinstance(value, float) and math.isnan(value):
        raise ValueError(f"{option.name} must be a number in {_g(lo)}..{_g(hi)}, got NaN.")
    clamped = min(max(value, lo), hi)
    if clamped != value:
        warnings.warn(f"{option.name} {_g(value)} is outside {_g(lo)}..{_g(hi)}: clamped to "
                      f"{_g(clamped)}.", ITAOWarning, stacklevel=5)
    return clamped


def _number(option, value):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{option.name} must be a number, got {value!r}.")
    if option.kind == "int":
        if isinstance(value, (float, np.floating)):
            if math.isnan(value):
                raise ValueError(f"{option.name} must be a number in {_g(option.minimum)}.."
                                 f"{_g(option.maximum)}, got NaN.")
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
            if not isinstance(value, (bool, int, np.bool_, np.integer)):
                raise TypeError(f"{option.name} must be True or False, got {value!r}.")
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
