"""Writes Documentation/PythonAPI.md from the itao package's docstrings.

    python Python/make_api_reference.py [--check]

--check: exit 1 when the file differs from what it would write (the tests run it).
"""

import argparse
import inspect
import pathlib
import sys

# The installed package, not the sources beside this script (they lack the extension).
sys.path = [p for p in sys.path if pathlib.Path(p or ".").resolve() != pathlib.Path(__file__).resolve().parent]

import itao  # noqa: E402
from itao import pyvista_accessor  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
TARGET = ROOT / "Documentation" / "PythonAPI.md"


def _doc(obj):
    return inspect.cleandoc(obj.__doc__ or "")


def _signature(name, obj):
    try:
        return f"{name}{inspect.signature(obj)}"
    except (TypeError, ValueError):
        return name


def _entry(title, obj, members=()):
    lines = [f"### `{_signature(title, obj)}`", "", "```text", _doc(obj), "```", ""]
    for m in members:
        lines += [f"#### `{title}.{_signature(m, getattr(obj, m))}`", "", "```text",
                  _doc(getattr(obj, m)), "```", ""]
    return lines


def render():
    out = ["# The itao Python package: API reference", "",
           "Written by `Python/make_api_reference.py` from the package's docstrings; do not edit.",
           "See [Python.md](Python.md) for the guide.", "", "## Module `itao`", "", "```text",
           _doc(itao), "```", "", "## Functions", ""]
    out += _entry("itao.ambient_occlusion", itao.ambient_occlusion)
    out += _entry("itao.compute", itao.compute)
    out += _entry("itao.defaults", itao.defaults)
    out += ["## Classes", ""]
    out += _entry("itao.Result", itao.Result, ("best_viewpoint", "mutual_information"))
    out += _entry("itao.InformationAmbientOcclusion", itao.InformationAmbientOcclusion,
                  ("SetOption", "GetOption", "GetOutput", "Update"))
    out += _entry("mesh.itao", pyvista_accessor.ITAOAccessor, ("ambient_occlusion",))
    out += ["## Exceptions and warnings", ""]
    for cls in (itao.ITAOError, itao.ComputeError, itao.Aborted, itao.ITAOWarning):
        out += [f"* `itao.{cls.__name__}` ({cls.__mro__[1].__name__}): {_doc(cls)}"]
    out += ["", "## Options (`itao.OPTIONS`)", "", "| keyword | filter name | default | range / values | |",
            "| --- | --- | --- | --- | --- |"]
    for o in itao.OPTIONS:
        if o.kind == "enum":
            rng = ", ".join(o.values)
            default = o.values[o.default]
        elif o.kind in ("int", "float"):
            rng, default = f"{o.minimum:g}..{o.maximum:g}", f"{o.default:g}"
        else:
            rng, default = "", repr(o.default)
        out.append(f"| `{o.python_name}` | {o.name} | {default} | {rng} | {o.doc} |")
    return "\n".join(out).replace("\n\n\n", "\n\n") + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true")
    text = render()
    if p.parse_args().check:
        same = TARGET.is_file() and TARGET.read_text(encoding="utf-8") == text
        print(f"{TARGET} is {'up to date' if same else 'out of date: run Python/make_api_reference.py'}")
        return 0 if same else 1
    TARGET.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
