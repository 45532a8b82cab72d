"""The colour demo's declared checks: GPU sides are methods of the demo (named here), CPU sides here.

Every GPU side computes from the parameters in GLSL (``shaders/color/color.glsl``, ``cmf.glsl``):
the CMF lookup and interpolation (or the analytic fit), the lecture's matrices, sRGB's matrix
built from its primaries and white point, Planck's law, the tone-mapping operators. Inputs that
are data, not formulas (the CIE tables, a buffer of colours to convert, the synthetic HDR scene,
the locus polygon that bounds the fill) go to both sides alike.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.color import reference as ref
from demos.color.scene import BG, XY_RANGE, locus_fan
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError
from viewer.compare import edge_mask


@lru_cache(maxsize=1)
def check_colors() -> dict[str, np.ndarray]:
    """Inputs of the conversion checks, ``(n, 3)`` float64: spectral colours (the CMFs at 380..780 nm
    every 5 nm, which need negative RGB) and seeded random XYZ / RGB triples."""
    rng = np.random.default_rng(6)
    spectral = ref.cmf_xyz(np.arange(380.0, 781.0, 5.0))
    xyz = np.vstack([spectral, rng.uniform(0.0, 1.0, (200, 3))])
    rgb = np.vstack([ref.xyz_to_cie_rgb(spectral), rng.uniform(-0.5, 1.0, (200, 3))])
    # what the GPU reads is float32: the CPU converts the same rounded numbers
    return {"xyz": xyz.astype(np.float32).astype(np.float64), "rgb": rgb.astype(np.float32).astype(np.float64)}


def _gpu_convert(which: int, key: str):
    def run_convert(run: CheckRun) -> np.ndarray:
        return run.demo.convert(check_colors()[key], which)
    run_convert.__name__ = f"convert_{which}"
    return run_convert


def expected_cie_rgb(run: CheckRun) -> np.ndarray:
    return ref.xyz_to_cie_rgb(check_colors()["xyz"])


def expected_cie_xyz(run: CheckRun) -> np.ndarray:
    return ref.cie_rgb_to_xyz(check_colors()["rgb"])


def expected_srgb(run: CheckRun) -> np.ndarray:
    return ref.xyz_to_srgb_linear(check_colors()["xyz"])


def expected_diagram(run: CheckRun) -> dict[str, Any]:
    """The fill at every pixel centre of the check's target (``(h, w, 3)`` in [0, 1], top row first),
    the background outside the locus polygon, and its boundary (±1 px) as the edge mask."""
    w, h = run.size
    v = run.values
    x0, x1, y0, y1 = XY_RANGE
    jj, ii = np.meshgrid(np.arange(w), np.arange(h)[::-1])  # ii: window row from the bottom
    xy = np.stack([x0 + (jj + 0.5) / w * (x1 - x0), y0 + (ii + 0.5) / h * (y1 - y0)], axis=-1)
    poly = locus_fan(v.cmf)[1:-1].astype(np.float64)
    inside = ref.point_in_polygon(xy[..., 0], xy[..., 1], poly)
    img = np.broadcast_to(np.array(BG), (h, w, 3)).copy()
    img[inside] = ref.diagram_color(xy[inside], v.diagram_Y, v.fill, v.mark_out_of_gamut)
    return {"image": img, "edge": edge_mask(inside, 1)}


def expected_hdr(run: CheckRun) -> np.ndarray:
    v = run.values
    return ref.hdr_display(ref.hdr_scene(), v.ev, v.tonemap, v.show_clipping)


def expected_integrals(run: CheckRun) -> np.ndarray:
    v = run.values
    return np.stack([ref.blackbody_xyz(v.temperature, v.cmf), ref.custom_xyz(v.custom, v.cmf)])


def displayed_frame(run: CheckRun) -> np.ndarray:
    """The demo's whole frame as the window draws it (labels off), ``(h, w, 3)`` in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


def expected_frame(run: CheckRun) -> dict[str, Any]:
    """The CPU's diagram fill and HDR panel where the window draws them (:mod:`demos.color.frame`)."""
    from demos.color.frame import frame_reference

    return frame_reference(run.values, run.size)


def custom_integral(run: CheckRun) -> np.ndarray:
    """XYZ of the user spectrum alone, integrated in GLSL: ``(3,)``."""
    return run.demo._integrate(run.values, np.array([[1.0, 0.0]]))[0]


def expected_custom(run: CheckRun) -> np.ndarray:
    return ref.custom_xyz(run.values.custom, run.values.cmf)


#: wavelengths of the spectral-locus check: every half nm, so the GLSL's interpolation between the
#: 1 nm samples is checked as well as the samples themselves
LOCUS_CHECK_NM = np.arange(360.0, 830.01, 0.5)


def expected_locus(run: CheckRun) -> np.ndarray:
    """``(x, y, Y)`` of monochromatic light at :data:`LOCUS_CHECK_NM` (the float32 wavelengths the GPU reads)."""
    lam = LOCUS_CHECK_NM.astype(np.float32).astype(np.float64)
    xyz = ref.normalisation_k(run.values.cmf) * ref.cmf_xyz(lam, run.values.cmf)
    return np.column_stack([ref.xyz_to_xy(xyz), xyz[:, 1]])


DIAGRAM_CASES: dict[str, dict[str, Any]] = {
    "brightest": {},
    "fixed_Y": {"fill": "fixed Y", "diagram_Y": 0.35},
    "fixed_Y_marked": {"fill": "fixed Y", "diagram_Y": 1.0, "mark_out_of_gamut": True},
    "cie1964": {"cmf": "cie1964"},
    "fit": {"cmf": "wyman2013"},
}
HDR_CASES: dict[str, dict[str, Any]] = {
    "clamp_ev0": {"tonemap": "clamp", "ev": 0.0},
    "clamp_over": {"tonemap": "clamp", "ev": 2.0, "show_clipping": True},
    "clamp_under": {"tonemap": "clamp", "ev": -8.0, "show_clipping": True},
    "reinhard": {"tonemap": "reinhard", "ev": 1.5},
    "aces": {"tonemap": "aces", "ev": -0.7, "show_clipping": True},
}
SPECTRUM_CASES: dict[str, dict[str, Any]] = {
    "default": {},
    "warm": {"temperature": 1500.0, "custom": ((380.0, 1.0), (450.0, 0.0), (650.0, 0.5), (830.0, 0.05))},
    "hot_jump": {"temperature": 40000.0, "custom": ((500.0, 0.2), (560.0, 0.2), (560.0, 1.0), (600.0, 0.0),
                                                    (360.0, 0.3))},
    "cie1964_warm": {"cmf": "cie1964", "temperature": 1500.0},
    "fit": {"cmf": "wyman2013"},
    "fit_warm": {"cmf": "wyman2013", "temperature": 1500.0},
}
LOCUS_CASES = {o: {"cmf": o} for o in ref.OBSERVERS}

WHY_DIAGRAM = ("xyY→XYZ→sRGB→gamma in float32 agrees with float64 far below the 8-bit step: measured max "
               "0.500/255 (pure rounding) on every interior pixel of the five cases (tables and fit); the ±1 px "
               "band along the locus boundary is masked (coverage there differs, up to 242/255); a gamma of 2.2 "
               "moves 12-33 % of pixels past 1/255")
WHY_CONVERT = ("a 3×3 product in float32 carries ~1e-7 relative rounding (measured 1.0-1.2e-7 of the largest "
               "value); 1e-5 leaves room for that and catches any wrong or transposed entry (no transpose: 0.41) "
               "and sRGB's matrix left unrounded to IEC 61966-2-1's four decimals (1.1e-4)")
WHY_HDR = ("exposure, tone curve and sRGB gamma in float32, the texture sampled at its texel centres: measured max "
           "0.500/255 (pure rounding), so no pixel may be off by more than 1/255; per-channel Reinhard moves 36 %")
WHY_SPECTRUM = ("471 float32 terms summed in order: relative rounding ~ n·2⁻²⁴ ≈ 3e-5 at worst (measured "
                "0.3-1.1e-6 on the six cases), so 1e-4 bounds the accumulation and still catches the table read "
                "1 nm off (5.8e-3 .. 1.7e-2), the fit in place of the table (8.7e-4 .. 4.1e-2), the 1931 row read "
                "for the 1964 observer (2.8e-2) and a fit lobe weight off by 0.4 % (2.7e-3)")
WHY_LOCUS = ("(x, y, Y) of monochromatic light every 0.5 nm from 360 to 830 nm in float32 against float64: "
             "measured 1.2-4.8e-7 (absolute); 1e-5 catches the table without interpolation between its 1 nm "
             "samples (1.3e-2), read 1 nm off (2.5e-2), the 1931 row for the 1964 observer (0.15), the fit in "
             "place of a table (0.73) and a fit lobe weight off by 0.4 % (9.5e-4)")

WHY_FRAME = ("the whole frame as the window draws it: the fill and the HDR panel in their offset sub-views "
             "(the plots sit inside the panels' margins, the HDR image at x = 271, y = 34 of 480 × 270, so a "
             "sign slip in gl_FragCoord − origin moves them and shifts the zebra stripes); measured max 0.500/255 "
             "(pure rounding) on every compared pixel; the locus boundary (±1 px) is the edge mask and the lines "
             "and dots drawn over the fill are ignored")
WHY_ENDS = ("a spectrum only at the two ends of the integration range (360–361 and 829–830 nm): XYZ is the "
            "end samples' trapezoid weight 1/2 times the CMFs there, so a weight of 1 doubles it; float32 "
            "against float64 measured < 1e-6 relative")

CHECKS: tuple[Check, ...] = tuple(
    [Check(f"diagram_{name}", "diagram_fill", expected_diagram, ImageClose(tol=1.0 / 255, max_fraction=0.0),
           WHY_DIAGRAM, params=p, size=(192, 208)) for name, p in DIAGRAM_CASES.items()]
    + [Check("xyz_to_cie_rgb", _gpu_convert(0, "xyz"), expected_cie_rgb, MaxRelativeError(1e-5), WHY_CONVERT,
             what="buffer"),
       Check("cie_rgb_to_xyz", _gpu_convert(1, "rgb"), expected_cie_xyz, MaxRelativeError(1e-5), WHY_CONVERT,
             what="buffer"),
       Check("xyz_to_srgb", _gpu_convert(2, "xyz"), expected_srgb, MaxRelativeError(1e-5), WHY_CONVERT,
             what="buffer")]
    + [Check(f"hdr_{name}", "hdr_image", expected_hdr, ImageClose(tol=1.0 / 255, max_fraction=0.0), WHY_HDR,
             params=p, size=ref.HDR_SIZE) for name, p in HDR_CASES.items()]
    + [Check(f"spectrum_{name}", "integrate_spectra", expected_integrals, MaxRelativeError(1e-4), WHY_SPECTRUM,
             params=p, what="buffer") for name, p in SPECTRUM_CASES.items()]
    + [Check("frame_default", displayed_frame, expected_frame, ImageClose(tol=1.0 / 255, max_fraction=0.0),
             WHY_FRAME, size=(480, 270)),
       Check("frame_fixed_Y_zebra", displayed_frame, expected_frame, ImageClose(tol=1.0 / 255, max_fraction=0.0),
             WHY_FRAME + "; fixed Y marked out of gamut, clamp at +2 EV with the zebra stripes",
             params={"fill": "fixed Y", "mark_out_of_gamut": True, "show_clipping": True, "ev": 2.0,
                     "tonemap": "clamp", "compare_fit": True}, size=(480, 270)),
       Check("spectrum_ends", custom_integral, expected_custom, MaxRelativeError(1e-4), WHY_ENDS,
             params={"custom": ((360.0, 1.0), (361.0, 0.0), (829.0, 0.0), (830.0, 1.0))}, what="buffer")]
    + [Check(f"locus_{name}", "spectral_locus", expected_locus, MaxRelativeError(1e-5, scale=1.0), WHY_LOCUS,
             params=p, what="buffer") for name, p in LOCUS_CASES.items()]
)
