"""What the Metropolis panel shows, without GL: the chains it runs, the numbers drawn from them, its
layout and its colours. The drawing (:mod:`demos.sampling.mh_panels`) and the pixel explanations
(:mod:`demos.sampling.explain`) both use these functions, so they cannot disagree.

The panel runs, for the 1D and the 2D target, ``n_chains`` chains of width σ (pooled into the
histograms; chain 0 is the trace) and ``SWEEP_CHAINS`` chains at each of the ``SWEEP`` widths
(the acceptance-rate plot), all with the same seed, start, proposal and length.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

import numpy as np

from demos.sampling.metropolis import RANGE, RANGE_2D, acceptance_widths, bumps_array, histogram_1d, target_density

Rect = tuple[int, int, int, int]
SWEEP = acceptance_widths(16)
SWEEP_CHAINS = 8
BINS_1D, BINS_2D = 40, 24
TRACE = (0.42, 0.92, 0.52, 1.0)
BURNT = (0.55, 0.56, 0.62, 1.0)
BURN_SHADE = (0.15, 0.155, 0.19)
BAR = (0.32, 0.5, 0.85)
TARGET = (1.0, 0.88, 0.2, 1.0)
SERIES_1D, SERIES_2D = (1.0, 0.62, 0.2, 1.0), (0.3, 0.85, 1.0, 1.0)
MARKER = (0.9, 0.9, 0.95, 1.0)
TRACE_W, CURVE_W, PATH_STEPS = 1.5, 2.5, 150


def widths(values: Any) -> np.ndarray:
    """Every chain's proposal width: ``n_chains`` × σ, then ``SWEEP_CHAINS`` of each sweep width."""
    return np.concatenate([np.full(int(values.n_chains), float(values.width)), np.repeat(SWEEP, SWEEP_CHAINS)])


def run_args(values: Any, dim: int) -> dict[str, Any]:
    """The keyword arguments of :func:`metropolis.metropolis` (and of the GPU runner) for one target."""
    return {"bumps": values.bumps_1d if dim == 1 else values.bumps_2d, "dim": dim, "widths": widths(values),
            "n_steps": int(values.chain_steps), "kind": values.proposal, "drift": float(values.drift),
            "seed": int(values.seed), "x0": float(values.start)}


def summarize(states: np.ndarray, values: Any, dim: int) -> dict[str, Any]:
    """From the recorded states ``(n + 1, chains, dim)``: chain 0's trace, the pooled samples after
    burn-in (the ``n_chains`` chains of width σ), their histogram, and the acceptance rate after
    burn-in of each sweep width (the share of steps where X changed)."""
    k, b = int(values.n_chains), int(values.burn_in)
    kept = states[b + 1:, :k].reshape(-1, dim)
    moved = np.any(states[b + 1:] != states[b:-1], axis=-1)  # (steps, chains)
    sweep = moved[:, k:].reshape(len(moved), len(SWEEP), SWEEP_CHAINS)
    out: dict[str, Any] = {"trace": states[:, 0], "samples": kept, "dim": dim,
                           "acceptance": sweep.mean(axis=(0, 2)) if len(moved) else np.zeros(len(SWEEP)),
                           "acceptance_sigma": float(moved[:, :k].mean()) if len(moved) else 0.0}
    if dim == 1:
        counts, edges = histogram_1d(kept[:, 0], BINS_1D)
        dx = edges[1] - edges[0]
        out["counts"], out["edges"] = counts[1:-1], edges
        out["density"] = counts[1:-1] / max(len(kept), 1) / dx
    else:
        ij = np.floor((kept + RANGE_2D) / (2 * RANGE_2D) * BINS_2D).astype(np.int64)
        inside = ((ij >= 0) & (ij < BINS_2D)).all(axis=1)
        counts = np.zeros((BINS_2D, BINS_2D))
        np.add.at(counts, (ij[inside, 1], ij[inside, 0]), 1.0)
        out["counts2d"] = counts  # row 0 at y = −span (GL texture order)
        out["norm"] = 1.0 / max(len(kept), 1) / (2 * RANGE_2D / BINS_2D) ** 2
    return out


def log_z(bumps, dim: int) -> float:
    """``log Z`` of the unnormalised target, ``Z = Σ_k w_k (√(2π) s_k)^dim``."""
    b = bumps_array(bumps, dim)
    b = b[b[:, -1] > 0]
    return float(np.log(np.sum(b[:, -1] * (np.sqrt(2 * np.pi) * b[:, dim]) ** dim)))


def density_peak_2d(bumps) -> float:
    """The brightest density of the 2D views: the target's maximum on a 129² grid of ``[−4, 4]²``."""
    t = np.linspace(-RANGE_2D, RANGE_2D, 129)
    g = np.stack(np.meshgrid(t, t), -1).reshape(-1, 2)
    return float(target_density(g, bumps).max())


def target_curve(bumps, n: int = 256) -> np.ndarray:
    """The 1D target ``f/Z`` sampled for the plot: ``(n, 2)`` rows ``(x, f(x)/Z)``."""
    x = np.linspace(-RANGE, RANGE, n)
    return np.stack([x, target_density(x[:, None], bumps)], 1)


def hist_ylim(summary: dict[str, Any], bumps) -> tuple[float, float]:
    """The 1D histogram's y range: 0 to 1.15 × the highest bar or target value."""
    top = max(float(summary["density"].max(initial=0.0)), float(target_curve(bumps)[:, 1].max()))
    return 0.0, 1.15 * max(top, 1e-6)


def _below(rect: Rect, top: int, bottom: int = 0, left: int = 0, right: int = 0) -> Rect:
    x, y, w, h = rect
    return (x + left, y + bottom, max(1, w - left - right), max(1, h - top - bottom))


def _split(rect: Rect, cols: int, rows: int) -> list[Rect]:
    x, y, w, h = rect
    out = []
    for r in range(rows):
        for c in range(cols):
            x0, x1 = x + w * c // cols, x + w * (c + 1) // cols
            y1, y0 = y + h - h * r // rows, y + h - h * (r + 1) // rows
            out.append((x0, y0, max(1, x1 - x0), max(1, y1 - y0)))
    return out


def _square_in(rect: Rect, margin: int) -> Rect:
    x, y, w, h = rect
    s = max(1, min(w, h) - 2 * margin)
    return (x + (w - s) // 2, y + (h - s) // 2, s, s)


def mh_layout(rect: Rect, px: Callable[[Rect, float], int]) -> dict[str, Rect]:
    """The panel's sub-views (GL rects): ``cells`` (2 × 2: trace, 1D histogram, 2D, acceptance),
    the plots ``trace``, ``hist`` and ``accept`` inside them, and the 2D squares ``target2d`` and
    ``hist2d``. ``px(rect, k)`` is the labels' text size (:meth:`viewer.labels.Labels.px`)."""
    band = round(px(rect, 1.15) * 1.3 + px(rect, 0.85) * 1.3 + 6)
    cells = _split(_below(rect, band), 2, 2)
    t = px(rect, 0.85)
    name = round(px(rect, 0.9) * 1.3) + 2
    plots = [_below(c, name + round(t * 1.9), bottom=round(t * 2.8), left=round(t * 3.0), right=round(t * 1.2))
             for c in cells]
    halves = _split(_below(cells[2], name, bottom=2), 2, 1)
    sq = [_square_in(_below(hv, name), max(2, round(t * 0.3))) for hv in halves]
    return {"cell_trace": cells[0], "cell_hist": cells[1], "cell_2d": cells[2], "cell_accept": cells[3],
            "trace": plots[0], "hist": plots[1], "accept": plots[3], "half_target": halves[0],
            "half_hist": halves[1], "target2d": sq[0], "hist2d": sq[1]}


def to_window(rect: Rect, pts: np.ndarray, span: float = RANGE_2D) -> np.ndarray:
    """Points of ``[−span, span]²`` drawn into the square ``rect``: window pixels ``(n, 2)``."""
    p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
    return rect[:2] + (p + span) / (2 * span) * rect[2]


def far_from_polyline(points: np.ndarray, line: np.ndarray, width: float) -> np.ndarray:
    """``(n,)`` True where pixel centres ``points`` ``(n, 2)`` are beyond a thick line's reach
    (``0.71 · width + 1`` px from every segment of the polyline ``line``)."""
    keep = np.ones(len(points), dtype=bool)
    reach = 0.71 * max(width, 1.0) + 1.0
    for a, b in itertools.pairwise(line):
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        keep &= np.hypot(*(points - (a + t[:, None] * ab)).T) > reach
    return keep


def trace_limits(values: Any) -> tuple[tuple[float, float], tuple[float, float]]:
    """The trace plot's ``(xlim, ylim)``: steps 0..n, X in [−5, 5]."""
    return (0.0, float(max(int(values.chain_steps), 1))), (-RANGE, RANGE)


ACCEPT_XLIM = (float(np.log10(SWEEP[0])) - 0.1, float(np.log10(SWEEP[-1])) + 0.1)
ACCEPT_YLIM = (-0.03, 1.03)
