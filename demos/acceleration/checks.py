"""The acceleration demo's declared checks: every structure's GPU walk against its CPU twin.

Per structure, on the check camera's primary-ray image of the airplane: the GPU's triangle ids
equal the CPU's (float64 walk of the same structure) and the GPU brute force's; its hit distances
equal the CPU's; its shadow rays give the same lit/shadowed pixels (Havran's invariants: every
structure finds the same hits and shadows); and its per-pixel counters (nodes visited, triangle
tests) equal the CPU's exactly. Pixels where the CPU walk came within ``EDGE_EPS`` of a triangle
edge or ``BOX_EPS`` of a box-test tie are set aside (float32 may decide those otherwise).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from demos.acceleration.reference import EDGE_EPS, KINDS, LABELS, OFFSET, T_MIN
from demos.acceleration.scene import CAMERA, LIGHT, scene_structure, scene_triangles
from demos.acceleration.shade import ray_basis, resolution_of, shade_rays, title_mask
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, ImageClose, ScalarAtMost
from viewer.rays import generate_rays

#: box-test and DDA ties closer than this (scene units) are where float32 may walk differently
BOX_EPS = 2e-5
SIZE = (96, 72)


def check_camera(size: tuple[int, int], camera: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The checks' camera (the demo's starting orbit camera, or ``camera``'s items): ``(view, projection)``."""
    cam = OrbitCamera(**(dict(camera) if camera else CAMERA))
    return cam.view(), cam.projection(size[0] / size[1])


@lru_cache(maxsize=16)
def _walks(mesh: str, kind: str, res: int | None, size: tuple[int, int], camera: tuple | None = None
           ) -> dict[str, np.ndarray]:
    s = scene_structure(mesh, kind, res)
    w, h = size
    eye, d = generate_rays(*check_camera(size, camera), size)
    d = d.reshape(-1, 3)
    o = np.broadcast_to(eye, d.shape)
    p = s.walk(o, d)
    fragile = (p.margin < EDGE_EPS) | (p.box_margin < BOX_EPS)
    hit = p.triangle >= 0
    tri = scene_triangles(mesh)
    label = np.zeros(len(d), dtype=np.int64)
    s_nodes = np.zeros(len(d), dtype=np.int64)
    s_tests = np.zeros(len(d), dtype=np.int64)
    if hit.any():
        k = p.triangle[hit]
        n = np.cross(tri[k, 1] - tri[k, 0], tri[k, 2] - tri[k, 0])
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        n = np.where((np.sum(n * d[hit], axis=1) > 0)[:, None], -n, n)
        q = o[hit] + p.t[hit][:, None] * d[hit] + OFFSET * n
        to_light = np.asarray(LIGHT) - q
        dist = np.linalg.norm(to_light, axis=1)
        sh = s.walk(q, to_light / dist[:, None], T_MIN, dist)
        label[hit] = np.where(sh.triangle >= 0, 2, 1)
        s_nodes[hit], s_tests[hit] = sh.nodes_visited, sh.primitive_tests
        shadow_fragile = np.zeros(len(d), dtype=bool)
        shadow_fragile[hit] = (sh.margin < EDGE_EPS) | (sh.box_margin < BOX_EPS)
    else:
        shadow_fragile = np.zeros(len(d), dtype=bool)
    out = {"triangle": p.triangle, "t": np.where(hit, p.t, -1.0), "nodes": p.nodes_visited,
           "tests": p.primitive_tests, "fragile": fragile, "label": label, "shadow_nodes": s_nodes,
           "shadow_tests": s_tests, "shadow_fragile": fragile | shadow_fragile}
    out = {k: v.reshape(h, w) for k, v in out.items()}
    for a in out.values():
        a.setflags(write=False)
    return out


def cpu_walks(values, size: tuple[int, int], kind: str | None = None, camera: tuple | None = None
              ) -> dict[str, np.ndarray]:
    """The CPU walk of the check camera's rays (cached): ``triangle, t, nodes, tests, fragile, label``
    (0 no hit, 1 lit, 2 shadowed), ``shadow_nodes, shadow_tests, shadow_fragile``, each ``(h, w)``."""
    kind = kind or values.structure
    return _walks(values.mesh, kind, resolution_of(values, kind), tuple(size), camera)


def expected_ids(run: CheckRun) -> dict[str, np.ndarray]:
    """The triangle the CPU walk finds through each pixel (-1 for none), near-ties set aside."""
    w = cpu_walks(run.values, run.size)
    return {"image": w["triangle"], "ignore": w["fragile"]}


def expected_t(run: CheckRun) -> dict[str, np.ndarray]:
    """The hit distance of each primary ray (-1 on a miss), near-ties set aside."""
    w = cpu_walks(run.values, run.size)
    return {"image": w["t"], "ignore": w["fragile"]}


def expected_counters(run: CheckRun) -> dict[str, np.ndarray]:
    """``(nodes visited, triangle tests)`` of each primary ray, ``(h, w, 2)``, near-ties set aside."""
    w = cpu_walks(run.values, run.size)
    return {"image": np.stack([w["nodes"], w["tests"]], axis=-1), "ignore": w["fragile"]}


def expected_shadow(run: CheckRun) -> dict[str, np.ndarray]:
    """0 no hit, 1 lit, 2 in shadow, per pixel; pixels whose primary or shadow ray nearly tied set aside."""
    w = cpu_walks(run.values, run.size)
    return {"image": w["label"], "ignore": w["shadow_fragile"]}


def expected_gpu_brute_force(run: CheckRun) -> np.ndarray:
    """The GPU's own brute force (one leaf, every triangle): the structure must not change the answer."""
    return run.demo.gpu_ids(run, structure="brute_force")


#: cameras the orbit gives a student that the starting one does not: rays with d_x > 0 (the octree's
#: child order), and grazing rays that walk many grid cells before they meet the ground
BEHIND = (("yaw", 215.0), ("pitch", 32.0), ("distance", 3.6), ("target", (0.0, 0.25, 0.0)))
GRAZING = (("yaw", 35.0), ("pitch", 4.0), ("distance", 3.6), ("target", (0.0, 0.25, 0.0)))
MIXED = (("yaw", 305.0), ("pitch", 32.0), ("distance", 3.6), ("target", (0.0, 0.25, 0.0)))  # d_x > 0 > d_z


def gpu_counters_from(camera: tuple):
    """GPU side: ``(nodes, tests)`` of every primary ray from ``camera`` (trace.frag's raw primary pass)."""
    def actual(run: CheckRun) -> np.ndarray:
        with run.demo.gl.offscreen(run.size, dtype="f4", depth=False) as target:
            run.demo._trace(*check_camera(run.size, camera), target.rect, 3)  # u_show 3: raw primary
            return np.rint(target.read(components=4)[..., 2:4]).astype(np.int64)
    return actual


def expected_counters_from(camera: tuple):
    """CPU side of :func:`gpu_counters_from`, near-ties set aside."""
    def expected(run: CheckRun) -> dict[str, np.ndarray]:
        w = cpu_walks(run.values, run.size, camera=camera)
        return {"image": np.stack([w["nodes"], w["tests"]], axis=-1), "ignore": w["fragile"]}
    return expected


def sah_ratio(run: CheckRun) -> np.ndarray:
    """SAH cost of the SAH BVH over that of the median BVH, ``(1,)``."""
    sah = scene_structure(run.values.mesh, "bvh_sah").sah_cost()
    med = scene_structure(run.values.mesh, "bvh_median").sah_cost()
    return np.array([sah / med])


def tests_ratio(run: CheckRun) -> np.ndarray:
    """Mean triangle tests per primary ray with the SAH BVH (GPU counters) over brute force's ``n``, ``(1,)``."""
    tests = run.demo.gpu_counters(run)[..., 1].mean()
    return np.array([tests / len(scene_triangles(run.values.mesh))])


OFFSET_VIEW = (9, 5)  # px: the checks' view sits this far inside a larger target, as the window's sub-view


def displayed_frame(run: CheckRun) -> np.ndarray:
    """The demo's own ``render`` (3D view at full resolution, no labels) into a view offset by
    ``OFFSET_VIEW`` inside a larger target, as the window has it (:func:`viewer.render.render_in_view`):
    ``(h, w, 3)`` uint8, top row first."""
    from viewer.render import render_in_view

    return render_in_view(run.ctx, run.demo, run.size, OFFSET_VIEW)


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU's picture of the 3D view (:func:`demos.acceleration.shade.shade_rays` for the ray through
    every pixel centre, from the same float64 ray basis), the title layer and near-ties set aside."""
    v, (w, h) = run.values, run.size
    view, proj = check_camera((w, h))
    x, y = np.meshgrid((np.arange(w) + 0.5) / w * 2 - 1, ((np.arange(h) + 0.5) / h * 2 - 1)[::-1])
    d = np.stack([x, y, np.ones_like(x)], axis=-1).reshape(-1, 3) @ ray_basis(view, proj).T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = shade_rays(v, np.broadcast_to(np.linalg.inv(view)[:3, 3], d.shape).copy(), d)
    wk, sh = r["walk"], r["shadow"]
    fragile = (wk.margin < EDGE_EPS) | (wk.box_margin < BOX_EPS)
    if v.show == "shaded":
        fragile |= r["hit"] & ((sh.margin < EDGE_EPS) | (sh.box_margin < BOX_EPS))
    return {"image": r["colors"].reshape(h, w, 3), "ignore": fragile.reshape(h, w) | title_mask(v, (w, h))}


def no_reference(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


_RES = {"grid_res": 12, "hybrid_res": 3, "mesh": "airplane"}
#: measured on llvmpipe at 96×72 (6912 pixels, 3177 hit the scene, 170 of those in shadow): pixels set
#: aside as near-ties for the primary and for the shadow checks, mean nodes visited and tests per ray
MEASURED = {"grid": (5, 7, 3.8, 32.6), "octree": (17, 21, 33.3, 4.4), "kdtree": (20, 34, 57.9, 103.6),
            "bvh_median": (5, 14, 22.5, 3.4), "bvh_sah": (5, 13, 12.9, 1.0), "hybrid": (5, 12, 11.5, 1.2)}


def _checks_for(kind: str) -> tuple[Check, ...]:
    p = {"structure": kind, **_RES}
    name = LABELS[kind]
    aside, shadow_aside, nodes, tests = MEASURED[kind]
    return (
        Check(f"{kind}_ids_equal_cpu", "gpu_ids", expected_ids, Agreement(1.0),
              f"{name}: the GPU walk (float32) and the CPU walk (float64) of the same structure see the same "
              f"triangle through every pixel centre; {aside} of 6912 pixels whose walk came within 1e-4 of an edge or "
              "2e-5 of a box tie are set aside, yet measured 100 % on all of them too",
              params=p, size=SIZE, what="labels"),
        Check(f"{kind}_ids_equal_brute_force", "gpu_ids", expected_gpu_brute_force, Agreement(1.0),
              f"{name} vs the GPU's brute force (all 2580 triangles, the same test function): the structure "
              "changes which triangles are tested, never the answer; ties go to the lower index in both, "
              "so every pixel must agree: measured identical",
              params=p, size=SIZE, what="labels"),
        Check(f"{kind}_hit_distance", "gpu_t", expected_t, ImageClose(tol=1e-5, max_fraction=0.0),
              f"{name}: t of every primary ray (scene units, 2 to 5 here): float32 rays and the watertight "
              "test against float64 differ by at most 1.3e-6 (measured; Möller–Trumbore gave 2.7e-6; ray "
              "directions from a float64 basis, not a float32 (P V)^-1, which gave 1e-4); no pixel off the "
              "near-tie band may exceed 1e-5",
              params=p, size=SIZE, what="depth"),
        Check(f"{kind}_shadows", "gpu_shadow_labels", expected_shadow, Agreement(1.0),
              f"{name}: Havran's invariant — a shadow ray from every hit towards the light is blocked on the GPU "
              f"exactly where it is on the CPU: measured 3177 hits and 170 shadowed on both sides, every pixel "
              f"equal ({shadow_aside} near-tie pixels set aside)",
              params=p, size=SIZE, what="labels"),
        Check(f"{kind}_counters", "gpu_counters", expected_counters, Agreement(1.0),
              f"{name}: nodes visited and triangle tests per primary ray, counted the same way on both sides, "
              f"are equal on every pixel off the near-tie band ({aside} set aside): measured 100 % (means {nodes} "
              f"nodes, {tests} tests per ray); a far-first child order or a skipped child breaks it",
              params=p, size=SIZE, what="labels"),
    )


_FRAME = {"view": "3d", "render_scale": 1.0, **_RES}
FRAME_SIZE = (160, 120)  # the title and the colour bar cover half of a 96×72 view

CHECKS = (
    *(c for kind in KINDS for c in _checks_for(kind)),
    Check("frame_shaded", displayed_frame, expected_frame, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the window's 3D view in an offset sub-view (SAH BVH): every pixel c (0.15 + 0.85 V max(N·L, 0)) of "
          "its primary hit with the shadow ray's V, or the sky, against the CPU's float64 walk; off near-ties "
          "and the title, float32 vs float64 stays within 1/255 (measured); 0.1 % (19 px) left for other drivers",
          params={**_FRAME, "show": "shaded"}, size=FRAME_SIZE),
    Check("frame_nodes_heat", displayed_frame, expected_frame, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the heat map of nodes visited per primary ray (white = 32), as the window shows it: the counters are "
          "equal on both sides (bvh_sah_counters), so the heat must be too", params={**_FRAME, "show": "nodes"},
          size=FRAME_SIZE),
    Check("frame_tests_heat", displayed_frame, expected_frame, ImageClose(tol=2 / 255, max_fraction=0.001),
          "the heat map of triangle tests per primary ray through the uniform grid (white = 32), as the window "
          "shows it", params={**_FRAME, "show": "tests", "structure": "grid"}, size=FRAME_SIZE),
    Check("octree_counters_from_behind", gpu_counters_from(BEHIND), expected_counters_from(BEHIND), Agreement(1.0),
          "the octree seen from behind (yaw 215°: rays with d_x > 0): its children must be pushed far to near by "
          "the signs of d on every axis, so the nodes visited and tests per ray equal the CPU's on every pixel "
          "off the near-tie band, as from the starting camera",
          params={"structure": "octree", **_RES}, size=SIZE, what="labels"),
    Check("octree_counters_mixed_signs", gpu_counters_from(MIXED), expected_counters_from(MIXED), Agreement(1.0),
          "the octree from yaw 305° (d_x > 0 > d_z): the near-first order comes from one sign bit per axis, and a "
          "bit of z's sign leaking into x's shows only where the two signs differ; every count must equal the CPU's",
          params={"structure": "octree", **_RES}, size=SIZE, what="labels"),
    Check("grid_counters_grazing", gpu_counters_from(GRAZING), expected_counters_from(GRAZING), Agreement(1.0),
          "a 48-cell grid seen at 4° above the ground: grazing rays walk many cells (up to the x + y + z bound of "
          "the 3D-DDA) before they meet the ground, and every count must equal the CPU's off the near-tie band",
          params={"structure": "grid", **_RES, "grid_res": 48}, size=SIZE, what="labels"),
    Check("sah_below_median", sah_ratio, no_reference, ScalarAtMost(0.9),
          "SAH cost of the SAH BVH (7.26) over that of the median BVH (15.89) on the airplane: measured 0.457; "
          "at most 0.9",
          params={"mesh": "airplane"}, size=SIZE, what="scalar"),
    Check("bvh_saves_tests", tests_ratio, no_reference, ScalarAtMost(0.01),
          "teaching point: mean triangle tests per primary ray through the SAH BVH (GPU counters) over the "
          "2580 of brute force: measured 0.0004 (1.0 test per ray); at most 0.01",
          params={"structure": "bvh_sah", **_RES}, size=SIZE, what="scalar"),
)
