"""Metropolis–Hastings sampling (the lecture's "Metropolis sampling pseudo-code"), plain numpy.

The lecture's loop::

    X = X0
    for i = 1 to n
        X' = mutate(X)
        a = accept(X, X')
        if (random() < a)
            X = X'
        record(X)

The target is a mixture of Gaussian bumps the student edits, known only up to its normalisation
(Metropolis never needs ``Z``): ``f(x) = Σ_k w_k exp(−|x − μ_k|² / (2 s_k²))`` in 1D or 2D. The
mutation draws ``X' ~ T(X → ·) = N(X + δ, σ² I)``; the acceptance probability is Hastings'

    ``a(X → X') = min(1, f(X') T(X' → X) / (f(X) T(X → X')))``

For the symmetric random walk (δ = 0, Metropolis) the T's cancel; for the drifted walk (δ ≠ 0)
``T(X' → X) / T(X → X') = exp(−2 δ·(X' − X) / σ²)``. Leaving that factor out (``no_hastings``)
breaks detailed balance ``f(X) T(X → X') a(X → X') = f(X') T(X' → X) a(X' → X)``: the chain then
converges to a distribution shifted along δ, not to ``f / Z``.

Randomness is counter-based (a PCG hash of seed, chain, step and draw), so the GLSL chains of
``shaders/sampling/metropolis.vert`` draw exactly the same numbers as this reference; the chains
differ only by float32 rounding (and, rarely, an acceptance decided within that rounding).
"""

from __future__ import annotations

import numpy as np

from viewer.random import pcg

PROPOSALS = ("symmetric", "hastings", "no_hastings")
KIND_ID = {"symmetric": 0, "hastings": 1, "no_hastings": 2}
MAX_BUMPS = 8
# 1D bumps: (centre μ, width s, weight w); 2D bumps: (μx, μy, s, w)
BUMPS_1D = ((-2.0, 0.5, 1.0), (0.8, 0.7, 1.6), (2.8, 0.35, 0.5))
BUMPS_2D = ((-1.5, -1.0, 0.6, 1.0), (1.5, 0.5, 0.8, 1.4), (-0.5, 2.0, 0.4, 0.5))
RANGE = 5.0  # the 1D plots and χ² bins cover [−RANGE, RANGE]; 2D: [−RANGE_2D, RANGE_2D]²
RANGE_2D = 4.0


# --- the target f (unnormalised) --------------------------------------------------------------

def bumps_array(bumps, dim: int) -> np.ndarray:
    """Bumps as ``(k, dim + 2)`` float64 rows ``(μ..., s, w)``."""
    b = np.asarray(bumps, dtype=np.float64).reshape(-1, dim + 2)
    return b


def log_target(x: np.ndarray, bumps) -> np.ndarray:
    """``log f(x)`` for ``x`` ``(n, dim)``, by log-sum-exp over the bumps (no underflow far out):
    ``log f = log Σ_k w_k exp(q_k)``, ``q_k = −|x − μ_k|² / (2 s_k²)``. Bumps with ``w = 0`` are off."""
    x = np.asarray(x, dtype=np.float64)
    dim = x.shape[-1]
    b = bumps_array(bumps, dim)
    on = b[:, -1] > 0
    b = b[on]
    d2 = ((x[:, None, :] - b[None, :, :dim]) ** 2).sum(-1)
    t = np.log(b[:, -1])[None, :] - d2 / (2 * b[:, dim] ** 2)[None, :]
    m = t.max(axis=1)
    return m + np.log(np.exp(t - m[:, None]).sum(axis=1))


def target_density(x: np.ndarray, bumps) -> np.ndarray:
    """The normalised target ``f(x) / Z`` with ``Z = Σ_k w_k (√(2π) s_k)^dim``: ``(n,)`` float64."""
    x = np.asarray(x, dtype=np.float64)
    dim = x.shape[-1]
    b = bumps_array(bumps, dim)
    b = b[b[:, -1] > 0]
    z = float(np.sum(b[:, -1] * (np.sqrt(2 * np.pi) * b[:, dim]) ** dim))
    return np.exp(log_target(x, bumps)) / z


def _ndtr(x: np.ndarray) -> np.ndarray:
    from scipy.special import ndtr

    return ndtr(x)


def bin_probabilities_1d(edges: np.ndarray, bumps) -> np.ndarray:
    """``∫_bin f/Z dx`` for bins ``[e_i, e_{i+1})``, exactly from the normal CDF Φ:
    ``Σ_k (w_k s_k / Σ w s) (Φ((e_{i+1} − μ_k)/s_k) − Φ((e_i − μ_k)/s_k))``. ``(len(edges) − 1,)``."""
    b = bumps_array(bumps, 1)
    b = b[b[:, -1] > 0]
    mass = b[:, 2] * b[:, 1] / np.sum(b[:, 2] * b[:, 1])
    cdf = _ndtr((np.asarray(edges, dtype=np.float64)[:, None] - b[None, :, 0]) / b[None, :, 1])
    return (np.diff(cdf, axis=0) * mass[None, :]).sum(axis=1)


def bin_probabilities_2d(edges: np.ndarray, bumps) -> np.ndarray:
    """``∫∫_cell f/Z`` on the square grid ``edges × edges`` (isotropic bumps separate in x and y):
    ``(k, k)`` float64, row = y bin, column = x bin."""
    b = bumps_array(bumps, 2)
    b = b[b[:, -1] > 0]
    mass = b[:, 3] * b[:, 2] ** 2 / np.sum(b[:, 3] * b[:, 2] ** 2)
    e = np.asarray(edges, dtype=np.float64)[:, None]
    px = np.diff(_ndtr((e - b[None, :, 0]) / b[None, :, 2]), axis=0)  # (k, bumps)
    py = np.diff(_ndtr((e - b[None, :, 1]) / b[None, :, 2]), axis=0)
    return np.einsum("yk,xk,k->yx", py, px, mass)


# --- counter-based random numbers (the same in GLSL) -----------------------------------------------

def random_uniform(seed: int, chain: np.ndarray, step: int, k: int) -> np.ndarray:
    """The uniform ``ξ ∈ [0, 1)`` number ``k`` (0, 1: the mutation; 2: the acceptance) of ``step`` for
    each chain: ``hash(hash(hash(4·step + k) + seed) + chain)``, its top 24 bits over 2²⁴ (exact in
    float32). ``chain`` ``(n,)`` uint32; returns ``(n,)`` float64."""
    with np.errstate(over="ignore"):
        h = pcg(np.uint32((4 * step + k) & 0xFFFFFFFF) + np.zeros(1, np.uint32))
        h = pcg(h + np.uint32(seed & 0xFFFFFFFF))
        h = pcg(h + np.asarray(chain, dtype=np.uint32))
    return (h >> np.uint32(8)).astype(np.float64) / 16777216.0


# --- the chain --------------------------------------------------------------------------------------

def hastings_factor(x: np.ndarray, x_new: np.ndarray, delta: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """``T(X' → X) / T(X → X')`` for ``T(X → ·) = N(X + δ, σ² I)``: ``exp(−2 δ·(X' − X) / σ²)``, as its
    log ``(n,)``. ``sigma`` ``(n,)``."""
    return -2.0 * ((x_new - x) * delta).sum(-1) / sigma ** 2


def metropolis(bumps, dim: int, widths: np.ndarray, n_steps: int, kind: str = "symmetric",
               drift: float = 0.0, seed: int = 1, x0: float = 0.0, record: bool = True
               ) -> tuple[np.ndarray, np.ndarray]:
    """Run ``len(widths)`` independent Metropolis–Hastings chains of ``n_steps`` steps each.

    Chain ``c`` starts at ``X0 = (x0, …)`` and mutates with width ``σ_c = widths[c]``:
    ``X' = X + δ + σ_c z``, ``z = √(−2 ln(1 − ξ0)) (cos 2πξ1, sin 2πξ1)`` (Box–Muller),
    ``δ = drift · σ_c`` along +x (``kind = "symmetric"``: δ = 0). ``accept``: ``log a = min(0,
    log f(X') − log f(X) + log T(X' → X)/T(X → X'))`` — the last term left out for ``no_hastings``;
    ``X = X'`` when ``ξ2 < a``. Returns the recorded states ``(n_steps + 1, n, dim)`` float64
    (index 0 is X0; with ``record=False`` only ``(1, n, dim)``, the last) and the accept counts
    ``(n,)`` int.
    """
    if kind not in KIND_ID:
        raise ValueError(f"unknown proposal {kind!r}; one of {', '.join(PROPOSALS)}")
    sigma = np.asarray(widths, dtype=np.float64).reshape(-1)
    n = len(sigma)
    chains = np.arange(n, dtype=np.uint32)
    x = np.zeros((n, dim))
    x[:, 0] = x0
    if dim == 2:
        x[:, 1] = x0
    delta = np.zeros((n, dim))
    if kind != "symmetric":
        delta[:, 0] = drift * sigma
    lf = log_target(x, bumps)
    out = [x.copy()]
    accepted = np.zeros(n, dtype=np.int64)
    for t in range(1, int(n_steps) + 1):
        u0 = 1.0 - random_uniform(seed, chains, t, 0)
        u1 = random_uniform(seed, chains, t, 1)
        rho = np.sqrt(-2.0 * np.log(u0))
        z = np.stack([rho * np.cos(2 * np.pi * u1), rho * np.sin(2 * np.pi * u1)], axis=1)[:, :dim]
        x_new = x + delta + sigma[:, None] * z  # X' = mutate(X)
        lf_new = log_target(x_new, bumps)
        log_a = lf_new - lf
        if kind == "hastings":
            log_a = log_a + hastings_factor(x, x_new, delta, sigma)
        a = np.exp(np.minimum(log_a, 0.0))  # a = accept(X, X')
        take = random_uniform(seed, chains, t, 2) < a  # if (random() < a) X = X'
        x = np.where(take[:, None], x_new, x)
        lf = np.where(take, lf_new, lf)
        accepted += take
        if record:
            out.append(x.copy())  # record(X)
    return (np.stack(out) if record else x[None]), accepted


def one_step(bumps, x: np.ndarray, sigma: float, kind: str, drift: float, seed: int, chain: int, step: int
             ) -> dict[str, float | np.ndarray | bool]:
    """The lecture's loop body for one chain and step, with its numbers (as :func:`metropolis` does
    it): ``X' = mutate(X)``, ``f(X)``, ``f(X')``, the Hastings factor, ``a = accept(X, X')``, the
    uniform ``random()`` and whether ``X = X'``. ``x`` ``(dim,)``."""
    x = np.asarray(x, dtype=np.float64).reshape(1, -1)
    dim = x.shape[1]
    c = np.array([chain], dtype=np.uint32)
    u0, u1 = 1.0 - random_uniform(seed, c, step, 0), random_uniform(seed, c, step, 1)
    rho = np.sqrt(-2.0 * np.log(u0))
    z = np.stack([rho * np.cos(2 * np.pi * u1), rho * np.sin(2 * np.pi * u1)], axis=1)[:, :dim]
    delta = np.zeros((1, dim))
    if kind != "symmetric":
        delta[0, 0] = drift * sigma
    x_new = x + delta + sigma * z
    lf, lf_new = log_target(x, bumps)[0], log_target(x_new, bumps)[0]
    log_t = float(hastings_factor(x, x_new, delta, np.array([sigma]))[0]) if kind == "hastings" else 0.0
    a = float(np.exp(min(lf_new - lf + log_t, 0.0)))
    u = float(random_uniform(seed, c, step, 2)[0])
    return {"z": z[0], "X'": x_new[0], "f(X)": float(np.exp(lf)), "f(X')": float(np.exp(lf_new)),
            "T(X'->X)/T(X->X')": float(np.exp(log_t)), "a": a, "random()": u, "accepted": u < a}


def acceptance_widths(n: int = 16, lo: float = 0.05, hi: float = 50.0) -> np.ndarray:
    """The proposal widths of the acceptance-rate plot, log-spaced: ``(n,)`` float64."""
    return np.geomspace(lo, hi, n)


def histogram_1d(samples: np.ndarray, bins: int, span: float = RANGE) -> tuple[np.ndarray, np.ndarray]:
    """Counts of ``samples`` ``(m,)`` in ``bins`` equal bins over ``[−span, span]`` plus the two tails:
    ``(bins + 2,)`` float64 ordered (below, bins..., above), and the ``bins + 1`` edges."""
    edges = np.linspace(-span, span, bins + 1)
    s = np.asarray(samples, dtype=np.float64).reshape(-1)
    i = np.clip(np.floor((s + span) / (2 * span) * bins).astype(np.int64), -1, bins)
    return np.bincount(i + 1, minlength=bins + 2).astype(np.float64), edges


def histogram_2d(samples: np.ndarray, bins: int, span: float = RANGE_2D) -> np.ndarray:
    """Counts of 2D ``samples`` ``(m, 2)`` on ``bins × bins`` cells over ``[−span, span]²`` (row = y
    bin) plus one cell for everything outside: ``(bins² + 1,)`` float64."""
    s = np.asarray(samples, dtype=np.float64).reshape(-1, 2)
    ij = np.floor((s + span) / (2 * span) * bins).astype(np.int64)
    inside = ((ij >= 0) & (ij < bins)).all(axis=1)
    cells = np.bincount(ij[inside, 1] * bins + ij[inside, 0], minlength=bins * bins).astype(np.float64)
    return np.append(cells, float((~inside).sum()))


def expected_1d(bumps, bins: int, n: int, span: float = RANGE) -> np.ndarray:
    """``n ×`` the target's probability of each cell of :func:`histogram_1d` ``(bins + 2,)``."""
    edges = np.concatenate([[-np.inf], np.linspace(-span, span, bins + 1), [np.inf]])
    return n * bin_probabilities_1d(edges, bumps)


def expected_2d(bumps, bins: int, n: int, span: float = RANGE_2D) -> np.ndarray:
    """``n ×`` the target's probability of each cell of :func:`histogram_2d` ``(bins² + 1,)``."""
    cells = bin_probabilities_2d(np.linspace(-span, span, bins + 1), bumps).reshape(-1)
    return n * np.append(cells, max(0.0, 1.0 - float(cells.sum())))
