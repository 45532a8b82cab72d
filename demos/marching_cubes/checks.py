"""Declared GPU-vs-CPU checks: the field sampled on the GPU, marching cubes in a geometry shader
(transform feedback) and marching squares in a geometry shader, each against the numpy reference.
The GPU computes everything from the parameters; the CPU only decides the comparison's order."""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.marching_cubes.reference import (
    canonical_triangles,
    centres,
    marching_cubes,
    marching_squares,
    sample_field,
    sample_slice,
)
from demos.marching_cubes.view_checks import VIEW_CHECKS
from viewer.check_run import CheckRun
from viewer.checks import Check, MaxRelativeError

GRID_SIZE = 2.0  # the grid spans [-1, 1]: position errors are relative to this


def gpu_field(run: CheckRun) -> np.ndarray:
    """The GPU's grid of values, ``(n+1)^3`` float64 (x fastest)."""
    return run.demo.gpu_field()


def cpu_field(run: CheckRun) -> np.ndarray:
    v = run.values
    return sample_field(v.field, v.resolution, centres(v)).transpose(2, 1, 0).reshape(-1)


def _cpu_triangles(values) -> np.ndarray:
    n = values.resolution
    verts, tris = marching_cubes(sample_field(values.field, n, centres(values)), values.iso, 2.0 / n,
                                 (-1.0, -1.0, -1.0))
    return verts[tris]


def _gpu_triangles(run: CheckRun) -> np.ndarray:
    """The mesh the demo draws, from its geometry shader: ``(t, 3, 3)`` float64."""
    return run.demo.gpu_triangles()


def _matched(a: np.ndarray, length: int) -> np.ndarray:
    """``a`` cut or NaN-padded to ``length`` rows so a count mismatch FAILS instead of erroring."""
    out = np.full((length, *a.shape[1:]), np.nan)
    k = min(length, len(a))
    out[:k] = a[:k]
    return out


def gpu_triangle_count(run: CheckRun) -> np.ndarray:
    return np.array([float(len(_gpu_triangles(run)))])


def cpu_triangle_count(run: CheckRun) -> np.ndarray:
    return np.array([float(len(_cpu_triangles(run.values)))])


def gpu_triangles(run: CheckRun) -> np.ndarray:
    """GPU triangles, canonically ordered, ``(m, 9)`` (NaN rows where the count differs)."""
    gpu = canonical_triangles(_gpu_triangles(run))
    return _matched(gpu, len(_cpu_triangles(run.values))).reshape(-1, 9)


def cpu_triangles(run: CheckRun) -> np.ndarray:
    return canonical_triangles(_cpu_triangles(run.values)).reshape(-1, 9)


def _cpu_segments(values) -> np.ndarray:
    n = values.resolution
    return marching_squares(sample_slice(values.field, n, values.slice, centres(values)), values.iso,
                            2.0 / n, (-1.0, -1.0))


def gpu_segments(run: CheckRun) -> np.ndarray:
    seg = canonical_triangles(run.demo.gpu_segments())
    return _matched(seg, len(_cpu_segments(run.values))).reshape(-1, 4)


def cpu_segments(run: CheckRun) -> np.ndarray:
    return canonical_triangles(_cpu_segments(run.values)).reshape(-1, 4)


CASES: dict[str, dict[str, Any]] = {
    "metaballs": {"field": "metaballs", "resolution": 20, "iso": 0.013},
    "sphere": {"field": "sphere", "resolution": 16, "iso": 0.011},
    "torus": {"field": "torus", "resolution": 24, "iso": 0.0117},
    "gyroid": {"field": "gyroid", "resolution": 16, "iso": 0.0213},
    "marschner_lobb": {"field": "marschner_lobb", "resolution": 32, "iso": 0.0071},
}
_SMALL = (32, 32)

CHECKS = tuple(
    [Check(f"field_{name}", gpu_field, cpu_field, MaxRelativeError(1e-5),
           "float32 exp/sin/cos/sqrt on llvmpipe against float64: measured 7e-8..7.4e-7 of max |f|; "
           "1e-5 leaves room for other drivers, and a missing metaball term gives > 0.1 (kept test)",
           params=p, size=_SMALL, what="buffer") for name, p in CASES.items()]
    + [Check(f"cube_count_{name}", gpu_triangle_count, cpu_triangle_count, MaxRelativeError(0.0),
             "each check case's iso is offset so no grid value lies within float32 rounding of it, "
             "so every cell's case agrees and the counts are equal exactly; "
             "a case index built from shifted corner bits fails (kept test)",
             params=p, size=_SMALL, what="scalar") for name, p in CASES.items()]
    + [Check(f"cube_vertices_{name}", gpu_triangles, cpu_triangles, MaxRelativeError(1e-5, scale=GRID_SIZE),
             "same triangles, canonically sorted: measured 6e-8..1.1e-6 of the grid size (float32 interpolation); "
             "1e-5 per the brief; "
             "t = 0.5 instead of (iso − v0)/(v1 − v0) gives 0.56 (kept test)",
             params=p, size=_SMALL, what="buffer") for name, p in CASES.items()]
    + [Check(f"squares_{name}", gpu_segments, cpu_segments, MaxRelativeError(1e-5, scale=GRID_SIZE),
             "same segments of the z = 0.13 slice, canonically sorted: measured 3e-8..1.6e-6 of the grid size; "
             "the midpoint t = 0.5 breakage fails it (kept test)",
             params=p | {"slice": 0.13}, size=_SMALL, what="buffer") for name, p in CASES.items()]
    + list(VIEW_CHECKS)
)
