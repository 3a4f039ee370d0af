"""Shared fixtures of the itao package's tests: the bundled meshes and the itao program."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "Data"
SHARED = ROOT.parent / "shared" / "data"


def itao_program():
    """The itao program: $ITAO_EXE, else build/bin/itao of this checkout, else None."""
    for candidate in (os.environ.get("ITAO_EXE"), ROOT / "build" / "bin" / "itao", shutil.which("itao")):
        if candidate and pathlib.Path(candidate).is_file():
            return str(candidate)
    return None


@pytest.fixture(scope="session")
def itao_exe():
    exe = itao_program()
    if exe is None:
        if os.environ.get("ITAO_REQUIRE_CLI"):
            pytest.fail("ITAO_REQUIRE_CLI is set but the itao program was not found "
                        "(bash .ci/build makes build/bin/itao; or set ITAO_EXE)")
        pytest.skip("the itao program is not built (bash .ci/build, or set ITAO_EXE)")
    return exe


@pytest.fixture(scope="session")
def run_cli(itao_exe, tmp_path_factory):
    """run_cli(mesh, *flags) -> pyvista.PolyData of itao's .vtp output (cached per call)."""
    import pyvista as pv

    cache = {}
    folder = tmp_path_factory.mktemp("cli")

    def run(mesh, *flags):
        key = (str(mesh),) + flags
        if key not in cache:
            out = folder / f"out{len(cache)}.vtp"
            subprocess.run([itao_exe, str(mesh), "-o", str(out), "-q", *flags], check=True)
            cache[key] = pv.read(out)
        return cache[key]

    return run


def bundled_meshes():
    meshes = sorted(DATA.glob("*.obj"))
    if SHARED.is_dir():
        meshes += sorted(SHARED.glob("*.obj"))
    return meshes


@pytest.fixture(scope="session")
def sphere_mesh():
    """A small closed triangle mesh as NumPy arrays (an icosphere-like UV sphere)."""
    import pyvista as pv

    s = pv.Sphere(theta_resolution=24, phi_resolution=16)
    return np.asarray(s.points, np.float64), s.regular_faces


FAST = dict(viewpoint_subdivision=1, resolution=64, backend="embree")
