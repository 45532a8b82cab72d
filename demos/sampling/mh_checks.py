"""The Metropolis–Hastings checks: GLSL chains (``shaders/sampling/metropolis.vert``) against the
target by Pearson's χ² (:mod:`viewer.stats`), the broken proposal and the missing burn-in rejected,
and the GLSL chains against the numpy chains of the same seeds, step by step.

The χ² samples are the LAST states of 16384 independent chains (one sample per chain), so they
are independent draws of the chain's distribution after that many steps — what χ² assumes;
states of one chain are correlated and would inflate X².
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from demos.sampling import layout as geo
from demos.sampling import mh_view as mv
from demos.sampling.metropolis import (
    BUMPS_1D,
    BUMPS_2D,
    PROPOSALS,
    RANGE_2D,
    expected_1d,
    expected_2d,
    histogram_1d,
    histogram_2d,
    metropolis,
    target_density,
)
from demos.sampling.panels import inferno
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, Outcome, _Bounded
from viewer.stats import Chi2Fit

MH_SEED = 11
MH_CHAINS, MH_STEPS, MH_SHORT = 16384, 128, 4  # chains; steps (burn-in) before the sample; too few steps
MH_SIGMA, MH_DRIFT, MH_X0 = 1.5, 0.5, 3.0
MH_BINS_1D, MH_BINS_2D = 40, 16
MH_FITS = 4  # (1D, 2D) × (symmetric, hastings) must fit: the Šidák family
EQUAL_CHAINS, EQUAL_STEPS, EQUAL_TOL = 48, 512, 1e-3


@dataclass(frozen=True)
class Chi2Rejects(Chi2Fit):
    """The lesson as a check: the χ² test must REJECT the fit (p-value ≤ the Šidák level), and for
    a statistical reason, not an outright failure (NaN samples, samples where the pdf is 0)."""

    name: str = "χ² p-value (must reject)"
    op: ClassVar[str] = "<="

    def evaluate(self, actual, expected) -> Outcome:
        r = self.result(actual, expected)
        return Outcome(r.p_value, (not r.reason) and r.p_value <= r.level, np.asarray(r.residuals, dtype=np.float64))


@dataclass(frozen=True)
class ChainsAgree(_Bounded):
    """Share of chains whose every recorded state agrees within ``tol`` (GPU float32 against numpy
    float64, same seeds) must be ≥ ``min_fraction``. Each side: ``{"image": (steps + 1, chains, dim)}``.
    Heat: the largest |ΔX| per step and chain."""

    tol: float
    min_fraction: float
    name: str = "share of chains equal step by step"
    op: ClassVar[str] = ">="
    bound: ClassVar[str] = "min_fraction"

    def evaluate(self, actual, expected) -> Outcome:
        a, e = np.asarray(actual["image"]), np.asarray(expected["image"])
        if a.shape != e.shape:
            raise ValueError(f"GPU chains have shape {a.shape}, CPU chains {e.shape}")
        err = np.abs(a - e).max(axis=-1)  # (steps + 1, chains)
        ok = np.all(err <= self.tol, axis=0)
        return self.outcome(float(ok.mean()), np.minimum(err, 10 * self.tol))


def _bumps(dim: int):
    return BUMPS_1D if dim == 1 else BUMPS_2D


def _gpu_last(dim: int, kind: str, steps: int = MH_STEPS) -> Callable[[CheckRun], dict]:
    """The GLSL chains' last states binned like the expected counts (non-finite states counted)."""
    def actual(run: CheckRun) -> dict:
        last, _ = run.demo.mh_gpu.run(_bumps(dim), dim, np.full(MH_CHAINS, MH_SIGMA), steps, kind, MH_DRIFT,
                                      MH_SEED, MH_X0, record=False)
        x = last[0]
        finite = np.isfinite(x).all(axis=1)
        counts = histogram_1d(x[finite, 0], MH_BINS_1D)[0] if dim == 1 else histogram_2d(x[finite], MH_BINS_2D)
        return {"image": counts[:, None], "non_finite": int((~finite).sum())}
    return actual


def _target_counts(dim: int) -> Callable[[CheckRun], dict]:
    """N × the target's exact probability of each cell (normal CDFs of the bumps; tails included)."""
    def expected(run: CheckRun) -> dict:
        e = expected_1d(BUMPS_1D, MH_BINS_1D, MH_CHAINS) if dim == 1 else expected_2d(BUMPS_2D, MH_BINS_2D, MH_CHAINS)
        return {"image": e[:, None], "mass": float(e.sum() / MH_CHAINS)}
    return expected


def _equal_widths() -> np.ndarray:
    return np.concatenate([np.full(EQUAL_CHAINS - 16, MH_SIGMA), np.geomspace(0.05, 50.0, 16)])


def _chains(dim: int, gpu: bool) -> Callable[[CheckRun], dict]:
    """Every recorded state of 48 chains × 512 steps for each proposal kind (widths 1.5 and a 0.05..50
    sweep), GLSL or numpy, concatenated along the chains."""
    def side(run: CheckRun) -> dict:
        runs = []
        for kind in PROPOSALS:
            fn = run.demo.mh_gpu.run if gpu else metropolis
            states, _ = fn(_bumps(dim), dim, _equal_widths(), EQUAL_STEPS, kind, MH_DRIFT, MH_SEED, MH_X0)
            runs.append(states)
        return {"image": np.concatenate(runs, axis=1)}
    return side


def _frame_gpu(run: CheckRun) -> np.ndarray:
    """The Metropolis panel as the window draws it (no labels), RGB in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


def frame_2d_views(values, size: tuple[int, int]) -> dict:
    """The 2D views of the Metropolis panel from numpy: the target square, inferno(f(x)/Z / peak) at
    every pixel centre, and the histogram square, inferno(count / (N dA) / peak) from the numpy
    chains; everything else, pixels near chain 0's path and pixel centres on a bin edge ignored."""
    w, h = size
    ((_, rect, ls),) = geo.panels("metropolis", (0, 0, w, h))
    lay = mv.mh_layout(rect, geo.label_px(ls))
    states, _ = metropolis(**mv.run_args(values, 2))
    two, peak = mv.summarize(states, values, 2), mv.density_peak_2d(values.bumps_2d)
    img, ignore = np.zeros((h, w, 3)), np.ones((h, w), dtype=bool)
    for key in ("target2d", "hist2d"):
        x0, y0, s, _ = lay[key]
        gx, gy = np.meshgrid(np.arange(x0, x0 + s) + 0.5, np.arange(y0, y0 + s) + 0.5)
        uv = np.stack([(gx - x0) / s, (gy - y0) / s], -1).reshape(-1, 2)
        if key == "target2d":
            d = target_density((uv * 2 - 1) * RANGE_2D, values.bumps_2d)
            path = mv.to_window(lay[key], two["trace"][: int(values.burn_in) + mv.PATH_STEPS + 1])
            keep = mv.far_from_polyline(np.stack([gx.ravel(), gy.ravel()], 1), path, mv.TRACE_W * h / 540)
        else:
            f = uv * mv.BINS_2D
            ij = np.clip(np.floor(f).astype(int), 0, mv.BINS_2D - 1)
            d = two["counts2d"][ij[:, 1], ij[:, 0]] * two["norm"]
            keep = np.min(np.abs(f - np.round(f)), axis=1) >= 1e-3
        rows = h - 1 - np.arange(y0, y0 + s)  # image rows, top first
        img[rows[:, None], np.arange(x0, x0 + s)[None, :]] = inferno(np.clip(d / peak, 0, 1)).reshape(s, s, 3)
        ignore[rows[:, None], np.arange(x0, x0 + s)[None, :]] = ~keep.reshape(s, s)
    return {"image": img, "ignore": ignore}


_FIT_WHY = ("the last states of 16384 GLSL chains (σ = 1.5, X0 = 3, {steps} steps of burn-in: one independent "
            "sample per chain) against N × the target's exact cell probabilities ({grid}); Pearson's χ², cells "
            "expecting < 5 pooled, α = 0.01 Šidák over the 4 fits; measured p = {p}; {broken}")
_GRID_1D = "40 bins over [−5, 5] and the two tails"
_GRID_2D = "16 × 16 cells over [−4, 4]² and one outside"
_MEASURED = {(1, "symmetric"): ("0.71", "accepting with min(1, 1.1 a) gives p = 9e-8"),
             (1, "hastings"): ("0.79", "the Hastings exponent's sign flipped gives p = 0"),
             (2, "symmetric"): ("0.98", "accepting with min(1, 1.1 a) gives p = 2e-4"),
             (2, "hastings"): ("0.99", "the Hastings exponent's sign flipped gives p = 0")}

MH_CHECKS: tuple[Check, ...] = (
    *(Check(f"metropolis_chi2_{dim}d_{kind}", _gpu_last(dim, kind), _target_counts(dim), Chi2Fit(tests=MH_FITS),
            _FIT_WHY.format(steps=MH_STEPS, grid=_GRID_1D if dim == 1 else _GRID_2D, p=_MEASURED[dim, kind][0],
                            broken=_MEASURED[dim, kind][1]), size=(8, 8), what="buffer")
      for dim in (1, 2) for kind in ("symmetric", "hastings")),
    *(Check(f"metropolis_no_hastings_is_rejected_{dim}d", _gpu_last(dim, "no_hastings"), _target_counts(dim),
            Chi2Rejects(), "the lesson: the drifted walk (δ = 0.5σ) without T(X'→X)/T(X→X') breaks detailed "
            "balance, so its chains converge to a distribution shifted along +x; 16384 last states must be "
            f"rejected at α = 0.01 (measured p = 0; with the ratio p = {_MEASURED[dim, 'hastings'][0]}); "
            "putting the ratio into the broken branch makes this check fail", size=(8, 8), what="buffer")
      for dim in (1, 2)),
    Check("metropolis_without_burn_in_is_rejected", _gpu_last(1, "symmetric", MH_SHORT), _target_counts(1),
          Chi2Rejects(), f"the burn-in's reason: after {MH_SHORT} steps from X0 = 3 the chains still remember "
          "their start (most sit near the bump at 2.8) and must be rejected (measured p = 0); after 128 steps "
          "they fit (p = 0.71)", size=(8, 8), what="buffer"),
    Check("metropolis_2d_views", _frame_gpu, lambda run: frame_2d_views(run.values, run.size),
          ImageClose(2.5 / 255, 0.002),
          "the displayed 2D views (mh_heat.frag: the target f/Z at each pixel, the chains' histogram as a "
          "density, both through inferno) against numpy at every pixel of both squares; float32 exp and "
          "the colour polynomial agree with float64 to < 1/255 (measured: max 0.5/255 over 15416 pixels, "
          "none over); pixels within a line width of chain 0's path and bin edges are left out; f·1.05 in "
          "the shader moves 4 % of them past 2.5/255, the histogram read transposed 26 %",
          params={"panel": "metropolis", "chain_steps": 400}, size=(480, 300), what="image"),
    *(Check(f"metropolis_chains_{dim}d_gpu_equal_cpu", _chains(dim, True), _chains(dim, False),
            ChainsAgree(EQUAL_TOL, 0.95),
            "the GLSL and numpy chains draw the same PCG-hashed numbers, so every state agrees to float32 "
            "rounding (measured ≤ 5e-5 over 512 steps of 144 chains, 3 proposals); a chain whose u < a is "
            "decided within that rounding would take the other branch and depart (measured: none here, ~1 % "
            "of chains over 1000 steps), so 95 % must agree to 1e-3; min(1, 1.1 a) leaves 1 % (1D) and 10 % "
            "(2D), a flipped Hastings sign 67 %",
            size=(8, 8), what="buffer")
      for dim in (1, 2)),
)
