"""The bidirectional demo's declared checks: statistical, seeded, GPU (the displayed passes of
``bdpt.frag``) against the numpy bidirectional path tracer (:func:`demos.bidirectional.reference.trace_bdpt`).

- ``furnace_*``: pbrt's furnace, paths of up to 8 vertices: ``L = 1 − 0.5⁸ = 0.9961``, within 0.025 of 1;
- ``gpu_vs_cpu``: the displayed image against the CPU's, pixel by pixel, Welch's t-test (:mod:`viewer.stats`);
- ``bdpt_equals_path``: BDPT's mean against the path tracer's (``s ≤ 1``) — the same integral;
- ``strategies_vs_cpu``: each weighted strategy cell's image mean, GPU against CPU (z-tests): the weights;
- ``strategies_sum``: the strategies view's cells, traced one by one, add up to the image view;
- ``unweighted_agree``: an unweighted strategy of one length alone estimates that length's paths, so it
  must equal the weighted sum of that length (the MIS weights sum to 1), by the image means;
- ``gpu_vs_cpu_caustic``, ``mean_vs_cpu_caustic``: the same two in the caustic scene (a mirror tray under
  the light): the mirrors' deltas in the MIS weights (connections on a mirror skipped, its delta cancelled);
- ``rmse_ratio``: in the indirectly lit room, BDPT's RMSE against the converged image (from each one's own
  per-pixel variance, both being unbiased) is below the path tracer's at the same samples per pixel.

Planted biases seen to fail (tests/test_bidirectional.py and the report): the power dropped from the MIS
numerator, ``α_1`` without its ``π``, a strategy filter that ignores ``t``, wrong area-pdf conversions, a
strategy connecting on a mirror left in the MIS sum.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import lru_cache
from typing import Any

import numpy as np

from demos.bidirectional.reference import strategies, trace_bdpt
from viewer.check_run import CheckRun
from viewer.checks import Check, MaxRelativeError, ScalarAtLeast
from viewer.stats import Furnace, MeanWithinCI, WelchImages

CPU_SEED = 20231
FURNACE = {"scene": "furnace", "max_length": 8, "spp": 64}
SMALL = (16, 16)
CAUSTIC = {"scene": "caustic", "spp": 128, "render_scale": 1.0}
CAUSTIC_SIZE = (12, 12)
K_CELLS = 4  # the strategies of paths of up to this many vertices are compared with the CPU's one by one
K_AGREE = 3  # the path length whose strategies are compared unweighted
# unweighted, s = 0 (a BSDF ray must hit the light) is too skewed for normal means at 256 spp, and s = 2 has
# infinite variance (G ∝ 1/d² where the two vertices meet in a corner): that is what the MIS weights are for
AGREE_S = 1
RATIO_MIN = 1.5  # measured 3.83 (see _WHY_RATIO)


@lru_cache(maxsize=8)
def _cpu(params: tuple, size: tuple[int, int], spp: int, seed: int) -> dict[str, Any]:
    return trace_bdpt(dict(params), size, spp, seed)


def cpu_image(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int = CPU_SEED) -> dict[str, Any]:
    """The CPU estimate (cached: checks share references)."""
    return _cpu(tuple(sorted(params.items())), tuple(size), int(spp), int(seed))


def _traced(v: Any) -> dict[str, Any]:
    return {k: v[k] for k in ("scene", "light_drop", "max_length", "heuristic", "estimator")}


def _slot(name: str, only: tuple[int, int] = (-1, -1), estimator: str | None = None) -> Any:
    from demos.bidirectional.views import Slot  # views holds no GL; imported here to keep checks light
    return Slot(name, "", only, estimator)


# --- the two sides -------------------------------------------------------------------------------

def furnace_gpu(run: CheckRun) -> np.ndarray:
    return run.demo.gpu_estimate(run.values, run.size)["image"]


def displayed(run: CheckRun) -> dict[str, Any]:
    return run.demo.displayed_estimate(run)


def cpu_of_values(spp: int) -> Callable[[CheckRun], dict[str, Any]]:
    def expected(run: CheckRun) -> dict[str, Any]:
        return cpu_image(_traced(run.values), run.size, spp)
    return expected


def gpu_of(estimator: str, seed_offset: int = 0) -> Callable[[CheckRun], dict[str, Any]]:
    def side(run: CheckRun) -> dict[str, Any]:
        values = run.values.with_(estimator=estimator, seed=run.values.seed + seed_offset)
        return run.demo.gpu_estimate(values, run.size, _slot(f"check_{estimator}", estimator=estimator))
    return side


def strategy_sum(run: CheckRun) -> np.ndarray:
    """Σ_{s,t} of the strategies view's cells (weighted, same seed as the image: the same samples)."""
    v = run.values.with_(view="strategies", weighted=True)
    return sum(run.demo.gpu_estimate(v, run.size, _slot(f"s{s}t{t}", (s, t)))["image"]
               for s, t in strategies(v.max_length))


def _cell_means(cells: list[dict[str, Any]]) -> tuple[np.ndarray, np.ndarray]:
    """Each cell's mean over its pixels ``(cells, 3)`` and that mean's standard error (pixels are independent)."""
    mean = np.array([c["image"].mean(axis=(0, 1)) for c in cells])
    se = np.array([np.sqrt((c["var"] / c["n"]).sum(axis=(0, 1))) / (c["var"].shape[0] * c["var"].shape[1])
                   for c in cells])
    return mean, se


def strategies_gpu(run: CheckRun) -> dict[str, Any]:
    """The strategies view's weighted cells ``w_{s,t} C_{s,t}`` of every ``k ≤ K_CELLS``: their image means minus
    the CPU's, with the standard error of the difference (``{"image": (cells, 3), "se": (cells, 3)}``)."""
    v = run.values.with_(view="strategies", weighted=True)
    gpu = _cell_means([run.demo.gpu_estimate(v, run.size, _slot(f"s{s}t{t}", (s, t))) for s, t in strategies(K_CELLS)])
    ref = cpu_image(_traced(run.values), run.size, 128)
    cpu = _cell_means([{"image": ref["strategies"][st], "var": ref["strategies_var"][st], "n": ref["n"]}
                       for st in strategies(K_CELLS)])
    return {"image": gpu[0] - cpu[0], "se": np.hypot(gpu[1], cpu[1])}


def zeros_of_cells(run: CheckRun) -> np.ndarray:
    return np.zeros((len(strategies(K_CELLS)), 3))


def mean_difference(actual: Callable[[CheckRun], dict[str, Any]], expected: Callable[[CheckRun], dict[str, Any]]
                    ) -> Callable[[CheckRun], dict[str, Any]]:
    """The two estimates' means over the image, per channel, ``actual − expected`` with its standard error:
    ``{"image": (1, 3), "se": (1, 3)}`` — far more sensitive to a small bias than any one pixel."""
    def side(run: CheckRun) -> dict[str, Any]:
        a, e = _cell_means([actual(run)]), _cell_means([expected(run)])
        return {"image": a[0] - e[0], "se": np.hypot(a[1], e[1])}
    return side


def zeros3(run: CheckRun) -> np.ndarray:
    return np.zeros((1, 3))


def image_view(run: CheckRun) -> np.ndarray:
    return run.demo.gpu_estimate(run.values, run.size)["image"]


def unweighted_gpu(run: CheckRun) -> dict[str, Any]:
    """The unweighted ``C_{s,t}`` of strategy ``s = AGREE_S`` of length ``K_AGREE`` (its own seed)."""
    v = run.values.with_(view="strategies", weighted=False, seed=run.values.seed + 101)
    return run.demo.gpu_estimate(v, run.size, _slot("u", (AGREE_S, K_AGREE + 1 - AGREE_S)))


def weighted_length_gpu(run: CheckRun) -> dict[str, Any]:
    """Σ_s w_s C_{s,t} over the strategies of length ``K_AGREE``, as one estimate: the image with
    ``max_length = K_AGREE`` minus one with ``K_AGREE − 1`` (independent seeds: the variances add)."""
    v = run.values.with_(view="image", weighted=True)
    long = run.demo.gpu_estimate(v.with_(max_length=K_AGREE), run.size, _slot("len_k"))
    short = run.demo.gpu_estimate(v.with_(max_length=K_AGREE - 1, seed=v.seed + 7), run.size, _slot("len_k1"))
    return {"image": long["image"] - short["image"], "var": long["var"] + short["var"], "n": long["n"]}


def relative_rmse(est: dict[str, Any], ref: np.ndarray, spp: int) -> float:
    """The expected relative RMSE of an unbiased estimate at ``spp`` samples per pixel:
    ``√(mean over pixels of (s²/N) / (L̄² + 0.01))`` (relative MSE, as rendering papers report it, so the few
    saturated pixels on the light's patch do not make the whole measure), ``s²`` from its own samples."""
    return float(np.sqrt(np.mean(est["var"] / spp / (ref ** 2 + 0.01))))


def rmse_ratio(run: CheckRun) -> float:
    """relRMSE(path tracer) / relRMSE(BDPT) at equal samples per pixel, from the 256-sample estimates of
    each (their mean, pooled, is the converged image's stand-in; ``bdpt_equals_path`` checks they agree)."""
    est = {e: gpu_of(e, k)(run) for k, e in enumerate(("path", "bdpt"))}
    ref = 0.5 * (est["path"]["image"] + est["bdpt"]["image"])
    return relative_rmse(est["path"], ref, 1) / relative_rmse(est["bdpt"], ref, 1)


def _nothing(run: CheckRun) -> None:
    return None


_WHY_FURNACE = ("pbrt-v4's furnace: L = L_e / (1 − a) = 1, cut at 8 vertices 1 − 0.5⁸ = 0.9961; 64 spp over the "
                "image give a mean within ~0.003 of that, so 0.025 is the field's tolerance, not noise")
_WHY_WELCH = ("two unbiased estimators of the same pixel differ only by noise: Welch's t per pixel and channel, "
              "Šidák-corrected, and ≥ 99.75 % of pixels must pass (viewer.stats)")
_WHY_MEAN = ("the image's mean per channel, the same two estimates as the Welch check above: their difference is 0 "
             "within its standard error (pixels independent; z-tests, Šidák over channels, α = 0.01)")
_WHY_RATIO = ("relative RMSE √(mean (s²/N) / (L̄² + 0.01)) at equal N of two unbiased estimates (their means "
              "agree: bdpt_equals_path), light 8 cm under the ceiling, 16×16 at 256 spp: measured path / BDPT = 3.83 "
              "(llvmpipe, seeds fixed); the bound 1.5 fails BDPT with uniform weights (measured 1.23) or no better "
              "than the path tracer")

CHECKS: tuple[Check, ...] = (
    Check("furnace_bdpt", furnace_gpu, _nothing, Furnace(0.025), _WHY_FURNACE,
          params={**FURNACE, "estimator": "bdpt"}, size=SMALL),
    Check("furnace_path", furnace_gpu, _nothing, Furnace(0.025), _WHY_FURNACE,
          params={**FURNACE, "estimator": "path"}, size=SMALL),
    Check("gpu_vs_cpu", displayed, cpu_of_values(128), WelchImages(), _WHY_WELCH + "; the GPU side is the displayed "
          "image view's accumulator after a normal frame", params={"spp": 256, "render_scale": 1.0}, size=SMALL),
    Check("bdpt_equals_path", gpu_of("bdpt"), gpu_of("path", 1), WelchImages(), _WHY_WELCH + "; BDPT and the path "
          "tracer (s ≤ 1) estimate the same integral; the light 20 cm under the ceiling, as with it 8 cm under the "
          "path tracer's rare hits of the bright patch are too skewed at 256 spp for Welch's normal means",
          params={"spp": 256, "light_drop": 0.2}, size=SMALL),
    Check("mean_vs_cpu", mean_difference(displayed, cpu_of_values(128)), zeros3, MeanWithinCI(), _WHY_MEAN,
          params={"spp": 256, "render_scale": 1.0}, size=SMALL),
    Check("mean_bdpt_vs_path", mean_difference(gpu_of("bdpt"), gpu_of("path", 1)), zeros3, MeanWithinCI(),
          _WHY_MEAN, params={"spp": 256, "light_drop": 0.2}, size=SMALL),
    Check("gpu_vs_cpu_caustic", displayed, cpu_of_values(96), WelchImages(), _WHY_WELCH + "; the caustic scene: "
          "every path through the mirror tray has a delta vertex, which the weights must skip and cancel",
          params=CAUSTIC, size=CAUSTIC_SIZE),
    Check("mean_vs_cpu_caustic", mean_difference(displayed, cpu_of_values(96)), zeros3, MeanWithinCI(), _WHY_MEAN
          + "; the caustic scene (the light reaches the room only by the mirror tray and the ceiling)",
          params=CAUSTIC, size=CAUSTIC_SIZE),
    Check("strategies_vs_cpu_caustic", strategies_gpu, zeros_of_cells, MeanWithinCI(),
          f"the weighted strategy cells of k ≤ {K_CELLS} in the caustic scene, GPU minus CPU, as above: a strategy "
          "beyond a mirror vertex must weigh the path by the mirror's delta cancelled (density 1), not as impossible",
          params=CAUSTIC, size=CAUSTIC_SIZE),
    Check("strategies_vs_cpu", strategies_gpu, zeros_of_cells, MeanWithinCI(),
          f"each weighted strategy cell of k ≤ {K_CELLS}: its mean over the image, GPU minus CPU, is 0 within its "
          "standard error (z-tests, Šidák over cells and channels): the MIS weights themselves, not only their sum",
          params={"spp": 256, "render_scale": 1.0}, size=SMALL),
    Check("strategies_vs_cpu_cornell", strategies_gpu, zeros_of_cells, MeanWithinCI(),
          "as above in the Cornell box, whose light faces the room: paths that reach the light directly from the "
          "first bounce (s = 0 against s = 1, next-event estimation) weigh each other there, which the indirectly "
          "lit rooms never exercise",
          params={"scene": "cornell", "spp": 256, "render_scale": 1.0}, size=SMALL),
    Check("strategies_sum", strategy_sum, image_view, MaxRelativeError(1e-4),
          "the weights w_{s,t} of a path sum to 1, so the strategy cells (the same samples) add up to the image; "
          "1e-4 of the brightest pixel covers float32 sums in another order", params={"spp": 16}, size=SMALL),
    Check("unweighted_agree", mean_difference(unweighted_gpu, weighted_length_gpu), zeros3, MeanWithinCI(),
          f"the unweighted strategy s = {AGREE_S}, t = {K_AGREE + 1 - AGREE_S} alone estimates every path of k = "
          f"{K_AGREE} vertices, as does the MIS-weighted sum of that length's strategies (the weights sum to 1): "
          + _WHY_MEAN,
          params={"spp": 256, "scene": "indirect"}, size=SMALL),
    Check("rmse_ratio", rmse_ratio, _nothing, ScalarAtLeast(RATIO_MIN), _WHY_RATIO,
          params={"scene": "indirect", "spp": 256}, size=SMALL, what="scalar"),
)
