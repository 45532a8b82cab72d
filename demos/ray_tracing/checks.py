"""The ray-tracing demo's declared checks and their CPU sides.

The GPU side computes from the parameters only (camera matrices, the triangle texture, the grid
textures built from the scene); the CPU sides are :mod:`demos.ray_tracing.reference` (linear
search in float64 with the ``intersection`` test, watertight by default) and :mod:`demos.ray_tracing.grid`
(the same 3D-DDA). The edge view's checks aim rays exactly at shared edges and vertices
(:mod:`demos.ray_tracing.edges`) and count those that slip through.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.ray_tracing.grid import build_grid, grid_nearest_hit
from demos.ray_tracing.reference import EDGE_EPS, Material, edge_ray_labels, primary_hits, trace
from demos.ray_tracing.scene import CAMERA, GROUND_CELLS, GROUND_HALF, build_scene, scene_topology
from demos.ray_tracing.ties import expected_edge_signs, gpu_edge_signs
from demos.ray_tracing.views import offset_frame, view_colors
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, ImageClose, ScalarAtLeast, ScalarAtMost
from viewer.params import Values
from viewer.rays import generate_rays, nearest_hit


def check_camera(size: tuple[int, int], camera: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The checks' camera (the demo's starting orbit camera, or ``camera``'s items): ``(view, projection)``."""
    cam = OrbitCamera(**(dict(camera) if camera else CAMERA))
    return cam.view(), cam.projection(size[0] / size[1])


#: a camera 0.7 from the ball's surface: primary rays must take hits from t = 0 on
CLOSE_UP = (("yaw", 35.0), ("pitch", 20.0), ("distance", 1.2), ("target", (0.1, 0.5, -0.6)))
#: straight from above: the whole ground, triangle 0 (behind the back mirror from the start) included
ABOVE = (("yaw", 35.0), ("pitch", 80.0), ("distance", 11.0), ("target", (0.0, 0.0, 0.0)))
#: 2° above the ground from 6 away: rays that cross many grid cells before their hit
GRAZING = (("yaw", 45.0), ("pitch", 2.0), ("distance", 6.0), ("target", (0.0, 0.0, 0.0)))


def material_of(values: Values) -> Material:
    return Material(values.ambient, values.specular, values.shininess, values.mirror_reflectance)


@lru_cache(maxsize=4)
def _primary(size: tuple[int, int], method: str, camera: tuple | None = None) -> dict[str, np.ndarray]:
    out = primary_hits(build_scene(), *check_camera(size, camera), size, method)
    for a in out.values():
        a.setflags(write=False)
    return out


def cpu_primary(size: tuple[int, int], method: str = "watertight", camera: tuple | None = None
                ) -> dict[str, np.ndarray]:
    """The primary hits of the check camera (cached): ``t, triangle, b1, b2, margin, hit`` ``(h, w)``."""
    return _primary(tuple(size), method, camera)


@lru_cache(maxsize=4)
def _traced(key: tuple[Any, ...], size: tuple[int, int], camera: tuple | None = None) -> dict[str, np.ndarray]:
    light, bounces, shadows, mat, method = key
    out = trace(build_scene(), *check_camera(size, camera), size, light, bounces, shadows, mat, method)
    for a in out.values():
        a.setflags(write=False)
    return out


def cpu_traced(values: Values, size: tuple[int, int], camera: tuple | None = None) -> dict[str, np.ndarray]:
    """The CPU ray tracer's ``image (h, w, 3)`` and ``fragile (h, w)`` for the check camera (cached)."""
    key = (tuple(values.light_position), int(values.bounces), bool(values.shadows), material_of(values),
           str(values.intersection))
    return _traced(key, tuple(size), camera)


def expected_ids(run: CheckRun) -> dict[str, np.ndarray]:
    """The triangle seen through every pixel centre (-1 for none), float64 linear search; pixels whose
    primary ray passes within ``EDGE_EPS`` (barycentric) of any triangle edge in front of its hit are
    ignored: there float32 and float64 may pick different sides of the edge."""
    p = cpu_primary(run.size, run.values.intersection)
    return {"image": p["triangle"], "ignore": p["margin"] < EDGE_EPS}


def expected_depth(run: CheckRun) -> dict[str, np.ndarray]:
    """The hit distance ``t`` of every primary ray (-1 on a miss), edge band ignored as for the ids."""
    p = cpu_primary(run.size, run.values.intersection)
    return {"image": p["t"], "ignore": p["margin"] < EDGE_EPS}


def expected_barycentrics(run: CheckRun) -> dict[str, np.ndarray]:
    """``(b1, b2)`` of every primary hit, ``(h, w, 2)`` (0 on a miss), edge band ignored as for the ids."""
    p = cpu_primary(run.size, run.values.intersection)
    b = np.where(p["hit"][..., None], np.stack([p["b1"], p["b2"]], axis=-1), 0.0)
    return {"image": b, "ignore": p["margin"] < EDGE_EPS}


def expected_shaded(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU ray tracer's image as 8-bit RGB, ignoring pixels where any of its rays (primary, shadow,
    reflected) passes within ``EDGE_EPS`` of a triangle edge."""
    r = cpu_traced(run.values, run.size)
    img = (np.clip(r["image"], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    return {"image": img, "ignore": r["fragile"]}


def displayed_from(camera: tuple):
    """:func:`displayed_view` from ``camera``."""
    def actual(run: CheckRun) -> np.ndarray:
        return offset_frame(run, OrbitCamera(**dict(camera)), show_rays=False, render_scale=1.0)
    return actual


def expected_from(camera: tuple):
    """:func:`expected_shaded` (shaded view) or the triangle-id colours from ``camera``."""
    def expected(run: CheckRun) -> dict[str, np.ndarray]:
        if run.values.show == "triangle_id":
            p = cpu_primary(run.size, run.values.intersection, camera)
            _, d = generate_rays(*check_camera(tuple(run.size), camera), tuple(run.size))
            col = view_colors("triangle_id", build_scene(), d.reshape(-1, 3), p["t"].reshape(-1),
                              p["triangle"].reshape(-1), np.zeros(3))
            return {"image": col.reshape(run.size[1], run.size[0], 3), "ignore": p["margin"] < EDGE_EPS}
        r = cpu_traced(run.values, run.size, camera)
        return {"image": (np.clip(r["image"], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8), "ignore": r["fragile"]}
    return expected


def expected_edge_view_of_gpu_labels(run: CheckRun) -> dict[str, np.ndarray]:
    """The edge view's colours of the GPU's own leak labels (Möller–Trumbore's leaks come from float32
    rounding, which the float64 CPU cannot predict): what the window must show for them."""
    v, size = run.values, tuple(run.size)
    p = cpu_primary(size, v.intersection)
    eye, d = generate_rays(*check_camera(size), size)
    labels = run.demo.gpu_edge_labels(run).reshape(-1)
    col = view_colors("edge_rays", build_scene(), d.reshape(-1, 3), p["t"].reshape(-1), p["triangle"].reshape(-1),
                      eye, None, labels)
    return {"image": col.reshape(size[1], size[0], 3), "ignore": p["margin"] < EDGE_EPS}


def expected_grid_tests(run: CheckRun) -> np.ndarray:
    """How many triangle tests each primary ray needs walking the grid (3D-DDA in float64), ``(h, w)`` int."""
    size = tuple(run.size)
    eye, d = generate_rays(*check_camera(size), size)
    scene = build_scene()
    grid = build_grid(scene.corners, int(run.values.grid_res))
    d = d.reshape(-1, 3)
    _, _, tests, _ = grid_nearest_hit(grid, scene.corners, np.broadcast_to(eye, d.shape), d, 0.0,
                                      method=run.values.intersection)
    return tests.reshape(size[1], size[0])


def expected_gpu_brute_force_ids(run: CheckRun) -> np.ndarray:
    """Grid on vs grid off: the GPU's own id image by linear search (the grid must not change it)."""
    return run.demo.gpu_triangle_ids(run, use_grid=False)


def expected_edge_labels(run: CheckRun) -> dict[str, np.ndarray]:
    """The edge view's labels on the CPU (:func:`demos.ray_tracing.reference.edge_ray_labels`, float64):
    the CPU's own primary hits aimed at shared edges, the same float32 rays traced in float64. Pixels
    whose primary ray passes within ``EDGE_EPS`` of an edge are ignored (GPU and CPU may aim them from
    different triangles, or one may not aim at all at a silhouette)."""
    size = tuple(run.size)
    p = cpu_primary(size)
    labels = edge_ray_labels(build_scene(), scene_topology(), *check_camera(size), size, p,
                             run.values.intersection)
    return {"image": labels, "ignore": p["margin"] < EDGE_EPS}


def displayed_view(run: CheckRun) -> np.ndarray:
    """The window's frame of the current ``show`` in an offset view, at full resolution and without the
    probe's rays (:func:`demos.ray_tracing.views.offset_frame`), ``(h, w, 3)`` uint8."""
    return offset_frame(run, show_rays=False, render_scale=1.0)


def expected_view(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU's colours of the same view (:func:`demos.ray_tracing.views.view_colors`) from its float64
    primary hits (the grid walk's tests for the tests view, :func:`expected_edge_labels` for the edge
    view), edge band ignored as for the ids."""
    v, size = run.values, tuple(run.size)
    p = cpu_primary(size, v.intersection)
    eye, d = generate_rays(*check_camera(size), size)
    tests = labels = None
    if v.show == "triangle_tests":
        tests = expected_grid_tests(run) if v.use_grid else np.full(size[::-1], build_scene().count)
    if v.show == "edge_rays":
        labels = expected_edge_labels(run)["image"]
    col = view_colors(v.show, build_scene(), d.reshape(-1, 3), p["t"].reshape(-1), p["triangle"].reshape(-1), eye,
                      None if tests is None else tests.reshape(-1), None if labels is None else labels.reshape(-1))
    return {"image": col.reshape(size[1], size[0], 3), "ignore": p["margin"] < EDGE_EPS}


@lru_cache(maxsize=1)
def exact_edge_rays() -> tuple[np.ndarray, np.ndarray]:
    """Rays straight down from y = 5 onto every vertex, edge midpoint and cell centre of the ground's
    unit cells that no object covers (all in float32 exactly: every edge function is an exact product of
    small integers and halves), and onto points beside the grid's box (outside its x or z slab):
    ``(origins, directions)``."""
    k = np.arange(2 * GROUND_CELLS + 1) * (GROUND_HALF / GROUND_CELLS) - GROUND_HALF
    x, z = np.meshgrid(np.append(k, [3.5, -3.25]), np.append(k, [3.5]))
    o = np.stack([x.ravel(), np.full(x.size, 5.0), z.ravel()], axis=1)
    d = np.tile([0.0, -1.0, 0.0], (len(o), 1))
    scene = build_scene()
    h = nearest_hit(o, d, scene.corners, 0.0)
    keep = h.triangle < scene.object_ranges[0][1]  # the ground, or nothing
    return o[keep], d[keep]


def gpu_exact_edge_hits(run: CheckRun) -> np.ndarray:
    """The shader's ``nearest_hit`` (grid as set) of :func:`exact_edge_rays`: ``(n, 3)`` int64 rows
    (triangle, round(1000 t), triangle tests)."""
    o, d = exact_edge_rays()
    r = run.demo.cast(o, d)
    return np.stack([r["triangle"], np.rint(1000 * r["t"]), r["tests"]], axis=1).astype(np.int64)


def expected_exact_edge_hits(run: CheckRun) -> np.ndarray:
    """The same rays in float64 (linear search; the grid walk for the tests): a ray through a shared edge
    or vertex hits every triangle there at the same t = 5, and the lowest index wins; the rays beside the
    grid's box make no test at all."""
    o, d = exact_edge_rays()
    scene = build_scene()
    h = nearest_hit(o, d, scene.corners, 0.0, method=run.values.intersection)
    if run.values.use_grid:
        _, _, tests, _ = grid_nearest_hit(build_grid(scene.corners, int(run.values.grid_res)), scene.corners, o, d,
                                          0.0, method=run.values.intersection)
    else:
        tests = np.full(len(o), scene.count)
    return np.stack([h.triangle, np.rint(1000 * np.where(h.hit, h.t, -1.0)), tests], axis=1).astype(np.int64)


def no_reference(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


SIZE = (160, 120)
BARY_TOL = 5e-3
_IDS = {"size": SIZE, "what": "labels"}

CHECKS = (
    Check("triangle_ids_grid", "gpu_triangle_ids", expected_ids, Agreement(0.999),
          "the GPU (float32, grid) and the CPU (float64, linear search), both with the watertight test, pick the "
          "same triangle at every pixel centre off the edge band (rays within 1e-4 barycentric of an edge: 11 of "
          "19,200 pixels set aside); measured 100 %. 0.1 % (19 px) is left for other drivers",
          params={"use_grid": True}, **_IDS),
    Check("triangle_ids_brute_force", "gpu_triangle_ids", expected_ids, Agreement(0.999),
          "as triangle_ids_grid with the shader's linear search over all 188 triangles: measured 100 %",
          params={"use_grid": False}, **_IDS),
    Check("triangle_ids_moller_trumbore", "gpu_triangle_ids", expected_ids, Agreement(0.999),
          "the lecture's Möller–Trumbore on both sides (the shader's other program, WATERTIGHT 0): measured "
          "100 % off the same 11-pixel band, as with the watertight test (the two differ only on rays through "
          "edges); accepting b1 + b2 <= 1.02 gives 97.5 %",
          params={"use_grid": True, "intersection": "moller_trumbore"}, **_IDS),
    Check("grid_equals_brute_force", "gpu_triangle_ids", expected_gpu_brute_force_ids, Agreement(1.0),
          "GPU grid vs GPU linear search: the grid changes which triangles are tested, never the answer "
          "(one loop, one call of the same test, ties to the lower index in both), so the id images must be "
          "identical; measured identical at grid_res 1, 3, 5, 8, 20, 32; a DDA that adds half of Δt gives 98 %",
          params={"use_grid": True, "grid_res": 5}, **_IDS),
    Check("hit_distance", "gpu_depth", expected_depth, ImageClose(tol=1e-3, max_fraction=0.0),
          "t of every primary ray in scene units (5.2 to 10 here): float32 ray generation and the watertight "
          "test differ from float64 by at most 2.1e-4 (measured, grazing ground; Möller–Trumbore: 2.1e-4 too); "
          "1e-3 is 1/70 of a pixel's footprint at t = 10, and no pixel off the edge band may exceed it",
          params={"use_grid": True}, size=SIZE, what="depth"),
    Check("barycentrics", "gpu_barycentrics", expected_barycentrics, ImageClose(tol=BARY_TOL, max_fraction=0.0),
          "(b1, b2) = (V, W)/det of every primary hit (watertight): measured at most 8.3e-4 from float64 (the "
          "ball's small triangles magnify the float32 error); 5e-3 for every pixel off the edge band; swapping "
          "b1 and b2 (which the hit test and the ids cannot see) puts 55 % of pixels over",
          params={"use_grid": True}, size=SIZE, what="buffer"),
    Check("barycentrics_moller_trumbore", "gpu_barycentrics", expected_barycentrics,
          ImageClose(tol=BARY_TOL, max_fraction=0.0),
          "as barycentrics with Möller–Trumbore's b1 = (s1·s)/det, b2 = (s2·d)/det: measured at most 8.1e-4; "
          "swapping them puts 55 % of pixels over",
          params={"use_grid": True, "intersection": "moller_trumbore"}, size=SIZE, what="buffer"),
    Check("shaded_shadows_1_bounce", displayed_view, expected_shaded, ImageClose(tol=2 / 255, max_fraction=0.001),
          "ambient + Lambert + Phong with shadow rays and one mirror bounce in 8 bits, every ray watertight: off "
          "the 16 pixels whose primary, shadow or reflected ray passes within 1e-4 of an edge, measured max error "
          "1/255 (rounding, 4 pixels) and 0 pixels over 2/255; 0.1 % (19 px) is left for other drivers; "
          "R = (N·L)N - L instead of 2(N·L)N - L moves highlights on 0.38 % and fails it",
          params={"bounces": 1, "shadows": True, "show": "shaded"}, size=SIZE),
    Check("shaded_3_bounces", displayed_view, expected_shaded, ImageClose(tol=2 / 255, max_fraction=0.001),
          "as shaded_shadows_1_bounce with rays bouncing up to three times between the two mirrors: measured "
          "max error 1/255 off the edge band (5 pixels); r = d + 2(d·n)n puts 13.5 % of pixels over",
          params={"bounces": 3, "shadows": True, "show": "shaded"}, size=SIZE),
    Check("view_triangle_id", displayed_view, expected_view, ImageClose(tol=0.5 / 255, max_fraction=0.001),
          "the triangle_id view as the window draws it (offset view): each pixel the label colour "
          "(floor(rgb/2) + 96)/255 of the CPU's nearest triangle, exact in 8 bits, or the background; "
          "measured identical off the edge band; 0.1 % (19 px) is left for other drivers",
          params={"show": "triangle_id"}, size=SIZE),
    Check("view_normals", displayed_view, expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the normals view, 0.5 + 0.5 N of the facing normal: float32 normals round within 1/255 (measured); "
          "0.1 % left for other drivers", params={"show": "normals"}, size=SIZE),
    Check("view_depth", displayed_view, expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the depth view, grey 0.1 + 0.9 (1 - (t - near)/(far - near)): t within 2e-4 of float64 moves the grey "
          "by < 1/255; 0.1 % left for other drivers", params={"show": "depth"}, size=SIZE),
    Check("view_triangle_tests", displayed_view, expected_view, ImageClose(tol=2 / 255, max_fraction=0.002),
          "the cost view with the 8-cell grid: heat(log(1 + tests)/log(1 + 188)) dimmed by the surface's "
          "relief, tests from the float64 3D-DDA: measured 0 pixels over; 0.2 % (38 px) is left for rays that "
          "pass within rounding of a cell's edge on other drivers — a walk that runs past the grid's last "
          "cell changes 0.47 %", params={"show": "triangle_tests", "use_grid": True}, size=SIZE),
    Check("view_edge_rays", displayed_view, expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the edge view with the watertight test: clay 0.3 + 0.6 |N·L| at full brightness where the aimed ray "
          "stopped at its point, 0.6 of it where not aimed (no leak colours: none leaks); labels identical "
          "to the CPU's off the edge band (edge_rays_gpu_equals_cpu), colours within 1/255",
          params={"show": "edge_rays", "intersection": "watertight"}, size=SIZE),
    Check("view_edge_rays_leaks", displayed_view, expected_edge_view_of_gpu_labels,
          ImageClose(tol=2 / 255, max_fraction=0.001),
          "the edge view with Möller–Trumbore as the window draws it: the rays that leak are magenta (through to "
          "the far side) or cyan (to nothing) by the GPU's own labels, the rest clay; measured within 1/255",
          params={"show": "edge_rays", "intersection": "moller_trumbore"}, size=SIZE),
    Check("shaded_close_up", displayed_from(CLOSE_UP), expected_from(CLOSE_UP),
          ImageClose(tol=2 / 255, max_fraction=0.001),
          "the shaded view from a camera 0.7 from the ball (a student who zooms in): primary rays take every hit "
          "from t = 0 on, as the CPU's; off the edge band within 1/255 (measured)",
          params={"bounces": 1, "shadows": True, "show": "shaded"}, size=SIZE),
    Check("shaded_from_above", displayed_from(ABOVE), expected_from(ABOVE),
          ImageClose(tol=2 / 255, max_fraction=0.0005),
          "the shaded view from above (pitch 80°): every ground triangle, with its shadows and both mirrors' tops; "
          "off the edge band within 1/255 (measured); 0.05 % (10 px) left for other drivers — triangle 0 "
          "(31 px here) shown as background must fail it",
          params={"bounces": 1, "shadows": True, "show": "shaded"}, size=SIZE),
    Check("view_triangle_id_from_above", displayed_from(ABOVE), expected_from(ABOVE),
          ImageClose(tol=0.5 / 255, max_fraction=0.0005),
          "the triangle_id view from above: every triangle's exact label colour, triangle 0 (id 0, a corner of the "
          "ground the starting camera cannot see; 31 px) included; 0.05 % (10 px) left for other drivers",
          params={"show": "triangle_id"}, size=SIZE),
    Check("view_triangle_id_grazing", displayed_from(GRAZING), expected_from(GRAZING),
          ImageClose(tol=0.5 / 255, max_fraction=0.0005),
          "grazing rays (2° above the ground) through a 32-cell grid: each walks up to the 3D-DDA's r_x + r_y + r_z "
          "+ 3 cells before its hit, so a walk cut short shows as wrong labels; 0.05 % left for other drivers",
          params={"show": "triangle_id", "use_grid": True, "grid_res": 32}, size=SIZE),
    Check("exact_tie_signs", gpu_edge_signs, expected_edge_signs, Agreement(1.0),
          "the watertight test's edge sign where the two float32 products tie: triangle.glsl's integer "
          "tie-break (exact_difference_sign) must give the exact sign of a b - c d, which float64 computes "
          "exactly, for 16,384 inputs built to tie (and the rounded comparison alone where they do not); "
          "exact arithmetic: every row must match",
          params={"intersection": "watertight"}, size=(256, 64), what="labels"),
    Check("exact_edge_hits_watertight", gpu_exact_edge_hits, expected_exact_edge_hits, Agreement(1.0),
          "rays straight down through the ground's shared vertices and edges, exact in float32: the watertight "
          "test hits every triangle there at t = 5 exactly and the lowest index wins, as in float64; the rays "
          "beside the grid's box make 0 tests. Exact arithmetic: every row must match",
          params={"intersection": "watertight"}, size=(64, 64), what="labels"),
    Check("exact_edge_hits_moller_trumbore", gpu_exact_edge_hits, expected_exact_edge_hits, Agreement(1.0),
          "as exact_edge_hits_watertight with Möller–Trumbore: with exact products b1, b2 are exactly 0 on the "
          "edges and both neighbours are hit (b >= 0 counts the edge), lowest index first; every row must match",
          params={"intersection": "moller_trumbore"}, size=(64, 64), what="labels"),
    Check("triangle_tests_grid", "gpu_triangle_tests", expected_grid_tests, Agreement(0.99),
          "the shader's 3D-DDA visits the same cells as the float64 walk, so each primary ray makes the same "
          "number of triangle tests: measured 100 %; float32 may step into a different neighbour where a "
          "ray passes within rounding of a cell's edge or corner, so 1 % is left; half of Δt gives 55 %",
          params={"use_grid": True, "grid_res": 8}, size=SIZE, what="labels"),
    Check("edge_rays_gpu_equals_cpu", "gpu_edge_labels", expected_edge_labels, Agreement(0.999),
          "the edge view's labels: each pixel's primary hit re-aimed at the nearest point of a shared edge, an "
          "edge's midpoint or a vertex (10,736 of 19,200 pixels aimed), traced on the GPU (float32, watertight) "
          "and on the CPU (the same float32 rays in float64): stopped at the point, or leaked; identical at all "
          "19,189 pixels off the 11-pixel edge band (measured). The GPU with Möller–Trumbore leaks 463 of "
          "them and scores 97.6 %; the CPU's float64 sees none leak either way (float32 rounding puts the ray "
          "~1e-8 off the edge, far beyond float64 error)",
          params={"show": "edge_rays", "intersection": "watertight"}, **_IDS),
    Check("edge_rays_watertight_no_leaks", "gpu_edge_leaks", no_reference, ScalarAtMost(0.0),
          "issue 11's goal on the GPU: of the 10,736 rays aimed exactly at shared edges, midpoints and vertices "
          "of the closed meshes, none slips through the surface (measured 0). A tie of the rounded products "
          "counted as outside (no exact tie-break) leaks 2,327 of them; Möller–Trumbore 463",
          params={"show": "edge_rays", "intersection": "watertight"}, size=SIZE, what="scalar"),
    Check("edge_rays_moller_trumbore_leaks", "gpu_edge_leaks", no_reference, ScalarAtLeast(100.0),
          "teaching point (the story's leak): the same rays with the lecture's Möller–Trumbore in float32 — "
          "measured 463 of 10,736 leak (4.3 %: 116 to the far side, 347 to nothing); at least 100",
          params={"show": "edge_rays", "intersection": "moller_trumbore"}, size=SIZE, what="scalar"),
    Check("grid_saves_tests", "grid_cost_ratio", no_reference, ScalarAtMost(0.2),
          "teaching point: mean triangle tests per primary ray with the 8-cell grid over those of the linear "
          "search (188 per ray): measured 0.065 (about 12 tests per ray); at most 0.2",
          params={"grid_res": 8}, size=SIZE, what="scalar"),
)
