"""The acceleration demo: every structure against brute force, the counters, the SAH, the k-d tree's
coordinate cycling, and the GPU checks seen to fail for planted traversal bugs."""

from __future__ import annotations

import numpy as np
import pytest

from demos.acceleration import DEMO, KINDS, KINDS_2D, build, build_2d, sah_curve, scene_triangles, segments_2d
from demos.acceleration.primitives import bounds
from demos.acceleration.trees import ALL_AXES, C_TRAV, MAX_LEAF, tree_sah
from viewer.check_run import run_check
from viewer.rays import nearest_hit

CHECKS = {c.name: c for c in DEMO.checks}


def _random_scene(seed: int, n: int = 150) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    centre = np.where(rng.random((n, 1, 1)) < 0.6, rng.normal(scale=0.3, size=(n, 1, 3)),
                      rng.uniform(-1, 1, size=(n, 1, 3)))
    tri = centre + rng.normal(scale=0.08, size=(n, 3, 3))
    o = rng.uniform(-1.6, 1.6, size=(600, 3))
    d = rng.normal(size=(600, 3))
    return tri, o, d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("kind", [*KINDS, "brute_force"])
@pytest.mark.parametrize("seed", [0, 1])
def test_every_structure_finds_the_brute_force_hits(kind, seed):
    tri, o, d = _random_scene(seed)
    ref = nearest_hit(o, d, tri, 0.0)
    s = build(kind, tri, resolution=5 if kind == "grid" else 2 if kind == "hybrid" else None)
    h = s.intersect(o, d)
    assert ref.hit.any() and (~ref.hit).any()
    np.testing.assert_array_equal(h.triangle, ref.triangle)
    np.testing.assert_allclose(h.t[ref.hit], ref.t[ref.hit], rtol=1e-12)
    assert np.all(np.isinf(h.t[~ref.hit]))
    if kind == "brute_force":
        assert np.all(h.nodes_visited == 1) and np.all(h.primitive_tests == len(tri))
    else:
        assert h.primitive_tests.mean() < 0.5 * len(tri)  # the point of the structure


@pytest.mark.parametrize("kind", KINDS_2D)
def test_every_2d_structure_finds_the_brute_force_hits(kind):
    seg = segments_2d(5, 80)
    rng = np.random.default_rng(2)
    o = rng.uniform(0, 1, size=(800, 2))
    a = rng.uniform(-np.pi, np.pi, 800)
    d = np.stack([np.cos(a), np.sin(a)], axis=1)
    ref = build_2d("brute_force", seg).intersect(o, d)
    h = build_2d(kind, seg).intersect(o, d)
    assert (ref.triangle >= 0).mean() > 0.2
    np.testing.assert_array_equal(h.triangle, ref.triangle)
    np.testing.assert_allclose(h.t[ref.triangle >= 0], ref.t[ref.triangle >= 0], rtol=1e-12)


def test_shadow_ray_ranges_are_honoured():
    tri, o, d = _random_scene(3)
    ref = nearest_hit(o, d, tri, 0.2, 0.9)
    h = build("bvh_sah", tri).intersect(o, d, 0.2, 0.9)
    np.testing.assert_array_equal(h.triangle, ref.triangle)


@pytest.mark.parametrize("kind", ["octree", "kdtree", "bvh_median", "bvh_sah", "hybrid", "grid"])
def test_counters_are_the_logged_visits_and_tests(kind):
    """nodes_visited counts nodes popped and box-tested (and cells entered); primitive_tests every test."""
    tri, o, d = _random_scene(4, 80)
    s = build(kind, tri, resolution=4 if kind == "grid" else 2 if kind == "hybrid" else None)
    w = s.walk(o[:40], d[:40], log=True)
    for r in range(40):
        ev = [e for e in w.events if e[1] == r]
        assert w.nodes_visited[r] == sum(e[0] in ("node", "cell") for e in ev)
        assert w.primitive_tests[r] == sum(e[0] == "test" for e in ev)


def test_a_ray_that_misses_the_root_costs_one_node_and_no_test():
    tri, _, _ = _random_scene(5)
    o, d = np.array([[5.0, 5.0, 5.0]]), np.array([[1.0, 0.0, 0.0]])
    for kind in ("octree", "kdtree", "bvh_median", "bvh_sah"):
        h = build(kind, tri).intersect(o, d)
        assert (h.triangle[0], h.nodes_visited[0], h.primitive_tests[0]) == (-1, 1, 0), kind
    assert build("grid", tri).intersect(o, d).nodes_visited[0] == 0  # it never enters a cell


def test_bvh_leaves_partition_the_primitives():
    tri, _, _ = _random_scene(6, 300)
    lo, hi, _ = bounds(tri)
    for kind in ("bvh_median", "bvh_sah"):
        t = build(kind, tri).tree
        assert np.array_equal(np.sort(t.items), np.arange(len(tri)))  # each exactly once
        assert t.count[t.leaf].max() <= MAX_LEAF
        for k in np.flatnonzero(t.leaf):
            ids = t.items[t.first[k]:t.first[k] - t.code[k] - 1]
            assert np.all(lo[ids] >= t.lo[k]) and np.all(hi[ids] <= t.hi[k])


def test_sah_curve_finds_the_gap_between_two_clusters():
    rng = np.random.default_rng(7)
    cen = np.concatenate([rng.uniform(0.0, 0.2, (20, 2)), rng.uniform(0.8, 1.0, (20, 2))])
    lo, hi = cen - 0.01, cen + 0.01
    x, cost, _ = sah_curve(lo, hi, cen, 0)
    best = x[np.argmin(cost)]
    assert 0.2 <= best <= 0.8
    # two children each about a fifth of the parent's perimeter: C = C_trav + 2 · 20 · 0.2-ish
    assert cost.min() < C_TRAV + 0.5 * 40


def test_sah_bvh_is_cheaper_than_median_bvh():
    for tri in (_random_scene(8, 400)[0], scene_triangles("airplane")):
        assert build("bvh_sah", tri).sah_cost() < build("bvh_median", tri).sah_cost()
    one = build("brute_force", _random_scene(8)[0])
    assert one.sah_cost() == 150 and tree_sah(one.tree) == 150


def test_kdtree_cycles_the_coordinates_and_cuts_at_the_median():
    seg = segments_2d(3, 60)
    _, _, cen = bounds(seg)
    tree = build_2d("kdtree", seg).tree
    assert tree.splits
    for sp in tree.splits:
        assert sp.axis == sp.depth % 2
        k = sp.node
        inside = np.all((bounds(seg)[0] <= tree.hi[k]) & (bounds(seg)[1] >= tree.lo[k]), axis=1)
        assert sp.count == inside.sum()
    root = tree.splits[0]
    assert root.position[0] == pytest.approx(np.median(cen[:, 0]), abs=1e-6)
    tri_tree = build("kdtree", _random_scene(9, 200)[0]).tree
    assert [sp.axis for sp in tri_tree.splits[:7]] == [0, 1, 1, 2, 2, 2, 2]


def test_octree_children_split_every_axis_at_the_centre():
    t = build("octree", _random_scene(10, 200)[0]).tree
    k = 0
    assert t.code[k] == ALL_AXES
    mid = 0.5 * (t.lo[k] + t.hi[k])
    for c in range(8):
        child = t.first[k] + c
        upper = np.array([(c >> j) & 1 for j in range(3)], dtype=bool)
        np.testing.assert_allclose(np.where(upper, t.lo[child], t.hi[child]), mid, atol=1e-6)


def test_mouse_hooks_return_updates():
    demo = DEMO.__new__(DEMO)  # the hooks need no GL
    demo.values = DEMO.schema.defaults()
    up = demo.mouse_press(200, 300, 0, (1280, 720))
    assert set(up) == {"ray_origin", "show_ray", "build_step"}
    assert "ray_angle" in demo.mouse_press(400, 200, 1, (1280, 720))
    assert demo.mouse_press(1200, 700, 0, (1280, 720)) is None
    demo.values = DEMO.schema.defaults().with_(view="3d")
    assert demo.mouse_press(200, 300, 0, (1280, 720)) is None


BUGS = {  # file under shaders/, old, new, checks that fail
    "wrong_child_order": ("acceleration/traverse.glsl", "int near = d[code] < 0.0 ? 1 : 0;",
                          "int near = d[code] < 0.0 ? 0 : 1;",
                          ["bvh_sah_counters", "bvh_median_counters", "kdtree_counters"]),
    "skipped_near_child": ("acceleration/traverse.glsl", "            PUSH(first + near);\n", "",
                           ["bvh_sah_ids_equal_cpu", "bvh_sah_shadows"]),
    # the slab test the trees' boxes and the grids' clip share (common/dda.glsl: box_range)
    "strict_box_test": ("common/dda.glsl", "    return t0 <= t1;", "    return t0 < t1;", ["bvh_sah_ids_equal_cpu"]),
}


@pytest.mark.parametrize("bug", sorted(BUGS))
def test_planted_traversal_bugs_fail_the_checks(ctx, broken_shaders, tmp_path, bug):
    path, old, new, names = BUGS[bug]
    lib = broken_shaders.edit(path, old, new)
    for name in names:
        r = run_check(ctx, DEMO, CHECKS[name], lib, artifacts=tmp_path / "art")
        assert not r.passed and not r.error, (bug, name, r.value, r.error)
        assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}


def test_octree_child_order_is_checked_from_a_camera_where_d_x_and_d_z_differ_in_sign(ctx, shaders, broken_shaders):
    """The octree's near-first mask with d_z's bit also setting x's: the starting camera and the one from
    behind (d_x, d_z of one sign) cannot see it (`cglab mutate acceleration` let it survive); the declared
    ``octree_counters_mixed_signs`` (yaw 305°: d_x > 0 > d_z) does."""
    check = next(c for c in DEMO.checks if c.name == "octree_counters_mixed_signs")
    assert run_check(ctx, DEMO, check, shaders).passed
    lib = broken_shaders.edit("acceleration/traverse.glsl", "(d.z < 0.0 ? 4 : 0)", "(d.z < 0.0 ? 5 : 0)")
    r = run_check(ctx, DEMO, check, lib)
    assert not r.passed and not r.error, (r.value, r.error)


def test_no_labels_leaves_the_words_out_of_both_views(ctx, shaders):
    from demos.acceleration.overlay import TEXT
    from viewer.registry import Registry
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, Registry().load("acceleration"), shaders)
    try:
        for view in ("2d", "3d"):
            inst.demo.values = inst.demo.values.with_(view=view)
            words = render_image(ctx, inst.demo, (640, 400), labels=True)
            bare = render_image(ctx, inst.demo, (640, 400), labels=False)
            is_text = np.all(np.abs(words.astype(int) - TEXT[:3]) <= 2, axis=-1)
            assert is_text.sum() > 50, f"{view}: the words are drawn with labels on"
            assert not np.all(np.abs(bare.astype(int) - TEXT[:3]) <= 2, axis=-1).any(), f"{view}: words left in"
    finally:
        inst.release()
