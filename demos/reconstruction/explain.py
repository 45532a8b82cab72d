"""Explain a pixel of the reconstruction views, worked by the CPU reference.

In an image panel: which reconstructed pixel(s) the display reads (``show.frag``'s texture
lookup), that pixel's centre ``q`` in sample units, the samples within the filter's reach with
their weights ``f(q_x − x_i) f(q_y − y_i)``, the weighted average
``I(q) = Σ f L_i / Σ f`` (pbrt), and the display's clamp or false colour. In the kernel plot and
the (B, C) plane: the numbers under the pointer (the curves are lines: nothing to compare).
"""

from __future__ import annotations

import numpy as np

from demos.reconstruction import frame as fr
from demos.reconstruction import reference as ref
from demos.reconstruction import scene
from viewer.explain import ExplainStep, Explanation

TOL = 1.5 / 255  # the frame checks' tolerance
AVERAGE = r"I(q) = \frac{\sum_i f(q_x - x_i)\, f(q_y - y_i)\, L_i}{\sum_i f(q_x - x_i)\, f(q_y - y_i)}"


_WORDS: dict[tuple, np.ndarray] = {}


def _words(values, size: tuple[int, int]) -> np.ndarray:
    """Where the frame's words cover it (the last frame's kept: a grid of pixels draws them once)."""
    key = (repr(sorted(values.to_json().items())), tuple(size))
    if key not in _WORDS:
        _WORDS.clear()
        _WORDS[key] = fr.overlay_alpha(values, tuple(size))
    return _WORDS[key]


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int]) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    x, y = pixel
    for p in scene.layout(values.view, size):
        if p.contains(x + 0.5, y + 0.5):
            if p.name == "image":
                return _image(values, pixel, size, p)
            if p.name == "plot":
                return _plot(values, pixel, p)
            return _bc(values, pixel, p)
    return Explanation(tuple(pixel), (ExplainStep("outside every plot and image", "", {"view": values.view}),),
                       None, note="titles, axes or the background: nothing computed here")


def _image(values, pixel, size, p: scene.Panel) -> Explanation:
    row, name = fr.panel_content(values, p)
    bx, by, bw, bh = p.body
    uv = np.array([(pixel[0] - bx + 0.5) / bw, 1.0 - (pixel[1] - by + 0.5) / bh])
    n_out, n = ref.OUT, ref.OUT // int(values.factor)
    steps = [ExplainStep("the image panel: content, filter, and where the pixel falls in it",
                         r"(u, v) = \left(\frac{x - x_0 + \frac12}{w}, 1 - \frac{y - y_0 + \frac12}{h}\right)",
                         {"content": row, "filter": name, "(u, v)": uv, "samples per side n": n,
                          "upsampling": f"x{values.factor}"})]
    col_f, row_f = uv[0] * n_out, (1.0 - uv[1]) * n_out  # texel coordinates, image rows from the top
    if bw >= n_out:
        texel = (int(min(col_f, n_out - 1)), int(min(row_f, n_out - 1)))
        steps.append(ExplainStep("the reconstructed pixel it shows (1:1 or magnified: nearest)",
                                 r"(c, r) = \lfloor (u, 1 - v) \cdot OUT \rfloor", {"(c, r)": texel}))
    else:
        texel = (int(np.clip(round(col_f - 0.5), 0, n_out - 1)), int(np.clip(round(row_f - 0.5), 0, n_out - 1)))
        steps.append(ExplainStep("a thumbnail: the display blends the 4 nearest reconstructed pixels (bilinear); "
                                 "the nearest of them is worked below", r"c = \mathrm{lerp}(c_{00}, c_{10}, c_{01}, "
                                 r"c_{11};\ \alpha, \beta)", {"texel (c, r) continuous": np.array([col_f, row_f]),
                                                              "nearest (c, r)": texel}))
    steps += _average(values, row, name, texel, n)
    rgb, wsum = fr.sample_texture(values, p, uv[None])
    shown = fr.displayed(values, rgb, wsum)[0]
    if values.display == "clamp":
        steps.append(ExplainStep("the display clamps to [0, 1] (the ringing above 1 and below 0 is lost)",
                                 r"c = \mathrm{clamp}(I, 0, 1)", {"I (as sampled)": rgb[0], "c": shown}))
    else:
        steps.append(ExplainStep("out of range in false colour: < 0 blue, > 1 red, Σf = 0 magenta, else grey",
                                 r"c = (0.15 + 0.55\,Y)\ \text{or}\ (0.35 + 0.65\,\min(1, d/0.1))\,c_{blue/red}",
                                 {"I (as sampled)": rgb[0], "sum f": float(wsum[0]), "c": shown}))
    words = _words(values, size)
    y0, x0 = pixel[1], pixel[0]
    edge = bool(words[max(y0 - 1, 0):y0 + 2, max(x0 - 1, 0):x0 + 2].any())
    return Explanation(tuple(pixel), tuple(steps), np.asarray(shown, float), tolerance=TOL, edge=edge)


def _average(values, row: str, name: str, texel: tuple[int, int], n: int) -> list[ExplainStep]:
    """pbrt's weighted average at the centre of reconstructed pixel ``texel``."""
    vals, pos = ref.sample_set(row, n, values.samples == "jittered", values.seed)
    f, r = ref.filter_of(values, name)
    s = n / ref.OUT
    q = np.array([(texel[0] + 0.5) * s, (texel[1] + 0.5) * s])  # sample units, y down
    w = f(q[0] - pos[:, 0]) * f(q[1] - pos[:, 1])
    near = np.flatnonzero(np.abs(pos - q).max(axis=1) <= r)
    order = near[np.argsort(-np.abs(w[near]))][:6]
    den = float(w.sum())
    num = w @ vals
    avg = num / den if den != 0 else np.zeros(3)
    img, _ = fr.reconstruction(values, row, name)
    out = [ExplainStep("the reconstructed pixel's centre in sample units (y down)",
                       r"q = \left((c + \tfrac12)\,\frac{n}{OUT},\ (r + \tfrac12)\,\frac{n}{OUT}\right)",
                       {"q": q, "filter radius": r, "samples in reach": len(near)}),
           ExplainStep("the largest weights: the samples nearest q (a negative lobe gives a negative weight)",
                       r"w_i = f(q_x - x_i)\, f(q_y - y_i)",
                       {f"sample at ({pos[i, 0]:.3g}, {pos[i, 1]:.3g}): w_i, L_i": np.array([w[i], *vals[i]])
                        for i in order}),
           ExplainStep("the weighted average (pbrt)", AVERAGE,
                       {"sum f": den, "sum f L": num, "I": avg, "I (the whole image's reconstruction)":
                        img[texel[1], texel[0]]})]
    return out


def _plot(values, pixel, p: scene.Panel) -> Explanation:
    step = values.plot == "step response"
    xr, yr = (scene.STEP_X, scene.STEP_Y) if step else (scene.KERNEL_X, scene.KERNEL_Y)
    bx, by, bw, bh = p.body
    xv = xr[0] + (pixel[0] + 0.5 - bx) / bw * (xr[1] - xr[0])
    yv = yr[0] + (by + bh - pixel[1] - 0.5) / bh * (yr[1] - yr[0])
    curves = {}
    for name in ref.FILTER_NAMES:
        fn = ref.filter_of(values, name)[0]
        curves[name] = float((ref.step_response(fn, np.array([xv])) if step else fn(np.array([xv])))[0])
    label = "each filter's reconstruction of the unit step at x" if step else "each kernel f(x) at x"
    formula = r"\frac{\sum_i f(x - x_i) L_i}{\sum_i f(x - x_i)}" if step else ""
    return Explanation(tuple(pixel), (ExplainStep(label, formula, {"x": xv, "y under the pointer": yv} | curves),),
                       None, note="the plot's curves are lines: compare the numbers")


def _bc(values, pixel, p: scene.Panel) -> Explanation:
    b, c = scene.bc_at(p.body, pixel[0] + 0.5, pixel[1] + 0.5)
    fig = ref.bc_figures(np.array(b), np.array(c))
    vals = {"B": b, "C": c, "B + 2C": b + 2 * c} | {k: float(np.asarray(v)) for k, v in fig.items()}
    return Explanation(tuple(pixel), (ExplainStep("Mitchell–Netravali at this (B, C): its figures of merit",
                                                  r"B + 2C = 1:\ \text{the satisfactory line}", vals),),
                       None, note="the (B, C) plane's regions: compare the numbers")
