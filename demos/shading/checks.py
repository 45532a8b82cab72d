"""The shading demo's declared checks: each shading mode against the CPU rasteriser, and the teaching point.

The GPU side is the demo's ``check_view`` (one view, the left mode and reflection, no
overlays, the home camera); the CPU side shades the same triangles through
:mod:`viewer.raster` from the same parameters (:mod:`demos.shading.reference`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.shading import reference as ref
from demos.shading.layout import view_rects
from demos.shading.reference import BACKGROUND, check_camera
from viewer.check_run import CheckRun
from viewer.checks import Check, Differs, ImageClose

SIZE = (160, 120)
HIGHLIGHT_LEVEL = 0.1  # a pixel is "in the highlight" where Phong's specular term exceeds this


def _shaded(run: CheckRun, mode: str, reflection: str) -> ref.Shaded:
    v = run.values
    cam = check_camera()
    return ref.shade(mode, ref.mesh_from_values(v), ref.view_projection(cam, run.size), cam.eye,
                     ref.lighting_from_values(v), run.size, reflection, BACKGROUND)


def expected_left(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU image of the left view's mode and reflection. Smooth shading is continuous across
    triangles, so only silhouettes are edges; flat shading jumps at every triangle boundary."""
    v = run.values
    return _shaded(run, v.left_mode, v.left_reflection).expected("triangle" if v.left_mode == "flat" else "coverage")


def expected_phong(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU *Phong-shaded* image (whatever the left mode): what Gouraud converges to."""
    return _shaded(run, "phong", run.values.left_reflection).expected("coverage")


def expected_phong_highlight(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU Phong-shaded image, compared only inside the highlight (specular term > HIGHLIGHT_LEVEL)."""
    v = run.values
    s = _shaded(run, "phong", v.left_reflection)
    r = s.raster
    spec = np.zeros(r.covered.shape)
    spec[r.covered] = ref.specular_term(r.attrs["position"][r.covered], r.attrs["normal"][r.covered],
                                        check_camera().eye, ref.lighting_from_values(v),
                                        v.left_reflection).max(axis=-1)
    return {"image": s.image, "ignore": ~(spec > HIGHLIGHT_LEVEL)}


def expected_displayed(run: CheckRun) -> dict[str, np.ndarray]:
    """Both views of the frame on the CPU (the explanations' pictures: each view's mode and reflection,
    the home camera), side by side as ``displayed_views`` lays them out; silhouettes (every triangle
    boundary in flat mode) and the lights' markers are edges."""
    from demos.shading.explain import view_picture

    v = run.values
    views = [(v.left_mode, v.left_reflection)] + ([(v.right_mode, v.right_reflection)] if v.side_by_side else [])
    rects = view_rects((0, 0, *run.size), len(views))[1]
    pics = [view_picture(v, mode, refl, check_camera(), (r[2], r[3])) for (mode, refl), (_, r) in zip(views, rects,
                                                                                                     strict=True)]
    stack = np.hstack if len(pics) == 2 and rects[0][1][3] == rects[1][1][3] else np.vstack
    return {"image": stack([p["shaded"].image for p in pics]), "edge": stack([p["edge"] for p in pics])}


CASES: dict[str, dict[str, Any]] = {
    "default": {},
    "ico_glossy": {"mesh": "ico_sphere", "subdivisions": 3, "k_a": 0.05, "k_d": 0.55, "k_s": 0.9,
                   "shininess": 120.0, "shininess_blinn": 480.0, "base_color": (0.2, 0.45, 0.85),
                   "ambient": (1.0, 1.0, 1.0), "light1_pos": (-2.0, 3.0, 4.0), "light1_color": (1.0, 0.9, 0.75),
                   "light2_pos": (4.0, -1.0, 1.0), "light2_color": (0.6, 0.25, 0.25)},
    "broad": {"k_s": 0.8, "shininess": 1.0, "shininess_blinn": 2.0},  # a highlight over the whole lit side
    "airplane": {"mesh": "airplane", "k_a": 0.2, "k_s": 0.8, "shininess": 12.0, "shininess_blinn": 48.0,
                 "light1_pos": (1.5, 5.0, 3.0), "light2_pos": (-4.0, 2.0, -3.0),
                 "light2_color": (0.4, 0.5, 0.8)},
}
MODES = {"flat": ("flat", "phong"), "gouraud": ("gouraud", "phong"), "phong": ("phong", "phong"),
         "blinn_phong": ("phong", "blinn_phong"), "gouraud_blinn": ("gouraud", "blinn_phong")}
PLAN = {"default": ("flat", "gouraud", "phong", "blinn_phong"),
        "ico_glossy": ("flat", "gouraud", "phong", "blinn_phong", "gouraud_blinn"),
        "broad": ("gouraud", "phong", "blinn_phong"),
        "airplane": ("gouraud", "phong", "blinn_phong")}  # its triangles are too small for flat interiors
SIZES = {"airplane": (320, 240)}  # thin wings: a larger view so that ~3,000 pixels are compared

WHY_MODE = ("measured: every covered pixel within 0.5/255 (8-bit rounding of the same value) — edges too, the "
            "CPU rasteriser breaks ties as llvmpipe does; 2/255 is DESIGN's realistic interior tolerance for "
            "float32 GPU lighting (pow up to α'=480) against float64, while a sign or R·V-for-N·H slip moves "
            "the highlight by tens of levels; edges (silhouettes, for flat every triangle boundary) are not "
            "counted since another driver may resolve pixel-centre ties differently")

MODE_CHECKS = tuple(
    Check(f"{mode}_{case}", "check_view", expected_left, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_MODE, params={**CASES[case], "left_mode": MODES[mode][0], "left_reflection": MODES[mode][1]},
          size=SIZES.get(case, SIZE))
    for case, modes in PLAN.items() for mode in modes
)
TEACHING_CHECKS = (
    Check("gouraud_misses_highlight_coarse", "check_view", expected_phong_highlight,
          Differs(tol=0.1, min_fraction=0.5),
          "teaching point: on a 10-segment sphere Gouraud (GPU) differs from Phong (CPU) by more than 0.1 on "
          "0.90 of the highlight's pixels (measured; 0.64 at 12 segments, 0.02 at 96, 0.0 at 128), so at least "
          "half means the highlight was missed or smeared, not merely shifted",
          params={"tessellation": 10, "left_mode": "gouraud"}, size=SIZE),
    Check("gouraud_converges_fine", "check_view", expected_phong, ImageClose(tol=10 / 255, max_fraction=0.001),
          "teaching point: at 256 segments (triangles about 1 px here) Gouraud's largest difference from Phong "
          "is 9/255, mean 0.4/255 (measured), against 156/255 at 10 segments: the error shrinks with the "
          "triangle size squared; 10/255 is that measured maximum plus one level",
          params={"tessellation": 256, "left_mode": "gouraud"}, size=SIZE),
)
WHY_DISPLAYED = ("the frame the window shows (both views, each its own program state, in an offset sub-view) "
                 "against the CPU shading of each view: as the mode checks, interiors within 8-bit rounding; "
                 "silhouettes (flat: triangle boundaries) and the lights' markers are not counted")
DISPLAYED_CHECKS = tuple(
    Check(f"displayed_{name}", "displayed_views", expected_displayed, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_DISPLAYED, params=p, size=size)
    for name, p, size in (("default", {}, (320, 160)),
                          ("flat_blinn", {"left_mode": "flat", "right_reflection": "blinn_phong"}, (320, 160)),
                          ("stacked", {"right_mode": "flat"}, (150, 300)),  # a tall view: one above the other
                          ("single", {"side_by_side": False, "left_mode": "phong"}, (240, 160)))
)
CHECKS: tuple[Check, ...] = (*MODE_CHECKS, *TEACHING_CHECKS, *DISPLAYED_CHECKS)
