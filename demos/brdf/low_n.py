"""GPU-vs-CPU sides of the brdf check ``evaluate_low_n_and_horizon``: f_r of broad lobes (n ≈ 1, where
the normalisations vary most with n) on random pairs, a quarter of ωi and of ωo below the horizon
(the lecture's f_r = 0 there)."""

from __future__ import annotations

import numpy as np

from demos.brdf import reference as ref
from viewer.check_run import CheckRun

PAIRS, SEED = 2048, 11
LOW_N = {"phong_low": {"type": "phong", "kd": 0.2, "ks": 0.7, "n": 1.0},  # broad lobes: the normalisation's
         "blinn_low": {"type": "blinn_phong", "kd": 0.2, "ks": 0.7, "n": 1.0},  # n-dependence is large here
         "retro_low": {"type": "retro", "kd": 0.2, "ks": 0.7, "n": 1.5}}


def _low_pairs(m: ref.Material) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random upper ``(ωo, ωi)``, half of ωi from the lobe's sampler, then every fourth ωi and every fourth
    ωo turned below the horizon (f = 0 there); ``u`` for the capture."""
    rng = np.random.default_rng(SEED)
    wo, wi = (rng.normal(size=(PAIRS, 3)) for _ in range(2))
    for d in (wo, wi):
        d[:, 2] = np.abs(d[:, 2]) + 1e-3
        d /= np.linalg.norm(d, axis=1, keepdims=True)
    u = rng.random((PAIRS, 2))
    s, _ = ref.sample(m, wo[: PAIRS // 2], u[PAIRS // 2:])
    ok = s[:, 2] > 1e-3
    wi[: PAIRS // 2][ok] = s[ok]
    wi[::4, 2] *= -1
    wo[1::4, 2] *= -1
    return wo, wi, u


def gpu_low_n(run: CheckRun) -> np.ndarray:
    return np.stack([run.demo.gpu_capture(m, *_low_pairs(m))[:, 0] for m in LOW_N.values()], 1)


def cpu_low_n(run: CheckRun) -> np.ndarray:
    return np.stack([ref.evaluate(m, *_low_pairs(m)[:2]) for m in LOW_N.values()], 1)


