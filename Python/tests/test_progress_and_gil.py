"""The progress callback is called and can stop the run; the GIL is released while it runs."""

import threading
import time

import numpy as np
import pytest

import itao
from conftest import FAST


def test_progress_is_called(sphere_mesh):
    points, tris = sphere_mesh
    seen = []
    itao.compute(points, tris, progress=seen.append, **FAST)
    assert len(seen) >= 10
    assert all(0.0 <= p <= 1.0 for p in seen)
    assert seen == sorted(seen)
    assert seen[-1] == pytest.approx(1.0)


def test_progress_returning_false_aborts(sphere_mesh):
    points, tris = sphere_mesh
    calls = []

    def stop_at_half(p):
        calls.append(p)
        return p < 0.5

    with pytest.raises(itao.Aborted):
        itao.compute(points, tris, progress=stop_at_half, **FAST)
    assert calls[-1] >= 0.5 and max(calls) < 1.0


def test_exception_in_progress_propagates(sphere_mesh):
    points, tris = sphere_mesh

    class Stop(Exception):
        pass

    def fail(p):
        if p > 0.2:
            raise Stop("from the callback")

    with pytest.raises(Stop, match="from the callback"):
        itao.compute(points, tris, progress=fail, **FAST)


def test_gil_is_released(sphere_mesh):
    """A second Python thread counts while the core computes (it could not with the GIL held)."""
    points, tris = sphere_mesh
    options = dict(backend="embree", viewpoint_subdivision=3, resolution=256, number_of_threads=1)
    counts = {"during": 0}
    running = threading.Event()
    done = threading.Event()

    def count():
        running.wait()
        while not done.is_set():
            counts["during"] += 1
            time.sleep(0)

    counter = threading.Thread(target=count)
    counter.start()
    running.set()
    start = time.perf_counter()
    try:
        result = itao.compute(points, tris, **options)
    finally:
        done.set()
        counter.join()
    seconds = time.perf_counter() - start
    assert np.isfinite(result.cell_data["PMI"]).all()
    assert seconds > 0.2, "the run is too short to tell"
    # With the GIL held for the whole run the counter would run only between
    # progress calls; released, it loops freely (thousands of times a second).
    assert counts["during"] > 1000 * seconds * 0.1
