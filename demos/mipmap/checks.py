"""The mipmap demo's declared checks and their CPU sides.

GPU sides (``MipmapDemo.gpu_pyramid``, ``gpu_d``, ``gpu_query_lod``, ``gpu_filtered``,
``gpu_trilinear``) draw the ground plane with GL's samplers into float32 targets. CPU sides read
only ``run.values`` and ``run.size``: the box pyramid, ``D = log2 L`` from the exact footprint
(:mod:`demos.mipmap.ground`), the trilinear lerp of two bilinear levels and GL's single-level
samplers (:mod:`viewer.textures`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.mipmap.frame import frame_image
from demos.mipmap.ground import ground_uv
from demos.mipmap.reference import build_pyramid, mip_level, pack_pyramid, sample_trilinear, texel_derivatives
from demos.mipmap.scene import d_region, ground_of, texture_image
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError, Outcome, Output, _Bounded
from viewer.compare import edge_mask
from viewer.textures import as_float_image, sample_bilinear, sample_nearest


def expected_pyramid(run: CheckRun) -> np.ndarray:
    return pack_pyramid(build_pyramid(texture_image(run.values)))


def expected_d(run: CheckRun) -> np.ndarray:
    return d_region(run.values, run.size)["D"]


def expected_d_clamped(run: CheckRun) -> np.ndarray:
    """``clamp(D, 0, q)`` on the D checks' region: the level the sampler uses (textureQueryLod's x)."""
    r = d_region(run.values, run.size)
    n = texture_image(run.values).shape[1]
    return np.where(r["region"], np.clip(r["D"], 0.0, np.log2(n)), 0.0)


def _expected_image(run: CheckRun, sample) -> dict[str, np.ndarray]:
    exact = ground_uv(ground_of(run.values), run.size)
    cov = exact["covered"]
    img = texture_image(run.values)
    tex = (img.shape[1], img.shape[0])
    out = np.zeros((*cov.shape, 3))
    d = texel_derivatives(exact["deriv"][cov], tex)
    out[cov] = sample(img, exact["uv"][cov], mip_level(d[:, 0], d[:, 1], d[:, 2], d[:, 3]))
    return {"image": out, "covered": cov, "edge": edge_mask(cov.astype(np.int8))}


@dataclass(frozen=True)
class WithinPixelTolerance(_Bounded):
    """Share of compared pixels whose largest channel error exceeds the reference's own per-pixel
    ``tol`` (:mod:`demos.mipmap.frame`: 8-bit rounding plus the change of the CPU colour over the
    bracket of D the GPU's quad differences may give) must be ≤ ``max_fraction``; ``edge`` and
    ``ignore`` pixels are not compared."""

    max_fraction: float
    name: str = "share of pixels over their tol"
    op = "<="
    bound = "max_fraction"

    def evaluate(self, actual: Output, expected: Output) -> Outcome:
        a, e = np.asarray(actual, np.float64), np.asarray(expected["image"], np.float64)
        if a.shape != e.shape:
            raise ValueError(f"GPU output has shape {a.shape}, CPU reference {e.shape}")
        err = np.max(np.abs(a - e), axis=-1)
        valid = ~expected["ignore"] & ~expected["edge"]
        bad = (err > expected["tol"]) & valid
        return self.outcome(float(bad.sum()) / max(int(valid.sum()), 1), np.where(valid, err, 0.0))


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The whole frame on the CPU (labels off): ground, sky, the pyramid strip and the footprint inset."""
    return frame_image(run.values, run.size)


def expected_trilinear(run: CheckRun) -> dict[str, np.ndarray]:
    return _expected_image(run, lambda img, uv, D: sample_trilinear(build_pyramid(img), uv, D))


def expected_filtered(run: CheckRun) -> dict[str, np.ndarray]:
    fn = sample_nearest if run.values.filter == "nearest" else sample_bilinear
    return _expected_image(run, lambda img, uv, D: fn(as_float_image(img), uv))


CHECK_SIZE = (256, 192)
FRAME_SIZE = (240, 160)
YAWED = {"yaw": 30.0, "pitch": 20.0}
WIDE = {"pitch": 45.0, "fov": 120.0, "yaw": 20.0}  # 30 % of the pixels have |d/dx| > |d/dy|
MAGNIFIED = {"period": 20.0}  # D from -2.9 (magnification, near) to 1.6 in the D checks' region
_FRAME_WHY = ("the frame the window draws (render(), labels off) into a view offset by (37, 23) in a larger "
              "framebuffer, against the CPU picture of every pixel: held per pixel to 8-bit rounding plus "
              "the change of the CPU colour over the bracket of D that a 2×2 quad's differences of the exact uv "
              "give (fine or coarse, either pairing) widened by the driver's λ error 0.05; plane outline, "
              "overlay lines and pixels whose bracket straddles a level choice are left out; ")

CHECKS: tuple[Check, ...] = (
    Check("pyramid_checker", "gpu_pyramid", expected_pyramid, MaxRelativeError(1.0 / 255.0, scale=1.0),
          "the driver stores each RGB8 level rounded to 8 bits, one step being 1/255; this checkerboard's "
          "2×2 means are whole 8-bit values, so the CPU box pyramid and build_mipmaps agree to float32 "
          "precision (measured 6e-8); fetching every other texel of the level above instead (nearest "
          "downsampling) is off by 0.93", size=(64, 64), what="image"),
    Check("pyramid_earth_float32", "gpu_pyramid", expected_pyramid, MaxRelativeError(1e-6, scale=1.0),
          "in a float32 texture every level is the exact 2×2 mean of the one above (measured 1.2e-7 over "
          "all 12 levels of the 2048×1024 earth, a few float32 roundings); with 8-bit levels Mesa rounds "
          "half up in two passes per level and the chain drifts from the exact means by up to 4.5/255 at "
          "the 1×1 level, which is why real content is compared in float32; nearest downsampling is off "
          "by 1.0", params={"texture": "earth", "storage": "float32"}, size=(64, 64), what="image"),
    Check("d_dfdx", "gpu_d", expected_d, MaxRelativeError(0.055, scale=1.0, name="max |D_gpu - D_cpu|"),
          "dFdx/dFdy are differences between neighbouring pixels of a 2×2 quad, i.e. the projective "
          "mapping's derivative up to a pixel away; the CPU differences its exact uv the same way (fine "
          "and coarse) and compares only pixels where that alone moves D by ≤ 0.05 (D up to ~4; the rest "
          "towards the horizon, where the quad error reaches 2.4, is left out), + 0.005 for float32; "
          "measured 0.049 with the view offset by (37, 23) in a larger target, as the window has it",
          size=CHECK_SIZE,
          what="image"),
    Check("d_dfdx_yawed", "gpu_d", expected_d, MaxRelativeError(0.055, scale=1.0, name="max |D_gpu - D_cpu|"),
          "as d_dfdx with the view turned 30°, so the footprints are not aligned with the texture axes "
          "(measured 0.051 with the view offset by (37, 23); swapping the terms of L gives 0.53, dropping the "
          "log2 13)", params=YAWED,
          size=CHECK_SIZE, what="image"),
    Check("d_query_lod", "gpu_query_lod", expected_d, MaxRelativeError(0.1, scale=1.0, name="max |λ - D_cpu|"),
          "the driver's own λ (textureQueryLod) is exact at powers of two and approximates log2 in "
          "between (≤ 0.043 measured on affine mappings on llvmpipe), on top of the ≤ 0.05 of the quad "
          "differences in the compared region: 0.1 (measured 0.092; λ of uv scaled by 1.2 gives 0.31)",
          params=YAWED, size=CHECK_SIZE, what="image"),
    Check("trilinear", "gpu_trilinear", expected_trilinear, ImageClose(3.0 / 255.0, 0.01),
          "at the same D, GL's LINEAR_MIPMAP_LINEAR and the CPU's lerp of two bilinear levels differ only "
          "by the sampler's 8-bit weights (measured max 1.4/255, 0 % over 3/255; the nearest level "
          "instead puts 22 % over); with the driver's automatic λ (checked in d_query_lod) 3.5 % of "
          "pixels would be over, up to 7/255, where the checks turn grey", size=CHECK_SIZE, what="image"),
    Check("trilinear_yawed", "gpu_trilinear", expected_trilinear, ImageClose(3.0 / 255.0, 0.01),
          "as trilinear with the view turned 30° (footprints not aligned with the texture axes; "
          "measured max 1.6/255, 0 % over 3/255)", params=YAWED, size=CHECK_SIZE, what="image"),
    Check("frame_trilinear", "gpu_frame", expected_frame, WithinPixelTolerance(0.001),
          _FRAME_WHY + "default view: GL's trilinear at its own λ, the pyramid strip and the footprint inset "
          "(measured 0 pixels over; the insets at lod + 0.5 put 3.9 % over, the footprint window half a "
          "texel off 5.1 %, the ground's texture() with a bias of 0.3 19 %)", size=FRAME_SIZE, what="image"),
    Check("frame_levels", "gpu_frame", expected_frame, WithinPixelTolerance(0.001),
          _FRAME_WHY + "filter=levels: the level NEAREST_MIPMAP_NEAREST picks, in its colour, shaded by the "
          "texture's luminance, and the strip tinted by level (measured 0 over; shade 10 % darker puts "
          "65 % over, the insets at lod + 0.5 4.2 %)", params={"filter": "levels", **YAWED}, size=FRAME_SIZE,
          what="image"),
    Check("frame_D", "gpu_frame", expected_frame, WithinPixelTolerance(0.001),
          _FRAME_WHY + "filter=D: the ramp of D = log2 L from dFdx/dFdy through the level colours "
          "(measured 0 over; D + 0.1 puts 45 % over)", params={"filter": "D"}, size=FRAME_SIZE, what="image"),
    Check("frame_D_2048", "gpu_frame", expected_frame, WithinPixelTolerance(0.001),
          _FRAME_WHY + "filter=D on a 2048² texture (q = 11: the ramp reaches the last level colours "
          "towards the horizon; measured 0 over)", params={"filter": "D", "tex_size": 2048, "squares": 64},
          size=(160, 120), what="image"),
    Check("frame_ripmap", "gpu_frame", expected_frame, WithinPixelTolerance(0.001),
          _FRAME_WHY + "compare=ripmap: the right half is the CPU ripmap drawn through a float texture at "
          "texel centres (exact but for 8 bits; measured 0 over; the image read 0.002 off in uv puts 16 % "
          "over)", params={"compare": "ripmap"},
          size=(160, 120), what="image"),
    Check("d_dfdx_wide", "gpu_d", expected_d, MaxRelativeError(0.055, scale=1.0, name="max |D_gpu - D_cpu|"),
          "as d_dfdx with a 120° field of view looking 45° down, where towards the sides the footprint's "
          "x side is the longer (so L's first term counts; measured 0.049; dFdx 10 % larger gives 0.138)",
          params=WIDE, size=CHECK_SIZE, what="image"),
    Check("trilinear_wide", "gpu_trilinear", expected_trilinear, ImageClose(3.0 / 255.0, 0.002),
          "as trilinear in the wide view, where the exact x derivatives decide L at the sides (measured 0 % "
          "over 3/255; 0.2 % leaves room for a driver's weight rounding; the x derivatives 10 % larger put "
          "0.54 % over)", params=WIDE, size=CHECK_SIZE, what="image"),
    Check("d_query_lod_clamped", "gpu_query_lod_clamped", expected_d_clamped,
          MaxRelativeError(0.1, scale=1.0, name="max |λ' - clamp(D_cpu, 0, q)|"),
          "textureQueryLod's x is the level the sampler uses, λ clamped to [0, q]: in a magnified view "
          "(D from -2.9 to 1.6) it is 0 where λ is negative; the tolerance is d_query_lod's (measured 0.092; "
          "the unclamped λ gives 2.97)", params=MAGNIFIED, size=CHECK_SIZE, what="image"),
    Check("bilinear", "gpu_filtered", expected_filtered, ImageClose(3.0 / 255.0, 0.002),
          "GL_LINEAR at level 0 against the CPU's bilinear formula: the sampler's 8-bit weights cost "
          "≤ 2/255; 0.2 % allows the few far pixels where float32 uv moves a weight across a checker "
          "edge (measured 0.012 %, 4 pixels; uv half a texel off puts 9 % over)",
          params={"filter": "bilinear"}, size=CHECK_SIZE, what="image"),
    Check("nearest", "gpu_filtered", expected_filtered, ImageClose(1.0 / 255.0, 0.002),
          "GL_NEAREST returns one stored texel, so it matches exactly except where uv lands within float32 "
          "rounding of a texel border and the two sides pick neighbouring texels (measured 0.012 %, 4 "
          "pixels; uv half a texel off puts 3 % over)", params={"filter": "nearest"}, size=CHECK_SIZE,
          what="image"),
)
