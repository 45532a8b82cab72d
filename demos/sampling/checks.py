"""The sampling demo's declared checks and their CPU sides.

GPU sides call the demo's GLSL paths (``gpu_warp``, ``gpu_halton``, ``gpu_histogram``) with the
ξ as the INPUT; what is checked is what the shader does with it. CPU sides use only
``reference.py`` and the run's values.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from demos.sampling.mh_checks import MH_CHECKS, Chi2Rejects
from demos.sampling.reference import (
    PDFS,
    WARPS,
    ambiguous_bins,
    density_histogram,
    disk_cell_probabilities,
    disk_cells,
    halton,
    inner_ring_share,
    integrand,
    mc_estimates_prefix,
    sample_set,
    sphere_pdf,
)
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, MaxRelativeError, ScalarAtLeast
from viewer.stats import Chi2Fit, direction_histogram, integrate_pdf_grid

CHECK_SEED = 7
CHECK_N = 4096
HALTON_N = 4096
INNER_RADIUS = 0.25
MC_N, MC_TRIALS, MC_POWER = 256, 64, 2.0
CHI2_N = 1_000_000
CHI2_FITS = (("hemisphere_uniform", "hemisphere_uniform"), ("hemisphere_cosine", "hemisphere_cosine"),
             ("disk_uniform", "disk_uniform"), ("disk_naive", "disk_naive"))  # (warp, pdf) that must fit
CHI2_TESTS = len(CHI2_FITS)


def check_xi(kind: str) -> np.ndarray:
    """The ξ fed to both sides of a warp check ``(4096, 2)``: seeded uniform, plus the corners and
    edges of the square; for the naive disk ξ1 ≥ 0.05 so its pdf 1/(2πr) stays ≤ 3.2 (the error's
    scale)."""
    xi = np.random.default_rng(CHECK_SEED).random((CHECK_N, 2))
    xi[:8] = [[0, 0], [0, 0.5], [0.5, 0], [0.999, 0.999], [0.25, 0.75], [1e-3, 0.3], [0.5, 0.5], [0.75, 0.25]]
    if kind == "disk_naive":
        xi[:, 0] = 0.05 + 0.95 * xi[:, 0]
    return xi


def _gpu_warp(kind: str) -> Callable[[CheckRun], np.ndarray]:
    def actual(run: CheckRun) -> np.ndarray:
        return run.demo.gpu_warp(kind, check_xi(kind))[:, :3]
    return actual


def _cpu_warp(kind: str) -> Callable[[CheckRun], np.ndarray]:
    def expected(run: CheckRun) -> np.ndarray:
        return WARPS[kind](check_xi(kind))
    return expected


def gpu_pdfs(run: CheckRun) -> np.ndarray:
    """The pdf the shader returns with each warped sample: ``(4096, 4)``, one column per warp."""
    return np.stack([run.demo.gpu_warp(k, check_xi("disk_naive"))[:, 3] for k in WARPS], axis=1)


def cpu_pdfs(run: CheckRun) -> np.ndarray:
    xi = check_xi("disk_naive")
    return np.stack([PDFS[k](WARPS[k](xi)) for k in WARPS], axis=1)


def gpu_halton(run: CheckRun) -> np.ndarray:
    return run.demo.gpu_halton(HALTON_N)


def cpu_halton(run: CheckRun) -> np.ndarray:
    return halton(HALTON_N)


def _hist_xi(run: CheckRun) -> np.ndarray:
    v = run.values
    return sample_set(v.pattern, v.hist_samples, v.seed + 1)


def _gpu_hist(kind: str) -> Callable[[CheckRun], np.ndarray]:
    def actual(run: CheckRun) -> np.ndarray:
        return run.demo.gpu_histogram(kind, run.demo.hist_xi(), run.values.bins)
    return actual


def _cpu_hist(kind: str) -> Callable[[CheckRun], dict]:
    def expected(run: CheckRun) -> dict:
        p = WARPS[kind](_hist_xi(run))
        bins = run.values.bins
        return {"image": density_histogram(p, bins), "ignore": ambiguous_bins(p, bins)}
    return expected


def inner_ring_ratio(run: CheckRun) -> np.ndarray:
    """Share of GPU-warped points with r < 0.25, naive over uniform (expected 0.25/0.0625 = 4);
    ``[ratio, naive share, uniform share]`` (the metric reads the first)."""
    xi = _hist_xi(run)
    naive = inner_ring_share(run.demo.gpu_warp("disk_naive", xi), INNER_RADIUS)
    right = inner_ring_share(run.demo.gpu_warp("disk_uniform", xi), INNER_RADIUS)
    return np.array([naive / max(right, 1e-12), naive, right])


def inner_ring_theory(run: CheckRun) -> np.ndarray:
    """``[P_naive(r < ρ)/P_uniform(r < ρ), ρ, ρ²]`` = ``[1/ρ, ρ, ρ²]`` (for the artifacts)."""
    return np.array([1.0 / INNER_RADIUS, INNER_RADIUS, INNER_RADIUS ** 2])


def importance_ratio(run: CheckRun) -> np.ndarray:
    """RMS error of F_N (N = 256, 64 seeded runs, f = cos² θ) with uniform over cosine-weighted
    hemisphere sampling, both from the GPU's directions and pdfs (expected √(3.51/0.548) ≈ 2.5);
    ``[ratio, rms uniform, rms cosine]`` (the metric reads the first)."""
    f, exact = integrand("cos_power", MC_POWER)
    xi = np.random.default_rng(CHECK_SEED).random((MC_TRIALS * MC_N, 2))
    rms = []
    for kind in ("hemisphere_uniform", "hemisphere_cosine"):
        s = run.demo.gpu_warp(kind, xi)
        ratio = (f(s[:, :3]) / s[:, 3]).reshape(MC_TRIALS, MC_N)
        est = mc_estimates_prefix(ratio, np.array([MC_N]))[:, 0]
        rms.append(np.sqrt(np.mean((est - exact) ** 2)))
    return np.array([rms[0] / max(rms[1], 1e-300), rms[0], rms[1]])


def importance_theory(run: CheckRun) -> np.ndarray:
    """``[ratio, σ_u/√N, σ_c/√N]`` from the variances of f/p: uniform ``f/p = 2π z²`` with z ~ U(0, 1):
    ``4π²(1/5 − 1/9)``; cosine ``f/p = π z`` with density 2z: ``π²(1/2 − 4/9)``."""
    var_u = 4 * np.pi ** 2 * (1 / 5 - 1 / 9)
    var_c = np.pi ** 2 * (1 / 2 - 4 / 9)
    return np.array([np.sqrt(var_u / var_c), np.sqrt(var_u / MC_N), np.sqrt(var_c / MC_N)])


# --- χ² goodness of fit: the GLSL warps against their pdfs (viewer.stats) -------------------------

def chi2_xi() -> np.ndarray:
    """The ξ of the χ² checks, ``(10⁶, 2)``: seeded uniform, kept below ``1 − 2⁻²⁴`` so that the
    float32 the GPU reads is < 1 (ξ1 = 1 would put a cosine-weighted sample on the horizon, p = 0)."""
    xi = np.random.default_rng(CHECK_SEED + 1).random((CHI2_N, 2))
    return np.minimum(xi, 1.0 - 2.0 ** -24)


def _chi2_sphere_gpu(kind: str) -> Callable[[CheckRun], dict]:
    """GLSL directions binned on the (μ, φ) grid of :func:`viewer.stats.direction_histogram`, and
    the count of samples where the pdf is 0 (below the horizon) or not finite."""
    def actual(run: CheckRun) -> dict:
        s = run.demo.gpu_warp(kind, chi2_xi())[:, :3]
        finite = np.isfinite(s).all(axis=1)
        at = sphere_pdf(kind)(s[finite])
        return {"image": direction_histogram(s[finite]), "zero_pdf": int((~(at > 0)).sum()),
                "non_finite": int((~finite).sum())}
    return actual


def _chi2_sphere_cpu(kind: str) -> Callable[[CheckRun], dict]:
    """N × the pdf integrated over each (μ, φ) cell (Gauss–Legendre), and its total mass."""
    def expected(run: CheckRun) -> dict:
        cells = integrate_pdf_grid(sphere_pdf(kind))
        return {"image": cells * CHI2_N, "mass": float(cells.sum())}
    return expected


def _chi2_disk_gpu(kind: str) -> Callable[[CheckRun], dict]:
    """GLSL disk points binned on the equal-area (r², θ) grid; points off the disk have pdf 0."""
    def actual(run: CheckRun) -> dict:
        s = run.demo.gpu_warp(kind, chi2_xi())[:, :2]
        finite = np.isfinite(s).all(axis=1)
        counts, off = disk_cells(s[finite])
        return {"image": counts, "zero_pdf": off, "non_finite": int((~finite).sum())}
    return actual


def _chi2_disk_cpu(pdf: str) -> Callable[[CheckRun], dict]:
    """N × the exact cell probabilities of the disk pdf ``pdf`` (``disk_uniform``: 1/π)."""
    def expected(run: CheckRun) -> dict:
        cells = disk_cell_probabilities(pdf)
        return {"image": cells * CHI2_N, "mass": float(cells.sum())}
    return expected


_CHI2_WHY = ("10⁶ GLSL samples (one transform-feedback pass; the check takes ~{t} s on llvmpipe) {grid}; "
             "Pearson's χ², cells "
             "expecting < 5 pooled, α = 0.01 Šidák-corrected over the {m} fits; a sample where the pdf is 0 "
             "fails outright; measured p = {p}; {broken}")
_SPHERE_GRID = "binned on 32 × 64 (cos θ, φ) cells of the whole sphere against the pdf integrated per cell"
_DISK_GRID = "binned on 32 × 64 equal-area (r², θ) cells against the exact cell probabilities"
_CHI2_MEASURED = {"hemisphere_uniform": ("0.65", "z = ξ1^1.05 instead of ξ1 gives p = 2e-240"),
                  "hemisphere_cosine": ("0.16", "z = (1 − ξ1)^0.55 instead of √(1 − ξ1) gives p = 0"),
                  "disk_uniform": ("0.40", "r = ξ1^0.52 instead of √ξ1 gives p = 2e-81"),
                  "disk_naive": ("0.88", "the naive warp fits its own pdf 1/(2πr); r = √ξ1 gives p = 0")}
CHI2_CHECKS: tuple[Check, ...] = (
    *(Check(f"chi2_{warp}", _chi2_sphere_gpu(warp) if warp.startswith("hemi") else _chi2_disk_gpu(warp),
            _chi2_sphere_cpu(pdf) if warp.startswith("hemi") else _chi2_disk_cpu(pdf), Chi2Fit(tests=CHI2_TESTS),
            _CHI2_WHY.format(t="1", grid=_SPHERE_GRID if warp.startswith("hemi") else _DISK_GRID,
                             m=CHI2_TESTS, p=_CHI2_MEASURED[warp][0], broken=_CHI2_MEASURED[warp][1]),
            size=(8, 8), what="buffer")
      for warp, pdf in CHI2_FITS),
    Check("chi2_disk_naive_is_not_uniform", _chi2_disk_gpu("disk_naive"), _chi2_disk_cpu("disk_uniform"),
          Chi2Rejects(), "the lesson: the naive warp r = ξ1 is NOT uniform on the disk. 10⁶ GLSL samples on the "
          "equal-area (r², θ) grid against the uniform pdf 1/π must be rejected at α = 0.01 (measured p = 0, "
          "~1 s on llvmpipe: the inner ring r² < 1/32 holds 18 % of the samples instead of 3 %); the warp "
          "'fixed' to r = √ξ1 fits (p = 0.40) and so fails this check", size=(8, 8), what="buffer"),
)

_WARP_WHY = ("float32 sqrt/cos/sin in GLSL agree with float64 to ~1e-6 of the unit radius (measured "
             "{:.1e} on llvmpipe; √(1−ξ1²) near ξ1 = 1 is the worst); 1e-5 still catches a wrong formula, "
             "which moves points by ≥ 1e-2")
_MEASURED = {"disk_naive": 4.7e-7, "disk_uniform": 5.0e-7, "hemisphere_uniform": 1.6e-6, "hemisphere_cosine": 8.7e-7}

CHECKS: tuple[Check, ...] = (
    *(Check(f"warp_{k}", _gpu_warp(k), _cpu_warp(k), MaxRelativeError(1e-5), _WARP_WHY.format(_MEASURED[k]),
            size=(64, 64), what="buffer") for k in WARPS),
    Check("pdfs", gpu_pdfs, cpu_pdfs, MaxRelativeError(1e-5),
          "each shader returns its pdf (1/(2πr), 1/π, 1/(2π), cos θ/π) with the sample; float32 agrees to "
          "~1e-7 of the largest (3.2), a wrong normalisation is off by ≥ 2x",
          size=(64, 64), what="buffer"),
    Check("halton", gpu_halton, cpu_halton, MaxRelativeError(1e-6),
          "the GLSL radical inverse of indices 1..4096 is exact in base 2 and within ~1e-7 in base 3 "
          "(float32 powers of 1/3); one wrong digit moves a point by ≥ 1/4096 = 2.4e-4",
          size=(64, 64), what="buffer"),
    *(Check(f"histogram_{k}", _gpu_hist(k), _cpu_hist(k), Agreement(1.0),
            "counts are small integers, exact in a float target; only bins of points within 1e-5 of a bin "
            "edge (where float32 and float64 may disagree: 14 of 1024 bins here) are ignored, every other "
            "bin must match exactly (measured: all do; r = √ξ1 in the naive shader leaves 20 % agreeing)",
            params={"bins": 32, "hist_samples": 16384}, size=(64, 64), what="labels")
      for k in ("disk_naive", "disk_uniform")),
    Check("inner_ring_clumping", inner_ring_ratio, inner_ring_theory, ScalarAtLeast(3.0),
          "the wrong warp puts P(r < 1/4) = 1/4 of the samples in the inner ring, the right one 1/16: "
          "ratio 4 (measured 3.95 on 16384 samples, noise ±5 %); 3 leaves that room, a √ξ1 in both gives 1.00",
          params={"hist_samples": 16384}, size=(64, 64), what="scalar"),
    Check("importance_sampling_wins", importance_ratio, importance_theory, ScalarAtLeast(1.8),
          "for f = cos² θ the RMS error ratio uniform/cosine is √(3.51/0.548) ≈ 2.53 in theory (measured 2.55 "
          "over 64 seeded runs of N = 256, noise ~±10 %); 1.8 leaves that room; a cosine pdf of 1/π gives 0.25",
          size=(64, 64), what="scalar"),
    *CHI2_CHECKS,
    *MH_CHECKS,
)
