"""The reconstruction demo's declared checks and their CPU sides.

GPU sides are the demo's own passes (``gpu_*`` in demo.py): the curves ``curve.vert`` draws (read
back by transform feedback), the very textures ``recon.frag`` writes for the images on screen,
and ``show.frag``'s clamped or false-colour display of them. CPU sides use only ``reference.py``
and the run's values. Measured values (llvmpipe, float32) are quoted in each ``why``.
"""

from __future__ import annotations

import numpy as np

from demos.reconstruction import reference as ref
from demos.reconstruction import scene
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError, ScalarAtLeast

# not the defaults: every parameter must reach GLSL
KERNEL_CASE = {"sigma": 0.4, "g_radius": 1.3, "B": 0.2, "C": 0.4, "a": 3}
ON_LINE = {"filter": "mitchell", "B": 0.2, "C": 0.4, "samples": "grid"}    # B + 2C = 1, not the default point
MARGIN = 3  # samples from the border left out of the ramp checks (the border has fewer samples)


def displayed_frame(run: CheckRun) -> np.ndarray:
    """The demo's whole frame as the window draws it (labels off), ``(h, w, 3)`` in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The four image panels where the window shows them (:mod:`demos.reconstruction.frame`)."""
    from demos.reconstruction.frame import frame_reference

    return frame_reference(run.values, run.size)


def expected_plot(run: CheckRun) -> dict[str, np.ndarray]:
    """The plot box drawn by the CPU (:mod:`demos.reconstruction.plot_frame`)."""
    from demos.reconstruction.plot_frame import plot_reference

    return plot_reference(run.values, run.size)


WHY_PLOT = ("the plot as the window draws it: the CPU's kernels as thick_lines.geom's quads (max(width, 1) px, "
            "square caps), the grid, the axes and both backgrounds; measured 0-2 pixels of 184 000 off (ties "
            "on a curve's border), so 0.1 %; lines of at most 1 px, or a normal not at right angles, move "
            "1.2-4 % of the pixels")
WHY_FRAME = ("the image panels as the window shows them, each in its offset sub-view: recon.frag's textures "
             "through show.frag, scaled into the panel (nearest at ≥ 1:1, bilinear in a thumbnail); measured "
             "max 0.50/255 (8-bit rounding) on every pixel of the four panels, so 1.5/255; the words over the "
             "frame are ignored")


def _xs(xr: tuple[float, float]) -> np.ndarray:
    dx = (xr[1] - xr[0]) / scene.CURVE_POINTS
    return xr[0] + (np.arange(scene.CURVE_POINTS) + 0.5) * dx


def cpu_kernels(run: CheckRun) -> np.ndarray:
    xs = _xs(scene.KERNEL_X)
    return np.stack([ref.filter_of(run.values, n)[0](xs) for n in ref.FILTER_NAMES])


def cpu_steps(run: CheckRun) -> np.ndarray:
    xs = _xs(scene.STEP_X)
    return np.stack([ref.step_response(ref.filter_of(run.values, n)[0], xs) for n in ref.FILTER_NAMES])


def cpu_image(run: CheckRun) -> np.ndarray:
    """The top-left image on the CPU, ``(OUT, OUT, 4)`` = (I, Σ f)."""
    img, wsum = ref.reconstruct_content(run.values, run.values.row1, return_weights=True)
    return np.concatenate([img, wsum[..., None]], axis=-1)


def cpu_sums(run: CheckRun) -> np.ndarray:
    d = cpu_image(run)
    return np.concatenate([d[..., :3] * d[..., 3:], d[..., 3:]], axis=-1)


def cpu_shown(run: CheckRun) -> np.ndarray:
    d = cpu_image(run)
    if run.values.display == "clamp":
        return np.clip(d[..., :3], 0.0, 1.0)
    return ref.false_colour(d[..., :3], d[..., 3])


def ramp_samples(values) -> tuple[np.ndarray, np.ndarray]:
    """Regular-grid samples of the ramp ``L = (x, y, 0.7)`` (sample units): ``(n², 3)``, ``(n², 2)``."""
    n = ref.OUT // int(values.factor)
    pos = ref.sample_positions(n, jittered=False)
    return np.column_stack([pos, np.full(len(pos), 0.7)]), pos


def interior(data: np.ndarray, values) -> np.ndarray:
    """The pixels at least ``MARGIN`` samples from the border (all of the filter's reach has samples)."""
    m = MARGIN * int(values.factor)
    return data[m:-m, m:-m]


def exact_ramp(run: CheckRun) -> np.ndarray:
    """What a filter that reproduces linear functions gives: ``(x, y, 0.7, Σ f = 1)`` at each interior pixel."""
    s = (ref.OUT // int(run.values.factor)) / ref.OUT
    c = (np.arange(ref.OUT) + 0.5) * s
    y, x = np.meshgrid(c, c, indexing="ij")
    return interior(np.stack([x, y, np.full_like(x, 0.7), np.ones_like(x)], axis=-1), run.values)


def cpu_ramp(run: CheckRun) -> np.ndarray:
    """The CPU reference's reconstruction of the ramp (the CPU side of partition of unity)."""
    vals, pos = ramp_samples(run.values)
    f, r = ref.filter_of(run.values)
    n = ref.OUT // int(run.values.factor)
    img, wsum = ref.reconstruct(vals, pos, f, r, (ref.OUT, ref.OUT), (n, n), return_weights=True)
    return interior(np.concatenate([img, wsum[..., None]], axis=-1), run.values)


def gpu_ramp_ripple(run: CheckRun) -> float:
    """Largest ``|I_x − x|`` of the GPU's ramp, in samples."""
    return float(np.abs(run.demo.gpu_ramp(run)[..., 0] - exact_ramp(run)[..., 0]).max())


def figures_of(data: np.ndarray, values) -> np.ndarray:
    """``[overshoot, undershoot, 10–90 % width (samples)]`` of the left edge of the "edge" square, on the
    image's middle row from the left border to the centre (the edge lies half-way between samples)."""
    n = ref.OUT // int(values.factor)
    row = data[ref.OUT // 2, : ref.OUT // 2, :3].mean(axis=-1)
    xs = (np.arange(ref.OUT // 2) + 0.5) * n / ref.OUT
    return ref.edge_figures(row, xs)


def cpu_edge_figures(run: CheckRun) -> np.ndarray:
    return figures_of(ref.reconstruct_content(run.values, "edge"), run.values)


# [overshoot, undershoot, 10–90 % width] measured on the ×4 image (pixels 1/4 sample apart, so the
# widths are those of the pixel profile, e.g. tent 0.85 against 0.80 for the continuous step response)
EDGE_FIGURES = {"box": "0, 0, 0.20", "tent": "0, 0, 0.85", "gaussian": "0, 0, 1.05", "mitchell": "3.5 %, 3.5 %, 0.88",
                "lanczos": "8.1 %, 8.1 %, 0.74"}


def _edge_check(name: str) -> Check:
    return Check(
        f"edge_figures_{name}", "gpu_edge_figures", cpu_edge_figures, MaxRelativeError(1e-4, scale=1.0),
        f"ringing (overshoot, undershoot) and blur (10–90 % width, samples) of {name}'s GPU image of the "
        f"square's edge — {EDGE_FIGURES[name]} — equal the CPU's to float32 rounding (measured ≤ 4e-7; "
        "1e-4 is far below the smallest figure shown, 0.1 %)",
        params={"filter": name, "row1": "edge", "samples": "grid", "factor": "4"}, what="buffer")


CHECKS: tuple[Check, ...] = (
    Check("kernels_glsl", "gpu_kernels", cpu_kernels, MaxRelativeError(1e-5, scale=1.0),
          "filters.glsl's five kernels (as curve.vert draws them, read by transform feedback) equal "
          "reference.py at 640 x's per kernel, σ 0.4, r 1.3, B 0.2, C 0.4, a 3; float32 sin/exp/cubics "
          "differ by 8e-7 (measured), 1e-5 is the brief's bound", params=KERNEL_CASE, what="buffer"),
    Check("step_responses_glsl", "gpu_steps", cpu_steps, MaxRelativeError(1e-5, scale=1.0),
          "each filter's reconstruction of the unit step, summed in curve.vert, equals reference.py "
          "(measured 1.3e-6; 1e-5 as for the kernels)", params=KERNEL_CASE, what="buffer"),
    Check("image_grid", "gpu_image", cpu_image, MaxRelativeError(1e-5, scale=1.0),
          "the zone plate recon.frag reconstructs on screen (Mitchell, 64² grid samples, ×4), I and Σ f, "
          "equals reference.reconstruct (measured 1.3e-6: float32 sums of ≤ 25 terms of size ≤ 1)",
          params={"filter": "mitchell", "row1": "zone plate", "factor": "4"}, what="image"),
    Check("image_jittered_sums", "gpu_sums", cpu_sums, MaxRelativeError(1e-5, scale=1.0),
          "the photo from jittered samples with Lanczos 3 (×8): Σ f L and Σ f equal the CPU's (measured "
          "1.2e-6). The sums are compared, not their ratio: Σ f comes near 0 here, where I = Σ f L / Σ f "
          "amplifies float32 rounding (the demo's point about negative lobes)",
          params={"filter": "lanczos", "a": 3, "row1": "photo", "factor": "8", "samples": "jittered",
                  "seed": 3}, what="image"),
    Check("image_holes", "gpu_image", cpu_image, MaxRelativeError(1e-5, scale=1.0),
          "box filter (radius ½) on jittered samples, ×2: the pixels with no sample in reach get Σ f = 0 "
          "and I = 0 on both sides; elsewhere I agrees to float32 rounding (measured 8e-8, 1e-5 as above)",
          params={"filter": "box", "row1": "zone plate", "factor": "2", "samples": "jittered", "seed": 5}),
    Check("shown_holes", "gpu_shown", cpu_shown, ImageClose(tol=1e-4, max_fraction=1e-3),
          "the same holes through show.frag's false colour are magenta where reference.false_colour says so "
          "(measured 0 pixels off; 1e-3 as for the out-of-range display)",
          params={"filter": "box", "row1": "zone plate", "factor": "2", "samples": "jittered", "seed": 5,
                  "display": "out of range"}),
    Check("shown_clamped", "gpu_shown", cpu_shown, MaxRelativeError(1e-5, scale=1.0),
          "show.frag's display of the Lanczos zone plate, clamped to [0, 1], equals clip(CPU image) "
          "(measured 4e-7)", params={"filter": "lanczos", "row1": "zone plate", "display": "clamp"}),
    Check("shown_out_of_range", "gpu_shown", cpu_shown, ImageClose(tol=1e-4, max_fraction=1e-3),
          "show.frag's false colour of the photo through Lanczos 3 (a channel < 0: blue, > 1: red, by how far) "
          "equals reference.false_colour on every pixel but those within float32 rounding of 0 or 1, whose "
          "colour may flip (measured 0 of 65536 pixels off; 1e-3 allows 65)",
          params={"filter": "lanczos", "a": 3, "row1": "photo", "display": "out of range"}),
    Check("shown_out_of_range_edge", "gpu_shown", cpu_shown, ImageClose(tol=1e-4, max_fraction=1e-3),
          "the same display of the white square through Lanczos 3: its inside is exactly 1 (grey, not red) and "
          "its rings leave [0, 1] on both sides (measured 0 pixels off)",
          params={"filter": "lanczos", "a": 3, "row1": "edge", "display": "out of range"}),
    Check("unity_cpu", cpu_ramp, exact_ramp, MaxRelativeError(1e-12, scale=64.0),
          "partition of unity, CPU: Mitchell with B + 2C = 1 (B 0.2, C 0.4) on the grid reproduces the "
          "ramp (x, y) and the constant 0.7 with Σ f = 1 in the interior (measured 4e-16 of 64 samples: "
          "float64 rounding)", params=ON_LINE, what="image"),
    Check("unity_gpu", "gpu_ramp", exact_ramp, MaxRelativeError(1e-6, scale=64.0),
          "partition of unity, GPU: recon.frag with the same samples gives x, y, 0.7 and Σ f = 1 (measured "
          "3.6e-7 of the 64-sample range: float32 rounding of coordinates ≤ 64)", params=ON_LINE, what="image"),
    Check("ripple_off_line", gpu_ramp_ripple, exact_ramp, ScalarAtLeast(0.08),
          "off the line (B = C = 0, B + 2C = 0) the GPU's ramp ripples at the sample frequency: "
          "0.0820 samples at these pixel centres (measured; the CPU gives 0.08203, the continuous "
          "maximum |B + 2C − 1| / (6√3) = 0.0962 falls between pixels): the unity checks above are not vacuous",
          params={"filter": "mitchell", "B": 0.0, "C": 0.0, "samples": "grid"}, what="scalar"),
    *(_edge_check(n) for n in ref.FILTER_NAMES),
    Check("plot_kernels", displayed_frame, expected_plot, ImageClose(tol=2 / 255, max_fraction=0.001), WHY_PLOT,
          params={"view": "kernels"}, size=(640, 360)),
    Check("plot_step_response", displayed_frame, expected_plot, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_PLOT + "; the step responses in the top-left panel of the default view (an offset sub-view)",
          params={"plot": "step response", "filter": "lanczos", "compare": "box"}, size=(480, 320)),
    Check("frame_thumbnails", displayed_frame, expected_frame, ImageClose(tol=1.5 / 255, max_fraction=0.0),
          WHY_FRAME + "; 112-pixel thumbnails of the default view (bilinear minification)", size=(480, 320)),
    Check("frame_images_magnified", displayed_frame, expected_frame, ImageClose(tol=1.5 / 255, max_fraction=0.0),
          WHY_FRAME + "; the images view with 256-pixel panels at 1:1 (nearest), jittered, out-of-range colours",
          params={"view": "images", "display": "out of range", "samples": "jittered", "filter": "lanczos",
                  "row1": "edge"}, size=(560, 640)),
)
