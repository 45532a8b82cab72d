"""The ray-tracing demo: its CPU references on hand-made cases, the grid, the watertight test on the GPU
(rays aimed at shared edges: none slips through), and checks that fail on broken GLSL."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from test_rays import blocker_shadow_rays, icosphere_edge_rays  # tests/ is on sys.path under pytest

from demos.ray_tracing import (
    DEMO,
    Material,
    build_grid,
    build_scene,
    grid_nearest_hit,
    phong,
    pixel_ray,
    ray_path,
    trace,
)
from demos.ray_tracing.checks import check_camera
from demos.ray_tracing.demo import TABLE_WIDTH, table_texture_data
from demos.ray_tracing.edges import EDGE, MIDPOINT, VERTEX, aim_at_edges, leak_labels, mesh_topology
from demos.ray_tracing.reference import EDGE_EPS, primary_hits
from demos.ray_tracing.scene import scene_topology
from viewer.check_run import run_check
from viewer.rays import METHODS, generate_rays, nearest_hit
from viewer.render import instantiate, render_image
from viewer.shaders import ShaderLibrary
from viewer.transforms import frustum_from_fov, look_at, perspective

CHECKS = {c.name: c for c in DEMO.checks}


def _random_rays(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    o = rng.uniform([-4, 0.05, -4], [4, 3, 4], size=(n, 3))
    d = rng.normal(size=(n, 3))
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("res", [1, 4, 8, 19])
def test_grid_walk_gives_the_linear_search_answer_with_fewer_tests(res):
    scene = build_scene()
    grid = build_grid(scene.corners, res)
    o, d = _random_rays(3000, res)
    t, tri, tests, cells = grid_nearest_hit(grid, scene.corners, o, d, 1e-4)
    ref = nearest_hit(o, d, scene.corners, 1e-4)
    assert ref.hit.any() and (~ref.hit).any()
    np.testing.assert_array_equal(tri, ref.triangle)
    np.testing.assert_allclose(t[ref.hit], ref.t[ref.hit], rtol=1e-12)
    assert cells.max() <= grid.res.sum() + 1
    if res >= 4:
        assert tests.mean() < 0.3 * scene.count


def test_grid_bins_every_triangle_into_the_cells_its_box_overlaps():
    scene = build_scene()
    grid = build_grid(scene.corners, 8)
    assert tuple(grid.res) == (8, 3, 8)
    assert grid.count.sum() == len(grid.items) and grid.first[-1] + grid.count[-1] == len(grid.items)
    # every triangle appears at least once, and the ids in a cell ascend
    assert set(grid.items.tolist()) == set(range(scene.count))
    for c in np.flatnonzero(grid.count > 1)[:50]:
        ids = grid.items[grid.first[c]:grid.first[c] + grid.count[c]]
        assert np.all(np.diff(ids) > 0)


def test_phong_on_a_hand_made_point():
    n = np.array([[0.0, 1.0, 0.0]])
    light = np.array([[0.0, 0.6, 0.8]])
    eye = np.array([[0.0, 0.6, -0.8]])  # exactly the mirror direction of L: R·E = 1
    mat = Material(ambient=0.1, specular=0.5, shininess=10.0)
    c = np.array([[0.5, 0.5, 0.5]])
    np.testing.assert_allclose(phong(c, n, light, eye, np.array([1.0]), mat), 0.05 + 0.5 * 0.6 + 0.5)
    np.testing.assert_allclose(phong(c, n, light, eye, np.array([0.0]), mat), 0.05)  # in shadow: ambient only


def test_pixel_ray_is_the_generated_ray_of_that_pixel():
    size = (12, 8)
    view = look_at((3.0, 2.0, 6.0), (0.0, 0.5, 0.0), (0.0, 1.0, 0.0))
    proj = perspective(*frustum_from_fov(45.0, 1.5, 0.05), 0.05, 100.0)
    eye, d = generate_rays(view, proj, size)
    for px in [(0, 0), (11, 7), (5, 2)]:
        o, dd = pixel_ray(view, proj, size, px)
        np.testing.assert_allclose(o, eye, atol=1e-12)
        np.testing.assert_allclose(dd, d[px[1], px[0]], atol=1e-12)


def test_ray_path_and_trace_agree_on_what_a_mirror_pixel_does():
    scene = build_scene()
    v = DEMO.schema.defaults()
    cam = DEMO.new_camera()
    size = (96, 54)
    view, proj = cam.view(), cam.projection(size[0] / size[1])
    px = (int(0.3 * size[0]), int(0.3 * size[1]))  # the default probe: the back mirror
    kinds = [k for k, _, _ in ray_path(scene, *pixel_ray(view, proj, size, px), v.light_position, 1, True)]
    assert kinds[0] == "primary" and "reflected" in kinds and kinds[-1].startswith("shadow")
    mat = Material()
    one = trace(scene, view, proj, size, v.light_position, 1, True, mat)["image"]
    zero = trace(scene, view, proj, size, v.light_position, 0, True, mat)["image"]
    assert np.abs(one[px[1], px[0]] - zero[px[1], px[0]]).max() > 0.05  # the mirror now shows something
    unlit = trace(scene, view, proj, size, (0.0, -5.0, 0.0), 0, True, mat)["image"]  # light under the ground
    assert unlit.mean() < zero.mean()


def test_table_texture_packs_rows():
    data, size = table_texture_data(np.arange(2 * 1500).reshape(1500, 2), 2)
    assert size == (TABLE_WIDTH, 2) and data.shape == (2 * TABLE_WIDTH, 2)
    assert data[1499].tolist() == [2998.0, 2999.0] and data[1500:].sum() == 0


def test_import_is_light():
    code = ("import sys, demos.ray_tracing as d; assert d.DEMO.id == 'ray_tracing'; "
            "bad = [m for m in ('viewer.context', 'viewer.raster', 'scipy', 'trimesh', 'pyvista', 'PIL') "
            "if m in sys.modules]; assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_stories_validate_and_every_mode_renders(ctx, shaders):
    for story in DEMO.stories.values():
        for step in story.steps:
            DEMO.validate(DEMO.schema.defaults().with_(**step.params))
    inst = instantiate(ctx, DEMO, shaders)
    try:
        images = {}
        for show in ("shaded", "normals", "depth", "triangle_tests", "triangle_id", "edge_rays"):
            inst.demo.values = DEMO.schema.defaults().with_(show=show)
            images[show] = render_image(ctx, inst.demo, (64, 36))
            assert images[show].std() > 5, show
        assert len({im.tobytes() for im in images.values()}) == 6
    finally:
        inst.release()


def test_changing_the_grid_does_not_leak_gl_objects(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        render_image(ctx, inst.demo, (48, 32))
        count = len(inst.gl)
        for res in (1, 32, 5):
            inst.demo.values = inst.demo.values.with_(grid_res=res)
            render_image(ctx, inst.demo, (48, 32))
            assert int(inst.demo.grid.res[0]) == res
        assert len(inst.gl) == count
    finally:
        inst.release()
    assert len(inst.gl) == 0


def test_right_click_probes_a_pixel_and_left_click_stays_with_the_camera(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        assert inst.demo.mouse_press(10, 10, 0, (100, 50)) is None
        update = inst.demo.mouse_press(25, 40, 1, (100, 50))
        assert set(update) == {"probe"} and update["probe"] == pytest.approx((0.25, 0.8))
        assert inst.demo.values.probe == pytest.approx((0.3, 0.3))  # hooks return updates, never write values
    finally:
        inst.release()


def _break(root, name: str, old: str, new: str) -> ShaderLibrary:
    return root.edit(f"ray_tracing/{name}", old, new)


@pytest.mark.parametrize("method, old, new", [
    ("watertight", "b1 = v * inv;\n    b2 = w * inv;", "b1 = w * inv;\n    b2 = v * inv;"),
    ("moller_trumbore", "b1 = dot(s1, s) * inv;\n    b2 = dot(s2, d) * inv;",
     "b1 = dot(s2, d) * inv;\n    b2 = dot(s1, s) * inv;"),
])
def test_checks_fail_when_the_barycentrics_are_swapped(ctx, broken_shaders, tmp_path, method, old, new):
    """b1 and b2 swapped: the hit test is symmetric, so ids and t stay right — only the barycentric check sees it."""
    lib = _break(broken_shaders, "triangle.glsl", old, new)
    suffix = "" if method == "watertight" else "_moller_trumbore"
    r = run_check(ctx, DEMO, CHECKS["barycentrics" + suffix], lib, artifacts=tmp_path / "art")
    assert not r.passed and not r.error and r.value > 0.3, r
    assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}
    ids = "triangle_ids_brute_force" if not suffix else "triangle_ids" + suffix
    assert run_check(ctx, DEMO, CHECKS[ids], lib).passed


def test_moller_trumbore_checks_fail_when_its_hit_test_is_loose(ctx, broken_shaders):
    lib = _break(broken_shaders, "triangle.glsl", "b1 + b2 <= 1.0;", "b1 + b2 <= 1.02;")
    r = run_check(ctx, DEMO, CHECKS["triangle_ids_moller_trumbore"], lib)
    assert not r.passed and not r.error, r
    assert run_check(ctx, DEMO, CHECKS["triangle_ids_grid"], lib).passed  # the watertight program is untouched


def test_checks_fail_when_the_reflection_is_wrong(ctx, broken_shaders):
    lib = _break(broken_shaders, "trace.frag", "d = d - 2.0 * dot(d, n) * n;", "d = d + 2.0 * dot(d, n) * n;")
    r = run_check(ctx, DEMO, CHECKS["shaded_shadows_1_bounce"], lib)
    assert not r.passed and not r.error and r.value > 0.05, r


def test_checks_fail_when_the_dda_steps_wrongly(ctx, broken_shaders):
    lib = broken_shaders.edit("common/dda.glsl", "w.tmax[axis] += w.tdelta[axis];",
                              "w.tmax[axis] += 0.5 * w.tdelta[axis];")  # the walk intersect.glsl includes
    for name in ("grid_equals_brute_force", "triangle_tests_grid"):
        r = run_check(ctx, DEMO, CHECKS[name], lib)
        assert not r.passed and not r.error, (name, r)


def test_a_walk_bound_too_short_is_checked_by_grazing_rays(ctx, shaders, broken_shaders):
    """The DDA's loop bound r_x + r_y + r_z + 3 written r_x - r_y + r_z + 3: only a ray that crosses more
    cells than that before its hit is cut short; the declared ``view_triangle_id_grazing`` (a 32-cell grid
    seen 2° above the ground) has such rays (`cglab mutate ray_tracing` let the bug survive before it)."""
    check = next(c for c in DEMO.checks if c.name == "view_triangle_id_grazing")
    assert run_check(ctx, DEMO, check, shaders).passed
    lib = _break(broken_shaders, "intersect.glsl", "u_grid_res.x + u_grid_res.y + u_grid_res.z + 3",
                 "u_grid_res.x - u_grid_res.y + u_grid_res.z + 3")
    r = run_check(ctx, DEMO, check, lib)
    assert not r.passed and not r.error, (r.value, r.error)


def test_grid_cost_check_fails_when_the_grid_is_ignored(ctx, broken_shaders):
    lib = _break(broken_shaders, "intersect.glsl", "bool grid = u_use_grid == 1;", "bool grid = false;")
    r = run_check(ctx, DEMO, CHECKS["grid_saves_tests"], lib)
    assert not r.passed and r.value > 0.9, r


def test_inert_parameters_are_declared_and_change_no_pixel(ctx, shaders):
    defaults = DEMO.schema.defaults()
    cases = [(defaults.with_(show="normals"), {"ambient": 0.5, "specular": 1.5, "shininess": 5.0,
                                               "mirror_reflectance": 0.2}),
             (defaults.with_(bounces=0), {"mirror_reflectance": 0.1}),
             (defaults.with_(use_grid=False), {"grid_res": 3}),
             (defaults.with_(show_rays=False), {"probe": (0.7, 0.6)})]
    inst = instantiate(ctx, DEMO, shaders)
    try:
        for base, change in cases:
            assert set(change) <= set(DEMO.schema.inactive(base)), change
            inst.demo.values = base
            a = render_image(ctx, inst.demo, (64, 36))
            inst.demo.values = base.with_(**change)
            assert np.array_equal(a, render_image(ctx, inst.demo, (64, 36))), change
    finally:
        inst.release()


# --- watertight ray–triangle intersection (issue 11) ----------------------------------------------

def test_topology_of_the_scene():
    scene = build_scene()
    topo = scene_topology()
    names = dict(zip(scene.names, scene.object_ranges, strict=True))
    first, count = names["red box"]
    assert (topo.neighbour[first:first + count] >= 0).all() and (topo.fan[first:first + count, :, 0] >= 0).all()
    first, count = names["ground"]
    assert (topo.neighbour[first:first + count] < 0).sum() == 4 * 6  # the border of the 6×6 cells
    i = np.arange(len(scene.corners))[:, None]
    nb = topo.neighbour
    assert (nb[nb >= 0] != np.broadcast_to(i, nb.shape)[nb >= 0]).all()
    assert all(int(k) in topo.neighbour[int(j)] for k, row in enumerate(nb) for j in row if j >= 0)  # symmetric
    two = mesh_topology(np.array([[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]], float))
    assert two.neighbour.tolist() == [[-1, -1, 1], [0, -1, -1]] and (two.fan < 0).all()  # open: no closed fan


def test_edge_aimed_rays_go_through_shared_edges_and_only_moller_trumbore_lets_them_through():
    """The edge view on the CPU in float64: each pixel's ray re-aimed at a point of a shared edge of the
    triangle it saw (an edge point, a midpoint or a vertex); watertight stops every one there."""
    scene, topo = build_scene(), scene_topology()
    size = (96, 72)
    view, proj = check_camera(size)
    prim = primary_hits(scene, view, proj, size)
    eye, d = generate_rays(view, proj, size)
    d = d.reshape(-1, 3)
    seen = prim["hit"].ravel()
    points = eye + np.where(seen, prim["t"].ravel(), 0.0)[:, None] * d
    aim = aim_at_edges(scene.corners, topo, eye, points, prim["triangle"].ravel(), d)
    kinds = np.bincount(aim.kind, minlength=4)
    assert kinds[EDGE] > 1000 and kinds[MIDPOINT] > 500 and kinds[VERTEX] > 100, kinds  # 2573, 1120, 169
    assert (aim.kind[~seen] == 0).all()
    a = aim.kind > 0
    np.testing.assert_allclose(eye + aim.distance[a, None] * aim.direction[a], aim.target[a], atol=1e-12)
    # every target is on an edge of the triangle the pixel saw, and that edge has a neighbour
    tri = scene.corners[prim["triangle"].ravel()[a]]
    q = aim.target[a]
    on_edge = []
    for k in range(3):
        p0, p1 = tri[:, k], tri[:, (k + 1) % 3]
        s = np.clip(np.sum((q - p0) * (p1 - p0), axis=1) / np.sum((p1 - p0) ** 2, axis=1), 0, 1)
        close = np.linalg.norm(p0 + s[:, None] * (p1 - p0) - q, axis=1) < 1e-12
        on_edge.append(close & (topo.neighbour[prim["triangle"].ravel()[a], k] >= 0))
    assert np.any(on_edge, axis=0).all()
    o = np.broadcast_to(eye, d.shape)
    leaks = {m: leak_labels(*_hit_t(nearest_hit(o, aim.direction, scene.corners, 0.0, method=m)), aim.distance)
             for m in METHODS}
    assert (leaks["watertight"][a] == 1).all()
    assert (leaks["moller_trumbore"][a] >= 2).sum() > 40  # measured 7.3 % of the aimed rays
    assert (leaks["watertight"][~a] == 0).all()


def _hit_t(h):
    return h.hit, h.t


def test_gpu_watertight_on_rays_aimed_at_the_icospheres_edges(ctx, shaders):
    """The 2,000 rays of tests/test_rays.py on the GPU (float32): none misses the front face with the
    watertight test, as on the CPU; the GPU stops on one of the triangles at the point; Möller–Trumbore
    in float32 lets about 1 in 10 through."""
    corners, o, d, dist, kind, incident = icosphere_edge_rays()
    inst = instantiate(ctx, DEMO, shaders)
    try:
        gpu = inst.demo.cast(o, d, corners=corners, distance=dist)
        gpu_mt = inst.demo.cast(o, d, corners=corners, distance=dist, method="moller_trumbore")
    finally:
        inst.release()
    cpu = nearest_hit(o, d, corners)
    cpu_labels = leak_labels(cpu.hit, cpu.t, dist)
    assert (gpu["label"] == 1).all() and np.array_equal(gpu["label"], cpu_labels)
    assert (gpu["triangle"][:, None] == incident).any(axis=1).all()
    np.testing.assert_allclose(gpu["t"], cpu.t, rtol=2e-6)
    leaks = gpu_mt["label"] >= 2
    assert 100 < leaks.sum() < 300 and all(leaks[kind == k].sum() > 20 for k in range(3))  # measured 196


def test_gpu_hits_elsewhere_are_the_same_with_either_test(ctx, shaders):
    """Random rays through the scene (the grid on): the watertight and Möller–Trumbore shaders pick the same
    triangle wherever no edge is within EDGE_EPS, with t equal to float32 rounding, and agree with the CPU."""
    scene = build_scene()
    o, d = _random_rays(4000, 21)
    # a ray from inside a box or tetrahedron meets its bottom and the ground at the same t (coplanar faces,
    # either may win): those are not edge cases, leave them out
    inside = np.zeros(len(o), dtype=bool)
    for name, (first, count) in zip(scene.names, scene.object_ranges, strict=True):
        if name not in ("ground", "back mirror", "side mirror"):
            p = scene.corners[first:first + count].reshape(-1, 3)
            inside |= ((o >= p.min(axis=0)) & (o <= p.max(axis=0))).all(axis=1)
    o, d = o[~inside], d[~inside]
    cpu = nearest_hit(o, d, scene.corners, 0.0, margins=True)
    clear = cpu.margin > EDGE_EPS
    inst = instantiate(ctx, DEMO, shaders)
    try:
        wt, mt = (inst.demo.cast(o, d, method=m) for m in METHODS)
    finally:
        inst.release()
    assert cpu.hit.sum() > 800 and clear.mean() > 0.95
    np.testing.assert_array_equal(wt["triangle"][clear], mt["triangle"][clear])
    np.testing.assert_array_equal(wt["triangle"][clear], cpu.triangle[clear])
    h = clear & cpu.hit
    np.testing.assert_allclose(wt["t"][h], mt["t"][h], rtol=1e-5, atol=1e-5)


def test_gpu_shadow_rays_through_shared_edges_stay_blocked(ctx, shaders):
    """The shader's nearest_hit (which trace.frag's shadow rays call) with t in (T_MIN, |light - p|)."""
    blocker, p, ldir, dist, _ = blocker_shadow_rays()
    inst = instantiate(ctx, DEMO, shaders)
    try:
        lit = {m: int((inst.demo.cast(p, ldir, corners=blocker, t_min=1e-4, t_max=dist, method=m)["triangle"] < 0)
                      .sum()) for m in METHODS}
    finally:
        inst.release()
    assert lit["watertight"] == 0 and lit["moller_trumbore"] > 20, lit


def test_the_shaders_exact_tie_break_is_exact(ctx, shaders, broken_shaders):
    """triangle.glsl (included by intersect.glsl) settles an edge function whose two float products round
    to the same number with integer arithmetic (GLSL 3.30 has no double): the declared exact_tie_signs
    gives it inputs that tie (both signs) and passes; k from e_a - e_b instead of e_a + e_b fails it (it
    survived `cglab mutate ray_tracing` while only this test's own probe reached the function)."""
    from demos.ray_tracing.ties import tie_inputs

    a, b, c, d = tie_inputs().T
    tie = (a * b) == (c * d)
    exact = np.sign(a.astype(np.float64) * b - c.astype(np.float64) * d)
    n = len(a)
    assert tie.sum() > n // 4 and (exact[tie] > 0).sum() > n // 16 and (exact[tie] < 0).sum() > n // 16
    check = CHECKS["exact_tie_signs"]
    assert run_check(ctx, DEMO, check, shaders).passed
    lib = _break(broken_shaders, "triangle.glsl", "int k = int(e.x + e.y)", "int k = int(e.x - e.y)")
    r = run_check(ctx, DEMO, check, lib)
    assert not r.passed and not r.error, (r.value, r.error)


def test_edge_checks_fail_when_the_shader_leaks(ctx, broken_shaders):
    """Two ways to lose watertightness: always Möller–Trumbore, or a tie of the rounded products counted
    as outside (both neighbours then say "outside"): the edge checks see both."""
    for name_, old, new in (("intersect.glsl", "bool inside = watertight(r, id, t, b1, b2);",
                             "bool inside = moller_trumbore(r.o, r.d, id, t, b1, b2);"),
                            ("triangle.glsl", "return p > q ? 1 : p < q ? -1 : 0;", "return p > q ? 1 : -1;")):
        lib = _break(broken_shaders, name_, old, new)
        for name in ("edge_rays_watertight_no_leaks", "edge_rays_gpu_equals_cpu"):
            r = run_check(ctx, DEMO, CHECKS[name], lib)
            assert not r.passed and not r.error, (new, name, r)
        broken_shaders.edit(f"ray_tracing/{name_}", new, old)
