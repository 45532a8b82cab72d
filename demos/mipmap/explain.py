"""Explain a pixel of the mipmap view (lecture section 7): the uv under it, the derivatives in texels
per pixel, ``L``, ``D = log2 L``, and what the filter does with them (the two levels of trilinear
and their weights, the level the hardware picks, the D ramp, the ripmap's ``D_u, D_v``); or which
level of the pyramid strip, or which texel of the footprint inset, the pixel shows.

Worked by the CPU picture of the frame (:mod:`demos.mipmap.frame`, the same as the displayed-frame
checks), with the tolerance those checks give the pixel: 8-bit rounding plus the change of the
colour over the D that the GPU's 2×2 quad differences may give. Overlay lines, the plane's
outline and pixels where the GPU may pick either of two levels are edges.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.mipmap.frame import frame_pixels, layouts, pyramid_of, window_uv
from demos.mipmap.reference import LEVEL_COLORS, ripmap_levels, trilinear_weights
from viewer.explain import ExplainStep, Explanation
from viewer.params import Values
from viewer.textures import sample_bilinear

PARTS = ("sky", "ground", "ripmap half", "mip pyramid strip", "pixel footprint inset", "inset background",
         "colour bar")
F_UV = r"(u, v, 1)^T \sim H\,(x, y, 1)^T"
F_DERIV = (r"\frac{\partial u}{\partial x} = w\,\frac{H_{00} - u\,H_{20}}{H_2 \cdot p},\;"
           r"\frac{\partial v}{\partial x} = h\,\frac{H_{10} - v\,H_{20}}{H_2 \cdot p},\;"
           r"\frac{\partial u}{\partial y} = w\,\frac{H_{01} - u\,H_{21}}{H_2 \cdot p},\;"
           r"\frac{\partial v}{\partial y} = h\,\frac{H_{11} - v\,H_{21}}{H_2 \cdot p}")
F_L = (r"L = \max\left(\sqrt{\left(\frac{du}{dx}\right)^2 + \left(\frac{dv}{dx}\right)^2},\;"
       r"\sqrt{\left(\frac{du}{dy}\right)^2 + \left(\frac{dv}{dy}\right)^2}\right)")
F_PICK = r"k = \mathrm{clamp}(\lceil \lambda + \tfrac{1}{2} \rceil - 1,\, 0,\, q),\;\lambda \approx D"
F_RAMP = r"d = \min(D, q),\; k = \lfloor d \rfloor,\; c = (1 - (d - k))\,c_k + (d - k)\,c_{k+1}"
F_LEVELS = r"D_c = \mathrm{clamp}(D, 0, q),\; d_0 = \lfloor D_c \rfloor,\; d_1 = \min(d_0 + 1, q),\; t = D_c - d_0"


def _ground_steps(values: Values, f: dict[str, Any], i: int, has_aniso: bool) -> list[ExplainStep]:
    g, gc = f["ground"], f["ground_colour"]
    pyr = pyramid_of(values)
    th, tw = pyr[0].shape[:2]
    uv, d = g["uv"][i], g["deriv"][i]
    steps = [
        ExplainStep("the pixel centre in window coordinates (y up)", r"p = (x + \tfrac{1}{2},\; y + \tfrac{1}{2})",
                    {"p": g["p"][i]}),
        ExplainStep("the texture coordinates under it: the ground's projective mapping", F_UV,
                    {"(u, v)": uv, "in texels (u w, v h)": uv * np.array([tw, th])}),
        ExplainStep("the screen-space derivatives, in texels per pixel (the footprint's sides)", F_DERIV,
                    {"du/dx, dv/dx": d[:2], "du/dy, dv/dy": d[2:]}),
        ExplainStep("the footprint's size L (its longer side)", F_L,
                    {"|d/dx|": g["lx"][i], "|d/dy|": g["ly"][i], "L": g["L"][i]}),
        ExplainStep("the level of detail (D < 0: magnification)", r"D = \log_2 L",
                    {"D": g["D"][i], "D from dFdx/dFdy in a 2×2 quad, between": (g["D_lo"][i], g["D_hi"][i])}),
    ]
    filt, q = values.filter, g["q"]
    if f["part"][i] == 2:
        du, dv = (float(a) for a in ripmap_levels(*d))
        steps.append(ExplainStep("the ripmap's levels along u and v (CPU half)",
                                 r"D_u = \log_2 \max(|u_x|, |u_y|),\; D_v = \log_2 \max(|v_x|, |v_y|)",
                                 {"D_u": du, "D_v": dv}))
        steps.append(ExplainStep("bilinear in the four rip levels around (D_u, D_v), weighted by their fractions",
                                 r"c = \sum_{a,b} w_a(t_u)\, w_b(t_v)\, \mathrm{bilinear}(r_{j_0+b,\,i_0+a}, uv)",
                                 {"c": f["color"][i]}))
    elif filt == "nearest":
        steps.append(ExplainStep("GL_NEAREST: the texel that contains uv (level 0)",
                                 r"c = c_0[\lfloor v h \rfloor, \lfloor u w \rfloor]",
                                 {"texel (i, j)": tuple(int(a) for a in np.floor(uv * [tw, th]) % [tw, th]),
                                  "c": f["color"][i]}))
    elif filt == "bilinear":
        xy = uv * np.array([tw, th]) - 0.5
        steps.append(ExplainStep("GL_LINEAR: the four texels around uv at level 0",
                                 r"c = (1-\alpha)(1-\beta)\,c_{00} + \alpha(1-\beta)\,c_{10} + (1-\alpha)\beta\,c_{01}"
                                 r" + \alpha\beta\,c_{11}",
                                 {"(i0, j0)": tuple(int(a) for a in np.floor(xy)), "(alpha, beta)": xy - np.floor(xy),
                                  "c": f["color"][i]}))
    elif filt in ("trilinear", "anisotropic"):
        d0, d1, t = (int(a) if k < 2 else float(a) for k, a in enumerate(trilinear_weights(np.array(g["D"][i]), q)))
        c0, c1 = (sample_bilinear(pyr[k], uv[None])[0] for k in (d0, d1))
        steps.append(ExplainStep("the two levels and the weight between them", F_LEVELS,
                                 {"q": q, "d0": d0, "d1": d1, "t": t}))
        steps.append(ExplainStep("bilinear in each level, blended: trilinear filtering",
                                 r"c = (1 - t)\,\mathrm{bilinear}(d_0, uv) + t\,\mathrm{bilinear}(d_1, uv)",
                                 {"bilinear(d0)": c0, "bilinear(d1)": c1, "c": (1 - t) * c0 + t * c1}))
        if filt == "anisotropic" and has_aniso:
            steps.append(ExplainStep("anisotropic filtering: the driver's own samples along the footprint's long "
                                     "side (GL does not define them); trilinear above is what it improves on"))
    elif filt == "levels":
        k = int(gc["level"][i])
        steps.append(ExplainStep("the level GL_NEAREST_MIPMAP_NEAREST picks, in its colour", F_PICK,
                                 {"k": k, "colour of level k": LEVEL_COLORS[min(k, len(LEVEL_COLORS) - 1)]}))
        steps.append(ExplainStep("shaded by the trilinear texture's luminance",
                                 r"c = c_k\,(0.55 + 0.45\,Y),\; Y = 0.299 R + 0.587 G + 0.114 B",
                                 {"shade": float(gc["shade"][i]), "c": f["color"][i]}))
    else:
        steps.append(ExplainStep("the D ramp through the level colours (below 0 towards white)", F_RAMP,
                                 {"q": q, "c": f["color"][i]}))
    return steps


def explain_pixel(values: Values, pixel: tuple[int, int], size: tuple[int, int], drawn: dict[str, Any] | None = None,
                  has_aniso: bool = True) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    col, row = int(pixel[0]), int(pixel[1])
    f = frame_pixels(values, size, np.array([col]), np.array([row]), drawn, has_aniso)
    part = int(f["part"][0])
    value = f["color"][0] if f["valid"][0] else None
    steps: list[ExplainStep] = [ExplainStep("what the pixel shows", "", {"part": PARTS[part]})]
    note = ""
    if part in (1, 2):
        steps += _ground_steps(values, f, 0, has_aniso)
        if value is None:
            note = "anisotropic filtering is the driver's: compare the numbers, not the colour"
    elif part == 0:
        steps.append(ExplainStep("the ray through the pixel misses the plane (or passes beyond its far end)",
                                 "", {"sky": value}))
    elif part == 3:
        pyr_lay, _ = layouts(values, size, drawn)
        k = int(f["level"][0])
        rx, ry, rw, rh = pyr_lay.rects[k]
        uv = ((col + 0.5 - rx) / rw, (size[1] - row - 0.5 - ry) / rh)
        steps.append(ExplainStep(f"level {k} of the pyramid, drawn at a lod that fits the strip's {rw} px",
                                 r"\mathrm{lod} = k + \max\left(0, \log_2 \frac{w_k}{\mathrm{width}}\right)",
                                 {"k": k, "uv": uv, "lod": pyr_lay.lods[k]}))
        if values.filter in ("levels", "D"):
            steps.append(ExplainStep("tinted by level k's colour",
                                     r"c' = \mathrm{mix}(c,\; c_k (0.4 + 0.6\,Y(c)),\; 0.6)", {"c'": value}))
    elif part == 4:
        _, fp_lay = layouts(values, size, drawn)
        pc = np.array([[col + 0.5, size[1] - row - 0.5]])
        uv = window_uv(fp_lay, pc)[0]
        steps.append(ExplainStep("the texture around the probed pixel's uv, nearest texel of level lod",
                                 r"uv = \mathrm{mix}(uv_0, uv_1, s)", {"uv": uv, "lod": fp_lay.lod, "c": value}))
    elif part == 5:
        steps.append(ExplainStep("an inset's background panel", "", {"RGB": value}))
    else:
        steps.append(ExplainStep("the colour bar names the colours: " + ("the mip levels" if values.filter == "levels"
                                                                         else "D from -3 to the last level")))
        note = "the colour bar (a legend drawn with the labels)"
    steps.append(ExplainStep("the colour the pixel shows", "", {"RGB": value if value is not None else "-"}))
    return Explanation((col, row), tuple(steps), value, tolerance=float(f["tol"][0]), edge=bool(f["edge"][0]),
                       note=note, overlays=(("point", (col + 0.5, row + 0.5)),))
