"""The meshes demo's declared checks.

- ``stencil_*``: one subdivision level as the GPU evaluates it from the stencils
  (:meth:`MeshesDemo.check_positions`, ``shaders/meshes/stencil.vert``) against the CPU's
  Loop / Catmull–Clark of the same level;
- ``view_*``: the displayed surface (:meth:`MeshesDemo.check_view`, the program and uniforms the
  window draws with; for a level ≥ 1 from the GPU-evaluated positions) against the CPU
  rasteriser (:mod:`viewer.raster`) shading the CPU's positions with the same formula;
- ``euler_*`` and ``qem_*``: the invariants — subdivision keeps χ, QEM reaches its target and
  stays a manifold.
"""

from __future__ import annotations

import numpy as np

from demos.meshes import reference as ref
from demos.meshes import scene
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError, ScalarAtMost

SIZE = (192, 144)


def check_camera() -> OrbitCamera:
    """The camera both sides of a view check use (the demo's home view)."""
    return OrbitCamera(**ref.CAMERA)


def expected_positions(run: CheckRun) -> np.ndarray:
    """The CPU's last level: ``loop_subdivide`` / ``catmull_clark`` of the previous level's mesh."""
    v = run.values
    name = v.loop_mesh if v.mode == "loop" else v.cc_mesh
    levels = scene._levels(v.mode, name, int(v.level))
    pv, pf = levels[-2]
    return (ref.loop_subdivide if v.mode == "loop" else ref.catmull_clark)(pv, pf)[0]


def expected_view(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU image: the view's triangles (CPU positions) rasterised, each filled with
    ``base · (k_a + k_d |n · l|)``; triangle boundaries are the edge mask."""
    from viewer.compare import edge_mask
    from viewer.raster import rasterize

    view = scene.build_view(run.values)
    cam = check_camera()
    vp = cam.projection(run.size[0] / run.size[1]) @ cam.view()
    clip = np.c_[view.vertices, np.ones(len(view.vertices))] @ vp.T
    raster = rasterize(clip, view.triangles, run.size)
    colors = ref.shade_faces(ref.face_normals(view.vertices, view.triangles), scene.triangle_colors(view),
                             ref.light_direction(cam.eye, cam.view()))
    img = np.empty((*raster.covered.shape, 3))
    img[:] = ref.BACKGROUND
    img[raster.covered] = colors[raster.tri_id[raster.covered]]
    return {"image": img, "edge": edge_mask(raster.tri_id)}


ORBITED = {"yaw": 140.0, "pitch": 40.0}  # orbited so that the lecture mesh's face 3 is edge-on to the light


def orbited_camera() -> OrbitCamera:
    return OrbitCamera(**(ref.CAMERA | ORBITED))


def displayed_frame(run: CheckRun, camera: OrbitCamera | None = None) -> np.ndarray:
    """The demo's whole frame as the window draws it (labels off): ``(h, w, 3)`` in [0, 1]."""
    from viewer.render import render_image

    return render_image(run.ctx, run.demo, run.size, camera=camera or check_camera(),
                        labels=False).astype(np.float64) / 255.0


def expected_frame(run: CheckRun, camera: OrbitCamera | None = None) -> dict[str, np.ndarray]:
    """The CPU's frame (:func:`demos.meshes.frame.frame_reference`): the surface in the mesh rect
    the window uses; overlays and tables ignored, triangle boundaries the edge mask."""
    from demos.meshes.frame import frame_reference

    f = frame_reference(run.values, run.size, camera or check_camera())
    return {"image": f.image, "edge": f.edge, "ignore": f.ignore}


def displayed_frame_orbited(run: CheckRun) -> np.ndarray:
    return displayed_frame(run, orbited_camera())


def expected_frame_orbited(run: CheckRun) -> dict[str, np.ndarray]:
    return expected_frame(run, orbited_camera())


def euler_change(run: CheckRun) -> float:
    """``max_k |χ(level k) − χ(level 0)|`` over levels 0..4 (0..2 for the nut) of the check's scheme
    and mesh, on the CPU: χ depends on the connectivity only, which no shader computes."""
    v = run.values
    name = v.loop_mesh if v.mode == "loop" else v.cc_mesh
    levels = scene._levels(v.mode, name, 4 if name != "nut" else 2)
    chi = [ref.euler_characteristic(p, f) for p, f in levels]
    return float(max(abs(c - chi[0]) for c in chi))


def qem_violations(run: CheckRun) -> float:
    """0 when the run reached ``target_faces`` and every state on the way was a manifold with the
    start's χ; else the number of failures (unreached target, non-manifold states, χ changes)."""
    v = run.values
    v0, f0, sim = scene.qem_run(v.simplify_mesh)
    target = int(v.target_faces)
    k = scene.qem_steps(v.simplify_mesh, target)
    chi0 = ref.euler_characteristic(v0, f0)
    bad = 0 if sim.collapses[k - 1].faces <= target else 1
    for step in sorted({0, k // 4, k // 2, 3 * k // 4, k}):
        state = ref.replay(v0, f0, sim.collapses, step)
        used = np.unique(state.faces)
        remap = np.full(len(state.vertices), -1)
        remap[used] = np.arange(len(used))
        f = remap[state.faces]
        bad += (not ref.is_manifold(f, len(used))) + (ref.euler_characteristic(len(used), f) != chi0)
    return float(bad)


def _none(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


WHY_STENCIL = ("float32 on the GPU (positions and weights, sums of ≤ 10 terms of size ≤ 1) against float64: "
               "measured max relative error ≤ 4e-7; 1e-5 leaves room for another GPU's fused multiply-adds, "
               "while one wrong weight (3/8 for 1/8, β off by 1/n) moves vertices by ≥ 1e-2")
WHY_VIEW = ("the same formula in float32 against float64: measured at most 0.5/255 (8-bit rounding) on every "
            "covered pixel, edges too; 2/255 is DESIGN's interior tolerance, while halving k_a moves 28 % of the "
            "lecture view's pixels and a one-sided n·l darkens whole faces by tens of levels; triangle boundaries "
            "are the edge mask (faces have their own colours, so a pixel-centre tie may fall either way on "
            "another driver)")
CHECKS: tuple[Check, ...] = (
    Check("stencil_loop_icosahedron", "check_positions", expected_positions, MaxRelativeError(1e-5), WHY_STENCIL,
          params={"mode": "loop", "loop_mesh": "icosahedron", "level": 3}, what="positions"),
    Check("stencil_loop_open_box", "check_positions", expected_positions, MaxRelativeError(1e-5),
          WHY_STENCIL + "; here the boundary rules (1/2, 1/2 and 3/4, 1/8, 1/8) are in W too",
          params={"mode": "loop", "loop_mesh": "open_box", "level": 2}, what="positions"),
    Check("stencil_loop_nut", "check_positions", expected_positions, MaxRelativeError(1e-5), WHY_STENCIL,
          params={"mode": "loop", "loop_mesh": "nut", "level": 1}, what="positions"),
    Check("stencil_cc_cube", "check_positions", expected_positions, MaxRelativeError(1e-5), WHY_STENCIL,
          params={"mode": "catmull_clark", "cc_mesh": "cube", "level": 3}, what="positions"),
    Check("stencil_cc_pyramid", "check_positions", expected_positions, MaxRelativeError(1e-5),
          WHY_STENCIL + "; mixed triangles and a quad", params={"mode": "catmull_clark", "cc_mesh": "pyramid",
                                                                  "level": 1}, what="positions"),
    Check("stencil_cc_open_cube", "check_positions", expected_positions, MaxRelativeError(1e-5),
          WHY_STENCIL + "; with the boundary rules", params={"mode": "catmull_clark", "cc_mesh": "open_cube",
                                                             "level": 2}, what="positions"),
    Check("view_lecture", "check_view", expected_view, ImageClose(tol=2 / 255, max_fraction=0.001), WHY_VIEW,
          params={"mode": "lecture", "vertex": 4}, size=SIZE),
    Check("view_loop", "check_view", expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_VIEW + "; the GPU side draws the GPU-evaluated level 2, the CPU side the CPU's",
          params={"mode": "loop", "loop_mesh": "lecture_closed", "level": 2}, size=SIZE),
    Check("view_catmull_clark", "check_view", expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_VIEW, params={"mode": "catmull_clark", "cc_mesh": "pyramid", "level": 2}, size=SIZE),
    Check("view_simplify", "check_view", expected_view, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_VIEW + "; the two faces of the next collapse in their own colour",
          params={"mode": "simplify", "simplify_mesh": "nut", "collapses": 300}, size=(256, 192)),
    Check("frame_lecture_tall", displayed_frame_orbited, expected_frame_orbited,
          ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_VIEW + "; the whole frame the window shows: in a tall view the mesh is the top 55 % (an offset "
          "sub-view, the tables below it), orbited to yaw 140°, pitch 40° where the selected face 3 is "
          "edge-on to the light (|n·l| = 0.002: its blue channel 0.2 · 0.3 is below 0.1, so a clamp from 0.1 "
          "moves 4 % of the pixels); the overlays' pixels are ignored",
          params={"mode": "lecture", "vertex": -1, "face": 3}, size=(192, 288)),
    Check("frame_simplify_sphere", displayed_frame, expected_frame, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_VIEW + "; the whole frame at the home view, the cost-coloured edges ignored",
          params={"mode": "simplify", "simplify_mesh": "ico_sphere", "target_faces": 24, "collapses": 102},
          size=(256, 192)),
    Check("euler_loop", euler_change, _none, ScalarAtMost(0.0),
          "topology, not arithmetic: χ = V − E + F is an integer that subdivision must keep exactly "
          "(levels 0..4 of the open box, whose boundary rules are in play)",
          params={"mode": "loop", "loop_mesh": "open_box"}, what="scalar"),
    Check("euler_catmull_clark", euler_change, _none, ScalarAtMost(0.0),
          "χ must stay exactly 2 for the pyramid's levels 0..4 (mixed polygons): an integer, no tolerance",
          params={"mode": "catmull_clark", "cc_mesh": "pyramid"}, what="scalar"),
    Check("qem_nut_target_manifold", qem_violations, _none, ScalarAtMost(0.0),
          "counted failures, no tolerance: the nut must reach 100 faces and stay a manifold with χ = 0 (genus 1) "
          "at the start, quarter, half, three quarters and end of the run",
          params={"mode": "simplify", "simplify_mesh": "nut", "target_faces": 100}, what="scalar"),
    Check("qem_sphere_target_manifold", qem_violations, _none, ScalarAtMost(0.0),
          "counted failures: the 320-face icosphere must reach the 24-face floor as a closed manifold with χ = 2",
          params={"mode": "simplify", "simplify_mesh": "ico_sphere", "target_faces": 24}, what="scalar"),
)
