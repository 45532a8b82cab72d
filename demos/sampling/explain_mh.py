"""Explain a pixel of the Metropolis panel: the step and state under the trace, the histogram bin
and its target probability, the 2D target density (or 2D histogram bin) at the pixel, and the
acceptance rate at the width under the plot.

Worked with the numpy chains of :func:`demos.sampling.metropolis.metropolis`, which draw the same
PCG-hashed numbers as the GLSL chains: the two agree state by state to float32 rounding unless an
acceptance is decided within that rounding (then one chain departs; ``metropolis_chains_*`` checks
that 95 % never do). Pixels within about a pixel of the trace, the target curve, the chain's path
or a plot's frame are ``edge``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.sampling import mh_view as mv
from demos.sampling.explain import ExplainStep, _in, _result, near_line, to_pixels
from demos.sampling.metropolis import RANGE_2D, metropolis, one_step, target_density
from demos.sampling.panels import PANEL, inferno

A_FORMULA = r"a(X \to X') = \min\left(1, \frac{f(X')\,T(X' \to X)}{f(X)\,T(X \to X')}\right)"


def _key(values: Any) -> tuple:
    return (tuple(map(tuple, np.asarray(values.bumps_1d).tolist())), tuple(map(tuple, np.asarray(values.bumps_2d)
            .tolist())), values.proposal, values.width, values.drift, values.chain_steps, values.burn_in,
            values.n_chains, values.start, values.seed)


class _Values:
    def __init__(self, key: tuple) -> None:
        (self.bumps_1d, self.bumps_2d, self.proposal, self.width, self.drift, self.chain_steps, self.burn_in,
         self.n_chains, self.start, self.seed) = key


@lru_cache(maxsize=4)
def cpu_summaries(key: tuple) -> dict[str, Any]:
    """The panel's numbers from the numpy chains (cached: one run per set of values)."""
    v = _Values(key)
    out = {}
    for dim in (1, 2):
        states, _ = metropolis(**mv.run_args(v, dim))
        out[f"{dim}d"] = mv.summarize(states, v, dim)
    out["peak"] = mv.density_peak_2d(v.bumps_2d)
    return out


def explain_metropolis(values, pixel, p, rect, px, scale) -> Any:
    """Dispatch to the sub-view of :func:`mh_view.mh_layout` under the pixel."""
    lay = mv.mh_layout(rect, px)
    mh = cpu_summaries(_key(values))
    head = ExplainStep("Metropolis sampling: the chain",
                       r"X' = \mathrm{mutate}(X) = X + \delta + \sigma z,\quad " + A_FORMULA,
                       {"proposal": values.proposal, "sigma": values.width,
                        "delta": values.drift * values.width if values.proposal != "symmetric" else 0.0})
    if _in(lay["trace"], p):
        return _trace(values, pixel, p, lay["trace"], mh, head, scale)
    if _in(lay["hist"], p):
        return _hist(values, pixel, p, lay["hist"], mh, head, scale)
    if _in(lay["target2d"], p):
        return _target2d(values, pixel, p, lay["target2d"], mh, head, scale)
    if _in(lay["hist2d"], p):
        return _hist2d(values, pixel, p, lay["hist2d"], mh, head)
    if _in(lay["accept"], p):
        return _accept(values, pixel, p, lay["accept"], mh, head)
    return _result(pixel, [head, ExplainStep("outside the plots", "", {"RGB": PANEL})], PANEL,
                   edge=any(_in(lay[k], p + d) for k in ("trace", "hist", "accept", "target2d", "hist2d")
                            for d in ((-2, 0), (2, 0), (0, -2), (0, 2))),
                   note="the panel's background (with labels: titles, axes)")


def _frame_edge(p, plot) -> bool:
    x, y, w, h = plot
    return bool(min(abs(p[0] - x), abs(p[0] - x - w), abs(p[1] - y), abs(p[1] - y - h)) < 2.5)


def _trace(values, pixel, p, plot, mh, head, scale):
    xlim, ylim = mv.trace_limits(values)
    s = mh["1d"]
    t = (p[0] - plot[0]) / plot[2] * xlim[1]
    i = int(np.clip(np.round(t), 0, len(s["trace"]) - 1))
    b = min(int(values.burn_in), int(values.chain_steps))
    burnt = i <= b
    steps = [head, ExplainStep("record(X): chain 0's state at the step under the pixel", r"X_i",
                               {"step i": i, "X_i": float(s["trace"][i, 0]), "in the burn-in": burnt,
                                "x under the pixel": ylim[0] + (p[1] - plot[1]) / plot[3] * (ylim[1] - ylim[0])})]
    if i > 0:
        n = one_step(values.bumps_1d, s["trace"][i - 1], float(values.width), values.proposal, float(values.drift),
                     int(values.seed), 0, i)
        ratio = r"\frac{T(X' \to X)}{T(X \to X')}" if values.proposal == "hastings" else ""
        steps.insert(1, ExplainStep(f"step {i}: X' = mutate(X_{i - 1}), a = accept(X, X'), X = X' if random() < a",
                                    r"X' = X + \delta + \sigma z,\; a = \min\left(1, \frac{f(X')}{f(X)}" + ratio
                                    + r"\right)", {"X_(i-1)": float(s["trace"][i - 1, 0]), **n}))
    shade_w = max(1, round(plot[2] * b / xlim[1])) if b > 0 else 0
    shaded = b > 0 and p[0] - plot[0] < shade_w
    colour = np.asarray(mv.BURN_SHADE if shaded else PANEL)
    pts = to_pixels(plot, xlim, ylim, np.stack([np.arange(len(s["trace"])), s["trace"][:, 0]], 1))
    lo, hi = max(0, i - 40), min(len(pts), i + 41)
    edge = near_line(p, pts[lo:hi], mv.TRACE_W, scale) or _frame_edge(p, plot)
    edge |= b > 0 and abs(p[0] - plot[0] - shade_w) < 1.0
    steps.append(ExplainStep("the background: the burn-in greyed" if shaded else "the background after burn-in", "",
                             {"RGB": colour}))
    return _result(pixel, steps, colour, edge)


def _hist(values, pixel, p, plot, mh, head, scale):
    s = mh["1d"]
    ylim = mv.hist_ylim(s, values.bumps_1d)
    x, y, w, h = plot
    k = int(np.clip(np.floor((p[0] - x) * mv.BINS_1D / w), 0, mv.BINS_1D - 1))
    edges = s["edges"]
    xx = -mv.RANGE + (p[0] - x) / w * 2 * mv.RANGE
    steps = [head, ExplainStep("the histogram bin under the pixel, after burn-in",
                               r"\hat p_k = \frac{\#\{X_i \in [e_k, e_{k+1})\}}{N\,\Delta x}",
                               {"bin": (float(edges[k]), float(edges[k + 1])), "count": float(s["counts"][k]),
                                "N (samples kept)": len(s["samples"]), "density": float(s["density"][k])}),
             ExplainStep("the target density at the pixel's x", r"\frac{f(x)}{Z},\; Z = \sum_k w_k \sqrt{2\pi}\,s_k",
                         {"x": xx, "f(x)/Z": float(target_density(np.array([[xx]]), values.bumps_1d)[0])})]
    x0, x1 = x + round(w * k / mv.BINS_1D), x + round(w * (k + 1) / mv.BINS_1D)
    top = min(round(h * s["density"][k] / ylim[1]), h)
    in_bar = x1 - x0 > 1 and top > 0 and x0 + 1 <= p[0] < x1 and p[1] < y + top
    colour = np.asarray(mv.BAR if in_bar else PANEL)
    curve = to_pixels(plot, (-mv.RANGE, mv.RANGE), ylim, mv.target_curve(values.bumps_1d))
    edge = near_line(p, curve, mv.CURVE_W, scale) or _frame_edge(p, plot)
    steps.append(ExplainStep("inside the bar" if in_bar else "above the bar (background)", "", {"RGB": colour}))
    return _result(pixel, steps, colour, edge)


def _uv_x(p, sq):
    uv = (p - sq[:2]) / sq[2]
    return uv, (uv * 2 - 1) * RANGE_2D


def _target2d(values, pixel, p, sq, mh, head, scale):
    _, x = _uv_x(p, sq)
    d = float(target_density(x[None], values.bumps_2d)[0])
    colour = inferno(np.array([np.clip(d / mh["peak"], 0.0, 1.0)]))[0]
    steps = [head, ExplainStep("the point x under the pixel", r"x \in [-4, 4]^2", {"x": x}),
             ExplainStep("the target density there", r"\frac{f(x)}{Z} = \frac{\sum_k w_k e^{-|x - \mu_k|^2/(2 s_k^2)}}"
                         r"{\sum_k w_k\, 2\pi s_k^2}", {"f(x)/Z": d, "brightest (peak)": mh["peak"]}),
             ExplainStep("the colour: inferno(density / peak)", "", {"RGB": colour})]
    path = mh["2d"]["trace"][: int(values.burn_in) + mv.PATH_STEPS + 1]
    lim = (-RANGE_2D, RANGE_2D)
    edge = near_line(p, to_pixels(sq, lim, lim, path), mv.TRACE_W, scale)
    return _result(pixel, steps, colour, edge)


def _hist2d(values, pixel, p, sq, mh, head):
    uv, x = _uv_x(p, sq)
    col, row = np.clip(np.floor(uv * mv.BINS_2D).astype(int), 0, mv.BINS_2D - 1)
    two = mh["2d"]
    count = float(two["counts2d"][row, col])
    d = count * two["norm"]
    colour = inferno(np.array([np.clip(d / mh["peak"], 0.0, 1.0)]))[0]
    steps = [head, ExplainStep("the 2D histogram cell under the pixel, after burn-in",
                               r"\hat p = \frac{\#\{X_i \in \mathrm{cell}\}}{N\,\Delta A}",
                               {"x": x, "cell (column, row)": (col, row), "count": count,
                                "N (samples kept)": len(two["samples"]), "density": d}),
             ExplainStep("the colour: inferno(density / peak of f/Z), the target's scale", "", {"RGB": colour})]
    f = uv * mv.BINS_2D
    edge = bool(np.min(np.abs(f - np.round(f))) < 1e-3)  # the pixel centre on a bin edge (float rounding)
    return _result(pixel, steps, colour, edge)


def _accept(values, pixel, p, plot, mh, head):
    xlim = mv.ACCEPT_XLIM
    sigma = 10 ** (xlim[0] + (p[0] - plot[0]) / plot[2] * (xlim[1] - xlim[0]))
    k = int(np.argmin(np.abs(np.log(mv.SWEEP / sigma))))
    steps = [head, ExplainStep("the proposal width under the pixel and the nearest one run",
                               r"\sigma", {"sigma": sigma, "nearest run sigma": float(mv.SWEEP[k])}),
             ExplainStep(f"acceptance rate after burn-in ({mv.SWEEP_CHAINS} chains each): the share of steps "
                         "with X' accepted", r"\bar a = \frac{\#\{X_{i} \ne X_{i-1}\}}{\#\mathrm{steps}}",
                         {"1D target": float(mh["1d"]["acceptance"][k]), "2D target": float(mh["2d"]["acceptance"][k]),
                          "at sigma now (1D)": mh["1d"]["acceptance_sigma"]})]
    return _result(pixel, steps, None, note="a plot of acceptance rates: compare the numbers, not the colour")
