"""Explain a pixel of the colour demo, worked by the CPU reference (:mod:`demos.color.frame`).

- chromaticity diagram: the pixel's ``(x, y)``, ``XYZ = (xY/y, Y, (1 − x − y)Y/y)``, the linear
  sRGB through the matrix built from sRGB's primaries and D65, the cut of negatives (outside the
  sRGB triangle), the *brightest* scaling or the fixed ``Y``, and the sRGB transfer function;
- HDR panel: the scene's radiance at the pixel (bilinear), the exposure ``2^EV``, the tone
  curve, the transfer function and the zebra stripes;
- spectra plot: the wavelength under the pixel and the curves' values there (lines: no colour
  to compare).
"""

from __future__ import annotations

import numpy as np

from demos.color import frame as fr
from demos.color import reference as ref
from demos.color.scene import SPEC_RANGE
from viewer.explain import ExplainStep, Explanation

TOL = 1.0 / 255  # the diagram and HDR checks' tolerance
XYY = r"X = \frac{x\,Y}{y},\quad Z = \frac{(1 - x - y)\,Y}{y}"
ENCODE = r"c' = 12.92\,c\ (c \le 0.0031308),\quad 1.055\,c^{1/2.4} - 0.055"
TONE = {"clamp": r"c = \mathrm{clamp}(2^{EV} L, 0, 1)",
        "reinhard": r"c = \frac{2^{EV} L}{1 + Y(2^{EV} L)},\ Y = 0.2126 R + 0.7152 G + 0.0722 B",
        "aces": r"c = \frac{x (2.51 x + 0.03)}{x (2.43 x + 0.59) + 0.14},\ x = 2^{EV} L"}


def _inside(r, gx: float, gy: float) -> bool:
    return r[0] <= gx < r[0] + r[2] and r[1] <= gy < r[1] + r[3]


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], scale: float = 1.0) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    h = size[1]
    gx, gy = pixel[0] + 0.5, h - pixel[1] - 0.5  # the pixel's centre, GL's y up
    L = fr.frame_layout(size, scale)
    if _inside(L.diagram_plot, gx, gy):
        return _diagram(values, pixel, L.diagram_plot, gx, gy, h / 540)
    if _inside(L.hdr_image, gx, gy):
        return _hdr(values, pixel, L.hdr_image, gx, gy)
    if _inside(L.spectra_plot, gx, gy):
        return _spectra(values, pixel, L.spectra_plot, gx)
    return Explanation(tuple(pixel), (ExplainStep("outside the three plots", "", {}),), None,
                       note="a panel's title, axes or margin: nothing computed here")


def _diagram(values, pixel, rect, gx, gy, scale) -> Explanation:
    xy = fr.plot_xy(rect, np.array(gx), np.array(gy))
    steps = [ExplainStep("the chromaticity under the pixel", r"(x, y) = (x_0, y_0) + t\,(x_1 - x_0, y_1 - y_0)",
                         {"t": np.array([(gx - rect[0]) / rect[2], (gy - rect[1]) / rect[3]]), "(x, y)": xy})]
    inside = bool(fr.inside_locus(values, xy[None])[0])
    steps.append(ExplainStep("inside the spectral locus (the colours light can have)?", "",
                             {"inside": inside, "observer": ref.OBSERVER_TITLES[values.cmf]}))
    if not inside:
        return Explanation(tuple(pixel), tuple(steps), None, note="outside the locus: no colour there")
    Y = float(values.diagram_Y)  # with "brightest" the scaling below makes Y irrelevant
    xyz = ref.xy_Y_to_xyz(xy, Y)
    steps.append(ExplainStep("xyY to XYZ", XYY, {"Y": Y, "XYZ": xyz}))
    M = ref.srgb_matrices()[1]
    rgb = M @ xyz
    steps.append(ExplainStep("XYZ to linear sRGB (the matrix from sRGB's primaries and D65)",
                             r"(R, G, B)^T = M_{XYZ \to sRGB}\,(X, Y, Z)^T", {"M": M, "RGB": rgb}))
    negative = bool(np.any(rgb < 0))
    cut = np.maximum(rgb, 0.0)
    steps.append(ExplainStep("outside the sRGB triangle a component is negative: cut it to 0",
                             r"c = \max(c, 0)", {"negative": negative, "RGB": cut}))
    if values.fill == "brightest":
        cut = cut / max(float(cut.max()), 1e-12)
        steps.append(ExplainStep("the brightest colour of that chromaticity", r"c = c / \max(R, G, B)", {"RGB": cut}))
    enc = ref.srgb_encode(cut)
    steps.append(ExplainStep("the sRGB transfer function (clamped to [0, 1])", ENCODE, {"sRGB": enc}))
    if values.mark_out_of_gamut and negative:
        enc = enc * 0.45
        steps.append(ExplainStep("marked out of gamut: shown at 45 %", r"c' = 0.45\,c'", {"sRGB": enc}))
    value = ref.diagram_color(xy, values.diagram_Y, values.fill, values.mark_out_of_gamut)
    edge = bool(fr.diagram_overlay(values, rect, scale, np.array([gx]), np.array([gy]))[0])
    ring = [fr.inside_locus(values, fr.plot_xy(rect, np.array(gx + dx), np.array(gy + dy))[None])[0]
            for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    edge |= not all(ring)  # the locus boundary: the fan's coverage, as the checks mask it
    return Explanation(tuple(pixel), tuple(steps), np.asarray(value, float), tolerance=TOL, edge=edge)


def _hdr(values, pixel, rect, gx, gy) -> Explanation:
    uv = fr.hdr_uv(rect, np.array(gx), np.array(gy))
    radiance = fr.hdr_sample(uv[None])[0]
    steps = [ExplainStep("the scene's radiance at the pixel (linear sRGB, bilinear between texels)",
                         r"L = \mathrm{texture}(u, v)", {"(u, v)": uv, "L": radiance})]
    exposed = ref.expose(radiance, values.ev)
    steps.append(ExplainStep("exposure", r"L_e = 2^{EV}\,L", {"2^EV": 2.0 ** values.ev, "L_e": exposed}))
    mapped = ref.tonemap(exposed[None], values.tonemap)[0]
    steps.append(ExplainStep(f"tone mapping: {values.tonemap}", TONE[values.tonemap], {"c": mapped}))
    enc = ref.srgb_encode(mapped)
    steps.append(ExplainStep("the sRGB transfer function", ENCODE, {"sRGB": enc}))
    local = (int(np.floor(gx - rect[0])), int(np.floor(gy - rect[1])))
    value = fr.hdr_pixels(values, radiance[None], (np.array([local[0]]), np.array([local[1]])))[0]
    if values.show_clipping:
        over, under = ref.clipping(exposed[None], mapped[None])
        steps.append(ExplainStep("zebra stripes where the display clips (red: a channel at 1, blue: all "
                                 "below half an 8-bit step)", r"\mathrm{stripe} = (i + j) \bmod 8 < 4",
                                 {"(i, j)": local, "over": bool(over[0]), "under": bool(under[0]), "shown": value}))
    return Explanation(tuple(pixel), tuple(steps), np.asarray(value, float), tolerance=TOL)


def _spectra(values, pixel, rect, gx) -> Explanation:
    l0, l1, _, _ = SPEC_RANGE
    lam = l0 + (gx - rect[0]) / rect[2] * (l1 - l0)
    cmf = ref.cmf_xyz(np.array([lam]), values.cmf)[0]
    peak = ref.cmf_xyz(ref.WAVELENGTHS, values.cmf)[:, 2].max()
    vals: dict = {"lambda (nm)": lam, "xbar, ybar, zbar": cmf, "drawn (÷ max zbar)": cmf / peak}
    if values.show_blackbody:
        b = ref.planck(ref.WAVELENGTHS, values.temperature)
        vals["B(lambda, T) / max"] = float(ref.planck(np.array([lam]), values.temperature)[0] / b.max())
    if values.show_custom:
        vals["user spectrum"] = float(ref.custom_spectrum(ref.sort_nodes(values.custom), np.array([lam]))[0])
    steps = (ExplainStep("the wavelength under the pixel and the curves there: the colour-matching functions, "
                         "Planck's law, the user spectrum",
                         r"B(\lambda, T) = \frac{2hc^2}{\lambda^5}\,\frac{1}{e^{hc/(\lambda k T)} - 1}", vals),)
    return Explanation(tuple(pixel), steps, None, note="the spectra plot: curves drawn as lines, compare the numbers")
