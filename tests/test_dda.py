"""shaders/common/dda.glsl: the one 3D-DDA (Amanatides & Woo) that three demos walk their grids with —
ray_tracing's uniform grid, acceleration's grids and grids of trees, transfer_function's macro cells.
A bug planted there must be seen by the declared checks of all three."""

from __future__ import annotations

import pytest

from viewer.check_run import run_check
from viewer.paths import SHADER_ROOT
from viewer.registry import Registry

DDA = "common/dda.glsl"
INCLUDERS = ("ray_tracing/intersect.glsl", "acceleration/traverse.glsl", "transfer_function/skip.glsl")
#: t_delta,a = s_a / |d_a| written without the absolute value: along an axis the ray runs down, t_max,a
#: then shrinks at every step, so the walk keeps stepping that axis and leaves the grid early
NO_ABS = ("w.tdelta[a] = size[a] / abs(d[a]);", "w.tdelta[a] = size[a] / d[a];")
#: per demo, declared checks that compare the GPU's walk with its CPU twin (each was seen to fail)
FAILING = {
    "ray_tracing": ["grid_equals_brute_force", "triangle_tests_grid"],
    "acceleration": ["grid_ids_equal_cpu", "hybrid_counters"],
    "transfer_function": ["gpu_skipped_cells_equal_cpu"],
}


def test_the_three_walks_include_the_one_dda():
    for name in INCLUDERS:
        text = (SHADER_ROOT / name).read_text(encoding="utf-8")
        assert f'#include "{DDA}"' in text, name
    lines = (SHADER_ROOT / DDA).read_text(encoding="utf-8").splitlines()
    assert not [x for x in lines if x.lstrip().startswith("uniform")], "the walk takes the grid as arguments"


@pytest.fixture(scope="module")
def registry():
    return Registry()


@pytest.mark.parametrize("demo", sorted(FAILING))
def test_a_bug_in_the_shared_walk_fails_the_checks_of_every_demo(ctx, broken_shaders, registry, demo):
    lib = broken_shaders.edit(DDA, *NO_ABS)
    cls = registry.load(demo)
    checks = {c.name: c for c in cls.checks}
    for name in FAILING[demo]:
        r = run_check(ctx, cls, checks[name], lib)
        assert not r.passed and not r.error, (demo, name, r.value, r.error)
