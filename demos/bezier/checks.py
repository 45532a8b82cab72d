"""The bezier demo's declared GPU-vs-CPU checks.

GPU side: the demo's vertex shaders evaluate each curve (de Casteljau, de Boor, the spline's
pieces, the barycentric polynomial) and the surface from their control data; transform
feedback captures ``out_position`` at the mesh vertices. CPU side: the same curves from
:mod:`demos.bezier.reference` in float64 at the same parameters — for subdivided and elevated
curves from the *original* control points. Errors are relative to the control polygon's size.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.bezier import reference as cpu
from demos.bezier import scene
from demos.bezier.displayed import displayed_editor
from demos.bezier.displayed_surface import displayed_surface
from demos.bezier.schema import SCHEMA
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError
from viewer.render import render_in_view

VIEW_OFFSET = (37, 11)  # where the view sits in the larger target (x, y, GL's bottom-left): x != y


def _render_offset(run: CheckRun, camera: OrbitCamera) -> np.ndarray:
    """The demo's frame as the window draws it (:func:`viewer.render.render_in_view` at ``VIEW_OFFSET``),
    ``(h, w, 3)`` uint8, top row first."""
    return render_in_view(run.ctx, run.demo, run.size, VIEW_OFFSET, camera)


def gpu_displayed(run: CheckRun) -> np.ndarray:
    """The view with the demo's own camera (:func:`_render_offset`)."""
    return _render_offset(run, run.demo.new_camera())


# zoomed in to 1 unit from the net's centre (the mouse wheel goes down to 0.05): net points lie behind the eye
CLOSE = {**scene.CAMERA, "distance": 1.0}


def gpu_displayed_close(run: CheckRun) -> np.ndarray:
    """The surface view through the zoomed-in camera :data:`CLOSE`."""
    return _render_offset(run, OrbitCamera(**CLOSE))


def expected_close(run: CheckRun) -> dict[str, np.ndarray]:
    """The shaded surface through :data:`CLOSE`: clipped at the near plane, net segments with an end
    behind the eye not drawn."""
    return displayed_surface(run.values, run.size, OrbitCamera(**CLOSE))


def expected_displayed(run: CheckRun) -> dict[str, np.ndarray]:
    """The editor's thick lines composited on the CPU (:func:`.displayed.displayed_editor`), or in
    surface mode the shaded surface (:func:`.displayed_surface.displayed_surface`, the demo's camera)."""
    if run.values.mode == "surface":
        return displayed_surface(run.values, run.size, OrbitCamera(**scene.CAMERA))
    return displayed_editor(run.values, run.size)


def expected_curves(run: CheckRun) -> np.ndarray:
    """Every drawn curve at ``in_t = i/N`` from the CPU reference, ``(k, 2)`` float64."""
    t = scene.check_params(run.values.segments)
    items = scene.curve_items(run.values)
    return np.vstack([it.ref(t) for it in items]) if items else np.zeros((0, 2))


def expected_surface(run: CheckRun) -> np.ndarray:
    """The surface at the ``(N + 1)²`` grid vertices from :func:`bezier_surface`, ``(k, 3)`` float64."""
    uv = scene.surface_grid(run.values.mesh_uv)
    return cpu.bezier_surface(scene.effective_net(run.values), uv[:, 0], uv[:, 1])


def expected_normals(run: CheckRun) -> np.ndarray:
    """The unit normals at the ``(N + 1)²`` grid vertices from :func:`surface_normal`, ``(k, 3)`` float64."""
    uv = scene.surface_grid(run.values.mesh_uv)
    return cpu.surface_normal(scene.effective_net(run.values), uv[:, 0], uv[:, 1])


def collapsed_net() -> list[list[float]]:
    """The default net with ``k_10 = k_00`` exactly: ``S_u = 3 (k_10 - k_00) = 0`` at ``(u, v) = (0, 0)``,
    so the normal there is the shader's fallback."""
    net = [list(p) for p in scene.default_net()]
    net[4] = list(net[0])
    return net


CURVE_CASES: dict[str, dict[str, Any]] = {
    "bezier_degree1": {"points": scene.LINEAR_POINTS, "segments": 32},
    "bezier_degree3": {"points": scene.CUBIC_POINTS},
    "bezier_degree3_subdivided": {"points": scene.CUBIC_POINTS, "subdivide": True, "t": 0.35},
    "bezier_degree10": {"points": scene.DEGREE10_POINTS, "segments": 200},
    "bezier_degree10_elevated": {"points": scene.DEGREE10_POINTS, "elevate": 6, "segments": 200},
    "bezier_piecewise_c1": {"points": scene.PIECEWISE_POINTS, "joins": "C1"},
    "bezier_piecewise_g1": {"points": scene.PIECEWISE_POINTS, "joins": "G1"},
    "bspline_uniform_p3": {"mode": "bspline", "points": scene.DEGREE10_POINTS, "knots": "uniform", "p": 3,
                           "selected": 4, "segments": 200},
    "bspline_clamped_p3": {"mode": "bspline", "points": scene.DEGREE10_POINTS, "knots": "clamped", "p": 3,
                           "selected": 0, "segments": 200},
    "bspline_clamped_p6": {"mode": "bspline", "points": scene.DEGREE10_POINTS, "knots": "clamped", "p": 6,
                           "selected": 7, "segments": 200},
    "bspline_clamped_one_segment": {"mode": "bspline", "points": scene.CUBIC_POINTS, "knots": "clamped", "p": 3},
    "bspline_clamped_p7": {"mode": "bspline", "points": scene.DEGREE10_POINTS, "knots": "clamped", "p": scene.MAX_P,
                           "selected": 2, "segments": 200},
    "interp_natural": {"mode": "interpolation", "bc": "natural", "segments": 256},
    "interp_even_nodes": {"mode": "interpolation", "nodes": scene.runge_nodes(10), "segments": 256},
    "interp_clamped": {"mode": "interpolation", "bc": "clamped", "slope_start": 2.0, "slope_end": -1.0,
                       "segments": 256},
}

SURFACE_CASES: dict[str, dict[str, Any]] = {
    "surface": {"mode": "surface"},
    "surface_moved_point": {"mode": "surface", "selected": 6, "selected_offset": (0.3, -0.8, 0.2), "mesh_uv": 24},
}

# Each reason quotes what was measured on llvmpipe (float32) with the shaders as they are, and what
# the same check measured with a shader broken on purpose (tests/test_bezier.py keeps doing that).
WHY = {
    "bezier": "measured 2.8e-8 (degree 3) to 1.6e-7 (degree 16 after elevation; degree 31: 7e-8) of the "
              "polygon size, the float32 rounding of n(n+1)/2 lerps; 1e-5 keeps >60x headroom and still fails "
              "a lerp weight off by 1e-4 (measured 4e-5 to 6e-4) or swapped weights (0.30 to 0.84)",
    "bspline": "measured 2.8e-8 to 3.1e-7 of the polygon size (p = 3 to 6; p = 7 on 32 points: 1.9e-7), float32 "
               "de Boor on knots of size ~1; 1e-5 keeps 30x headroom and fails an off-by-one knot in alpha "
               "(0.08 to 0.16) or a span search one span early (0.56 to 1.0)",
    "interpolation": "measured 6.3e-7 of the nodes' size, all of it from the degree-10 barycentric polynomial "
                     "(the spline alone: 2.7e-8); float32 rounding grows with the polynomial's conditioning (15 "
                     "nodes: 2e-5, 21 nodes: 9e-3), so these cases keep 11 nodes; a spline piece index off by "
                     "one fails at 2e-3 to 7e-2",
    "surface": "measured 1.6e-8 and 8.4e-8 of the net's size, the float32 rounding of 18 lerps per point; "
               "1e-5 fails two swapped rows of the net (0.20 to 0.22)",
}


def control_size(params: dict[str, Any]) -> float:
    """The check's scale: the bounding-box diagonal of the control points (nodes, net) it uses."""
    values = SCHEMA.defaults()
    values.update(params)
    if values.mode == "surface":
        return cpu.polygon_size(scene.effective_net(values).reshape(-1, 3))
    if values.mode == "interpolation":
        return cpu.polygon_size(np.asarray(values.nodes))
    return cpu.polygon_size(np.asarray(values.points))


# One transform-feedback check per case, threshold 1e-5 of the control polygon's size.
CHECKS: tuple[Check, ...] = (
    *(Check(name, "capture_curves", expected_curves, MaxRelativeError(1e-5, scale=control_size(p)),
            WHY[p.get("mode", "bezier")], params=p, size=(64, 64), what="buffer")
      for name, p in CURVE_CASES.items()),
    *(Check(name, "capture_surface", expected_surface, MaxRelativeError(1e-5, scale=control_size(p)),
            WHY["surface"], params=p, size=(64, 64), what="buffer")
      for name, p in SURFACE_CASES.items()),
    *(Check(f"normals_{name}", "capture_normals", expected_normals, MaxRelativeError(1e-4, scale=1.0),
            "unit normals, float32 cross product and normalize: measured " + measured + "; 1e-4 fails a "
            "normal off by 0.1 in one component or S_u and S_v swapped (the normal flipped, error 2)",
            params=p, size=(64, 64), what="buffer")
      for name, p, measured in (
          ("surface", {"mode": "surface"}, "2e-7"),
          ("degenerate_corner", {"mode": "surface", "net": collapsed_net()},
           "2e-7; at (0, 0) S_u = 0 exactly, on both sides, so the normal is the fallback (0, 1, 0)"),
      )),
    *(Check(f"displayed_{name}", gpu_displayed, expected_displayed, ImageClose(1.5 / 255, 0.0),
            "the editor as the window draws it (thick_lines.geom's quads of the GPU-evaluated curves, the "
            "polygons and levels, blended in an RGBA8 target) in an offset sub-view against the same quads "
            "on the CPU; pixel centres within 0.05 px of a quad's side (1/256-px snapping, float32 "
            "positions ~1e-4 px) and the dots and 1-px lines drawn over them are ignored; measured 0 of "
            "the rest differ by more than 1/255: " + why, params=p, size=(720, 480))
      for name, p, why in (
          ("bezier", {}, "the default curve, control polygon and de Casteljau levels at t"),
          ("interpolation", {"mode": "interpolation"}, "Runge's function (translucent: each overlap at a "
           "join blends twice), the spline and the oscillating polynomial with sharp joins"),
          ("bspline", {"mode": "bspline", "selected": 3, "show_hull": True},
           "the B-spline, the support of P_3 (7 px), de Boor's levels and the hull's fill"),
      )),
    Check("displayed_surface", gpu_displayed, expected_displayed, ImageClose(2.5 / 255, 0.0005),
          "the surface as the window draws it (surface.vert's normals, surface.frag's two-sided Lambert "
          "and iso-lines) in an offset sub-view against viewer.raster's perspective-correct interpolation "
          "of the same mesh; only pixels clearly on an iso-line or clearly off one are compared (fwidth is "
          "estimated), the silhouette and the net drawn over it are ignored; a 10 % error in the shading "
          "or lines that vanish fail", params={"mode": "surface"}, size=(720, 480)),
    Check("displayed_surface_close", gpu_displayed_close, expected_close, ImageClose(2.5 / 255, 0.0005),
          "as displayed_surface, zoomed in so that net points lie behind the eye: the near plane clips the "
          "surface and thick_lines.geom must drop the net segments with an end behind the eye (drawn, "
          "they would smear across the view)", params={"mode": "surface"}, size=(480, 320)),
)
