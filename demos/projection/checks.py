"""The projection demo's declared GPU-vs-CPU checks.

GPU sides (methods of the demo): ``capture_clip`` captures the clip positions the GLSL matrices
give the scene's vertices (transform feedback); ``marker_centroids`` draws a round marker per
point with the demo's marker program and measures where each lands. CPU sides: the same points
through :func:`demos.projection.reference.pipeline` from the same parameters.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.projection.picture import (
    CURVE_COLOR,
    SIDE_BG,
    inset_picture,
    inset_rect,
    plot_limits,
    plot_rect,
    view_layout,
)
from demos.projection.reference import (
    MARKER_POINTS,
    check_points,
    pipeline,
    study_matrices,
    visible_markers,
    window_coords,
)
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxDistance, MaxRelativeError


def expected_clip(run: CheckRun) -> np.ndarray:
    """``(n, 4)`` float64 clip positions of :func:`check_points`."""
    m = study_matrices(run.values)
    return pipeline(check_points(), m["model"], m["view"], m["projection"], run.size)["clip"]


def expected_markers(run: CheckRun) -> np.ndarray:
    """``(k, 2)`` float64 window x, y of the visible markers."""
    ids = visible_markers(run.values, run.size)
    return window_coords(run.values, MARKER_POINTS[ids], run.size)[:, :2]


def _areas(run: CheckRun) -> tuple[tuple[int, int, int, int], tuple[int, int, int, int]]:
    """The inset's and the plot's rectangles of a frame of ``run.size`` (labels off)."""
    _world, _side, inset_area, plot_area = view_layout((0, 0, *run.size), run.values.show_depth_plot)
    return inset_rect(run.values, inset_area), plot_rect(plot_area, run.size[1])


def expected_inset(run: CheckRun) -> dict[str, np.ndarray]:
    """The inset on the CPU (:func:`demos.projection.picture.inset_picture`): face boundaries are
    edges, the grid's 1-px lines and the marker's rim are ignored."""
    rect, _ = _areas(run)
    pic = inset_picture(run.values, (rect[2], rect[3]))
    return {"image": pic.image, "edge": pic.edge, "ignore": pic.ignore}


def expected_world(run: CheckRun) -> dict[str, np.ndarray]:
    """The world view on the CPU (:func:`demos.projection.world.world_picture`) with the orbit
    camera the checks render with (the demo's defaults)."""
    from demos.projection.world import CAMERA_DEFAULTS, world_picture
    from viewer.camera import OrbitCamera

    world = view_layout((0, 0, *run.size), run.values.show_depth_plot)[0]
    pic = world_picture(run.values, OrbitCamera(**CAMERA_DEFAULTS), (world[2], world[3]), run.size[1])
    return {"image": pic.image, "edge": pic.edge, "ignore": pic.ignore}


def expected_plot(run: CheckRun) -> dict[str, np.ndarray]:
    """The depth plot's rectangle on the CPU: the curve's thick strip in ``CURVE_COLOR`` on the side
    panel's background; pixels within 1.6 px of the frame lines (d = 0, n, f; z_w = 0, 1/2, 1)
    that the curve does not cover are ignored (1-px lines, drawn before the curve)."""
    from demos.projection.picture import curve_coverage, segment_distance

    _, rect = _areas(run)
    w, h = rect[2], rect[3]
    cov = curve_coverage(run.values, (w, h), 2.0 * run.size[1] / 540)
    image = np.tile(np.asarray(SIDE_BG, dtype=np.float64), (h, w, 1))
    image[cov] = CURVE_COLOR
    (x0, x1), (y0, y1) = plot_limits(run.values)
    far = max(run.values.far, run.values.near * 1.0001)
    ys, xs = np.mgrid[0:h, 0:w]
    px, py = xs + 0.5, (h - 1 - ys) + 0.5

    def to_px(d: float, z: float) -> np.ndarray:
        return np.array([(d - x0) / (x1 - x0) * w, (z - y0) / (y1 - y0) * h])

    near_lines = np.zeros((h, w), dtype=bool)
    for a, b in (((0, 0), (far, 0)), ((0, 0), (0, 1)), ((0, 1), (far, 1)), ((0, 0.5), (far, 0.5)),
                 ((run.values.near, 0), (run.values.near, 1)), ((far, 0), (far, 1))):
        near_lines |= segment_distance(px, py, to_px(*a), to_px(*b)) <= 1.6
    return {"image": image, "ignore": near_lines & ~cov}


CHECK_CASES: dict[str, dict[str, Any]] = {
    "default": {},
    "offcentre": {"left": -0.3, "right": 0.9, "bottom": -0.2, "top": 0.55, "near": 0.8, "far": 20.0},
    "fov": {"frustum": "fov", "fov": 60.0, "aspect": 1.25, "eye": (-3.0, 4.0, 4.5),
            "model_yaw": 35.0, "model_translate": (0.3, 0.0, -0.4)},
    "deep": {"frustum": "fov", "fov": 40.0, "aspect": 1.5, "near": 0.05, "far": 100.0},
    "ortho": {"mode": "orthographic", "left": -2.0, "right": 3.0, "bottom": -1.0, "top": 2.2,
              "near": 0.5, "far": 15.0, "eye": (3.0, 5.0, 4.0)},
}
# the world view also with a studied camera looking back past the orbit camera: its far corners lie
# behind the orbit eye, so thick_lines.geom must drop those edges (the CPU drops them too)
WORLD_CASES = {**CHECK_CASES, "towards": {"eye": (0.0, 1.0, 0.5), "target": (5.0, 3.0, 2.0), "far": 30.0}}

CHECKS: tuple[Check, ...] = tuple(
    [Check(f"clip_{name}", "capture_clip", expected_clip, MaxRelativeError(1e-5),
           "float32 matrices built in GLSL carry ~1e-7 relative rounding per operation; 1e-5 leaves room "
           "for a few dozen operations and still catches any wrong matrix entry",
           params=p, size=(160, 120), what="buffer") for name, p in CHECK_CASES.items()]
    + [Check(f"markers_{name}", "marker_centroids", expected_markers, MaxDistance(0.5),
             "a round 15-px marker's pixel centroid sits within ~0.2 px of its true centre, so a marker "
             "more than half a pixel off means the GPU put the point somewhere else",
             params=p, size=(320, 240), what="positions") for name, p in CHECK_CASES.items()]
    + [Check(f"inset_{name}", "inset_pixels", expected_inset, ImageClose(tol=2.5 / 255, max_fraction=0.001),
             "the inset the window shows (scene.vert through the studied camera, in an offset sub-view) "
             "against the shared rasteriser: interiors agree to 8-bit rounding of float32 lighting (0 "
             "pixels over in every case, measured); face boundaries, the grid's 1-px lines and the "
             "marker's rim are left out",
             params=p, size=(480, 320)) for name, p in CHECK_CASES.items()]
    + [Check(f"world_{name}", "world_pixels", expected_world, ImageClose(tol=2.5 / 255, max_fraction=0.001),
             "the world view the window shows (the scene through the orbit camera, the frustum's thick "
             "lines from inverse(P B_v)) against the shared rasteriser with the depth test: interiors "
             "agree to 8-bit rounding; boundaries, the 1-px grid, axes and eye line and the dots are left out",
             params=p, size=(480, 320)) for name, p in WORLD_CASES.items()]
    + [Check(f"{what}_tall", f"{what}_pixels", fn, ImageClose(tol=2.5 / 255, max_fraction=0.001),
             "the same comparison in the tall layout the window has between its panels (world view on top, "
             "the inset beside the plot below it)", size=(300, 460))
       for what, fn in (("inset", expected_inset), ("world", expected_world))]
    + [Check(f"plot_{name}", "plot_pixels", expected_plot, ImageClose(tol=2.5 / 255, max_fraction=0.001),
             "the depth-precision curve the window shows (depth_plot.vert, thick lines 2.4 px wide at this "
             "size) against z_w(d) drawn as the same quads by the shared rasteriser: coverage follows the "
             "same tie rule (0 pixels differ, measured), so only a pixel centre on a quad's edge within "
             "float32 rounding may",
             params=p, size=(960, 640)) for name, p in CHECK_CASES.items()]
)
