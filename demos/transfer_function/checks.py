"""The transfer-function demo's declared checks and their CPU sides.

The GPU side is ``gpu_image`` (named as a string): the very frame the window draws
(``raycast.frag`` with the demo's uniforms), at the check's size, from the demo's starting
camera. The CPU sides are the float64 ray caster (:func:`~demos.transfer_function.scene.cpu_image`)
on the same parameters, or every ray's samples composited by one of the two recurrences.
"""

from __future__ import annotations

import numpy as np

from demos.transfer_function.raycast import hit_mask, ray_samples, skip_counts, skipped_cells_picture
from demos.transfer_function.reference import composite_back_to_front, composite_front_to_back, over_background
from demos.transfer_function.scene import cast_settings, check_camera, cpu_image, volume_of
from demos.transfer_function.skipping import minmax_grid
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, Differs, ImageClose, MaxRelativeError, ScalarAtMost


def _expected_image(run: CheckRun) -> np.ndarray:
    return cpu_image(run.values, run.size)


def _composited(run: CheckRun, composite) -> np.ndarray:
    """Every ray's samples (:func:`ray_samples`) composited by ``composite``, over the background:
    ``(h, w, 3)`` float64."""
    view, proj = check_camera(run.size)
    w, h = run.size
    colors, alphas, _ = ray_samples(volume_of(run.values).data, view, proj, run.size, **cast_settings(run.values))
    c, a = composite(colors, alphas)
    return over_background(c, a, run.values.background).reshape(h, w, 3)


def _cpu_back_to_front(run: CheckRun) -> np.ndarray:
    return _composited(run, composite_back_to_front)


def _cpu_front_to_back(run: CheckRun) -> np.ndarray:
    return _composited(run, composite_front_to_back)


def _cpu_post(run: CheckRun) -> np.ndarray:
    return cpu_image(run.values, run.size, classification="post")


def _cpu_skipped_cells(run: CheckRun) -> np.ndarray:
    """How many empty macro cells each ray skips, by the numpy 3D-DDA walk (``(h, w)`` int64)."""
    view, proj = check_camera(run.size)
    return skip_counts(volume_of(run.values).data, view, proj, run.size, **cast_settings(run.values))


def _cpu_skipped_picture(run: CheckRun) -> np.ndarray:
    """The skipped-cells view from the numpy walk's counts: heat where a ray has samples, else background."""
    view, proj = check_camera(run.size)
    settings = cast_settings(run.values)
    data = volume_of(run.values).data
    res = minmax_grid(data, int(run.values.macro_cell)).res
    return skipped_cells_picture(_cpu_skipped_cells(run), hit_mask(view, proj, run.size, **settings), res,
                                 run.values.background)


def _no_difference(run: CheckRun) -> float:
    return 0.0


_QUIET = {"show_editor": False, "show_box": False, "render_scale": 1.0}
# every transfer-function preset on a volume it suits, both classifications, with and without shading
SKIP_CASES = {
    "frog_tissues": {"volume": "frog", "resolution": 64, "classification": "pre", "shading": True},
    "frog_skeleton": {"volume": "frog", "resolution": 64, "classification": "post", "shading": False},
    "frog_organs": {"volume": "frog", "resolution": 64, "classification": "pre", "shading": False,
                    "termination": 0.5},
    "ramp": {"volume": "synthetic", "resolution": 48, "classification": "post", "shading": True},
    "iso_band": {"volume": "marschner_lobb", "resolution": 41, "classification": "post", "shading": False},
    "bands": {"volume": "marschner_lobb", "resolution": 41, "classification": "pre", "shading": True},
    "layers": {"volume": "synthetic", "resolution": 48, "classification": "post", "shading": False,
               "macro_cell": 4},
}
ML_CHECK = {"volume": "marschner_lobb", "resolution": 41, "tf_preset": "bands", "step": 0.012,
            "shading": False, **_QUIET}
FROG_CHECK = {"volume": "frog", "resolution": 40, "tf_preset": "frog_tissues", "step": 0.01, "shading": False,
              **_QUIET}
CHECK_SIZE = (96, 96)

CHECKS: tuple[Check, ...] = (
    Check("cpu_front_to_back_equals_back_to_front", _cpu_back_to_front, _cpu_front_to_back,
          MaxRelativeError(1e-6, scale=1.0),
          "both recurrences sum the same c_i Π T_j in float64 (measured difference ~1e-16), so anything "
          "over 1e-6 is a wrong recurrence, not rounding",
          params=ML_CHECK, size=(64, 64)),
    *(Check(f"gpu_{cls}_{comp}", "gpu_image", _expected_image, ImageClose(3 / 255, 0.01),
            "measured on llvmpipe: every pixel within 1/255 of the float64 ray caster (float32 textures "
            "are filtered with exact weights there, and the GPU's float32 ray follows the CPU's); 3/255 "
            "on 99 % of pixels leaves room for samples that fall on the other side of the box's exit "
            "plane or of the termination threshold, and for 8-bit filter weights on other GPUs, while a "
            "wrong recurrence, opacity correction or texel offset moves most pixels by far more",
            params=ML_CHECK | {"classification": cls, "compositing": comp}, size=CHECK_SIZE)
      for cls in ("post", "pre") for comp in ("front_to_back", "back_to_front")),
    Check("gpu_frog_pre_shaded", "gpu_image", _expected_image, ImageClose(3 / 255, 0.01),
          "the labelled frog with gradient shading covers the pre-classified RGBA texture and the central "
          "differences; measured within 1/255 everywhere, so the same budget as the Marschner-Lobb checks",
          params=FROG_CHECK | {"classification": "pre", "shading": True}, size=CHECK_SIZE),
    Check("gpu_frog_post_nearest", "gpu_image", _expected_image, ImageClose(3 / 255, 0.01),
          "labels through the transfer-function table with nearest reconstruction: the table must be exact "
          "at value 0 (air), or a haze of α ≈ 1e-3 per sample dims 12 % of the pixels by up to 18/255 (seen "
          "when the table was tabulated at texel centres); measured: a handful of pixels off where a "
          "sample falls on the other side of a voxel face in float32",
          params=FROG_CHECK | {"classification": "post", "reconstruction": "nearest"}, size=CHECK_SIZE),
    Check("gpu_early_termination", "gpu_image", _expected_image, ImageClose(3 / 255, 0.01),
          "rays stop once 50 % opaque, so the image shows only the first surfaces, dimmed by half; at the "
          "default 0.99 a shader that never stops early passes every other check, here it moves 13.6 % "
          "of the pixels (half the frog) past 3/255; measured: every pixel within 1/255 of the reference",
          params=FROG_CHECK | {"classification": "pre", "termination": 0.5}, size=CHECK_SIZE),
    *(Check(f"skipping_unchanged_{preset}", "gpu_skip_difference", _no_difference, ScalarAtMost(1 / 255),
            "a skipped cell holds only samples of opacity 0, so skipping changes no pixel: the GPU's frame with "
            "skipping equals its frame without it (measured: identical, 0/255); 1/255 allows a different "
            "rounding of the same sum, while a sample skipped wrongly (no one-voxel padding, a wrong DDA "
            "step) removes a surface",
            params=_QUIET | {"tf_preset": preset, "step": 0.01, **case}, size=CHECK_SIZE, what="scalar")
      for preset, case in SKIP_CASES.items()),
    Check("gpu_skipped_cells_equal_cpu", "gpu_skipped_cells", _cpu_skipped_cells, Agreement(0.99),
          "the shader's 3D-DDA walks the same macro cells as the float64 walk and skips the same empty ones "
          "(early termination ending both walks); measured: 1 pixel in 9216 differs by one cell, where the ray "
          "grazes a cell's edge, so 99 % must agree while a wrong step or exit moves most rays",
          params=FROG_CHECK | {"resolution": 64, "tf_preset": "frog_skeleton"}, size=CHECK_SIZE, what="labels"),
    Check("gpu_skipped_cells_with_skipping_off", "gpu_skipped_cells", _cpu_skipped_cells, Agreement(0.99),
          "with skipping off the heat view still shows the cells a skipping ray would jump (the walk runs for "
          "the view, the image takes every sample): the same counts as the numpy walk, as above",
          params=FROG_CHECK | {"resolution": 64, "tf_preset": "frog_skeleton", "skipping": False}, size=CHECK_SIZE,
          what="labels"),
    Check("skipped_cells_view", "gpu_skipped_picture", _cpu_skipped_picture,
          ImageClose(tol=2 / 255, max_fraction=0.002),
          "the heat view as the window draws it: heat(skipped / ⌈|res|⌉) where the ray takes samples, the "
          "background where it misses the box (a ray with no samples is not a black 'no cells skipped'); "
          "measured: 1 pixel in 9216 off by one cell (a ray grazing a cell's edge); 0.2 % allowed, while the "
          "rim of one-sample rays (0.6 %) drawn as background must fail",
          params=FROG_CHECK | {"resolution": 64, "tf_preset": "frog_skeleton", "show": "skipped_cells"},
          size=CHECK_SIZE),
    Check("frog_pre_differs_from_post", "gpu_image", _cpu_post, Differs(8 / 255, 0.10),
          "teaching point: post-interpolative classification of labels paints false tissues on every "
          "boundary; the GPU's pre-interpolative frog differs from the post-interpolative reference by "
          "> 8/255 on 22.6 % of its pixels (the frog covers about a quarter of the image), so at least "
          "10 % must",
          params=FROG_CHECK | {"classification": "pre"}, size=CHECK_SIZE),
)
