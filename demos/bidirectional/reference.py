"""CPU reference bidirectional path tracer (lecture section 6: "for each vertex on the camera path, check
visibility to each vertex on the light path"; Veach 1997, ch. 10), vectorised numpy over every sample
of a small image, seeded. The same algorithm as ``shaders/bidirectional/bdpt.frag``.

A path ``x̄ = (x_0, …, x_{k−1}, x_k = eye)`` of ``k`` scene vertices (the path tracer's ``P(p̄_k)``) can
be made by ``k`` strategies with ``t ≥ 2``: ``s`` vertices from a **light subpath** ``y_0 … y_{s−1}``
(``y_0`` uniform on the lights, ``p_A = 1/A``; then ``cos θ/π`` emission and BSDF sampling) and
``t = k + 1 − s`` from the **camera subpath** ``z_0 = eye, z_1, …``, joined by one shadow ray:

- ``s = 0``: ``z_{t−1}`` lies on a light: ``C_{0,t} = β_z L_e``;
- ``s = 1``: a fresh point ``y`` on a light: ``C_{1,t} = β_z f(z) L_e G(z, y) V(z, y) A``;
- ``s ≥ 2``: ``C_{s,t} = α_{s−1} f(y_{s−1}) G(y_{s−1}, z_{t−1}) V f(z_{t−1}) β_z``, ``G = |cos θ_y cos θ_z| / d²``,

with ``α_0 = L_e A``, ``α_1 = π α_0``, ``α_{j+1} = α_j f cos θ / p_ω`` and ``β`` the camera throughput.
Each is weighted by multiple importance sampling: ``w_s = p_s^β / Σ_i p_i^β`` (``β = 2`` the power
heuristic, ``β = 1`` the balance heuristic; ``uniform``: ``1 / #{i: p_i > 0}``), where ``p_i`` is the area
density of the whole path when its first ``i`` vertices come from the light,
``p_i = Π_{j<i} p_L(x_j) · Π_{j≥i} p_E(x_j)``; ``p_L(x_0) = 1/A``, ``p_L(x_1) = cos θ_0/π · |cos θ_1|/d²``,
``p_L(x_j) = p_ω(x_{j−1}: x_{j−2} → x_j) |cos θ_j| / d²`` and ``p_E`` the same from the eye's side
(``p_E(x_{k−1})``, the camera's, is common to every strategy with ``t ≥ 2`` and cancels). Strategies
run over ``i ≤ min(k − 1, s_max)``: ``s_max = 1`` is the path tracer with NEE and MIS; the ``t = 1``
strategies (light tracing, which splats to other pixels) are not used, so the weights sum to 1 over
the rest. Paths longer than ``max_length`` vertices are not traced (no Russian roulette: ``1 − a^k``
in the furnace).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from viewer.light_transport import MIRROR, SceneTracer, about, build_room, camera_of, camera_rays, dot

HEURISTICS = ("power", "balance", "uniform")
ESTIMATORS = ("bdpt", "path")  # every strategy, or s <= 1 (path tracing with NEE + MIS)
DEFAULTS: dict[str, Any] = {"scene": "indirect", "light_drop": 0.08, "max_length": 5, "heuristic": "power",
                            "estimator": "bdpt", "seed": 1}
EPS = 1e-5
CHUNK = 4096


def strategies(max_length: int) -> list[tuple[int, int]]:
    """Every ``(s, t)`` with ``t ≥ 2`` and ``k = s + t − 1 ≤ max_length``, by ``k`` then ``s``."""
    return [(s, k + 1 - s) for k in range(1, int(max_length) + 1) for s in range(k)]


def s_max_of(params: Mapping[str, Any]) -> int:
    return 1 if params["estimator"] == "path" else int(params["max_length"])


def _side(n: np.ndarray, w: np.ndarray) -> np.ndarray:
    return n * np.where(dot(n, w) > 0, 1.0, -1.0)[:, None]


def pdf_area(tr: SceneTracer, xa: np.ndarray, xb: np.ndarray, nb: np.ndarray, mb: np.ndarray, xc: np.ndarray,
             nc: np.ndarray) -> np.ndarray:
    """The area density of ``x_c`` sampled at ``x_b`` coming from ``x_a``: ``p_ω(ω_i) |cos θ_c| / |x_c − x_b|²``;
    1 where ``x_b`` is a mirror (a delta: its stand-in, the same on every strategy that can make the path)."""
    wo = xa - xb
    wo /= np.linalg.norm(wo, axis=1, keepdims=True)
    d = xc - xb
    d2 = dot(d, d)
    wi = d / np.sqrt(d2)[:, None]
    p = tr.brdf_pdf(mb, _side(nb, wo), wo, wi) * np.abs(dot(nc, wi)) / d2
    return np.where(tr.s["kind"][mb] == MIRROR, 1.0, p)


def path_pdfs(tr: SceneTracer, xp: np.ndarray, xn: np.ndarray, xm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``p_L(x_j)`` and ``p_E(x_j)`` ``(m, k)`` of paths ``xp (m, k + 1, 3)`` (``xp[:, k]`` the eye), normals
    ``xn (m, k, 3)`` (``xn[:, 0]`` the light's emitting side) and materials ``xm (m, k)``."""
    m, k = xm.shape
    pl, pe = np.zeros((m, k)), np.zeros((m, k))
    pl[:, 0] = 1.0 / tr.area
    if k > 1:
        d = xp[:, 1] - xp[:, 0]
        d2 = dot(d, d)
        wi = d / np.sqrt(d2)[:, None]
        pl[:, 1] = np.maximum(dot(xn[:, 0], wi), 0) / np.pi * np.abs(dot(xn[:, 1], wi)) / d2
    for j in range(2, k):
        pl[:, j] = pdf_area(tr, xp[:, j - 2], xp[:, j - 1], xn[:, j - 1], xm[:, j - 1], xp[:, j], xn[:, j])
    pe[:, k - 1] = 1.0
    for j in range(k - 2, -1, -1):
        pe[:, j] = pdf_area(tr, xp[:, j + 2], xp[:, j + 1], xn[:, j + 1], xm[:, j + 1], xp[:, j], xn[:, j])
    return pl, pe


def mis_weights(pl: np.ndarray, pe: np.ndarray, s_max: int, heuristic: str, delta: np.ndarray | None = None
                ) -> np.ndarray:
    """``w_i (m, top + 1)`` of every strategy ``i ≤ top = min(k − 1, s_max)`` for paths with densities
    ``pl, pe (m, k)``: ``p_i = Π_{j<i} p_L · Π_{j≥i} p_E``, ``w_i = p_i^β / Σ p^β`` (rows sum to 1).
    ``delta (m, k)``: the mirror vertices. A strategy whose connection ``x_{i−1} x_i`` ends on one has
    ``p_i = 0``; every other one samples the vertex after the mirror by the same delta (its density 1 in
    ``pl``/``pe``, from :func:`pdf_area`), which cancels in the ratios (Veach 10.3.5)."""
    k = pl.shape[1]
    top = min(k - 1, int(s_max))
    p = np.stack([np.prod(np.where(np.arange(k) < i, pl, pe), axis=1) for i in range(top + 1)], axis=1)
    if delta is not None:
        d = np.asarray(delta, dtype=bool)
        ends = np.zeros((len(d), top + 1), dtype=bool)
        ends[:, 1:] |= d[:, :top]
        ends |= d[:, :top + 1]
        p = np.where(ends, 0.0, p)
    if heuristic == "uniform":
        q = (p > 0).astype(np.float64)
    else:
        scale = np.maximum(p.max(axis=1, keepdims=True), 1e-300)
        q = (p / scale) ** (2.0 if heuristic == "power" else 1.0)
    total = q.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, q / total, 0.0)


class Bdpt:
    """The sampler of one scene and one setting (see the module docstring)."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.p = {**DEFAULTS, **dict(params)}
        self.tr = SceneTracer(build_room({"scene": self.p["scene"], "light_drop": self.p["light_drop"]}))
        self.k_max = int(self.p["max_length"])
        self.s_max = s_max_of(self.p)

    def light_subpath(self, rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
        """``n`` light subpaths of up to ``k_max − 1`` vertices: ``p, n (n, K, 3)``, ``m (n, K)``, ``alpha (n, K, 3)``
        (the throughput arriving at each) and ``count (n,)``."""
        tr, big = self.tr, max(self.k_max - 1, 1)
        out = {"p": np.zeros((n, big, 3)), "n": np.zeros((n, big, 3)), "m": np.zeros((n, big), dtype=np.int64),
               "alpha": np.zeros((n, big, 3)), "count": np.zeros(n, dtype=np.int64)}
        if self.s_max < 2 or self.k_max < 3:
            return out
        y, ny, le = tr.sample_emitter(rng.random((n, 3)))
        u = rng.random((n, 2))
        out["p"][:, 0], out["n"][:, 0], out["alpha"][:, 0], out["count"][:] = y, ny, le * tr.area, 1
        beta = le * tr.area * np.pi
        d = about(ny, np.sqrt(np.maximum(1 - u[:, 0], 0)), 2 * np.pi * u[:, 1])
        o = y + ny * EPS
        alive = np.arange(n)
        for j in range(1, self.k_max - 1):
            alive, _, _, x, ng, mat = tr.hits(o, d, alive)
            out["p"][alive, j], out["n"][alive, j], out["m"][alive, j] = x, ng, mat
            out["alpha"][alive, j], out["count"][alive] = beta[alive], j + 1
            if j == self.k_max - 2:
                break
            wo = -d[alive]
            wi, _, w = tr.brdf_sample(mat, _side(ng, wo), wo, rng.random((len(alive), 2)))
            go = w.max(axis=1) > 0
            beta[alive] *= w
            o[alive], d[alive] = x + _side(ng, wi) * EPS, wi
            alive = alive[go]
        return out

    def radiance(self, o: np.ndarray, d: np.ndarray, rng: np.random.Generator) -> dict[tuple[int, int], np.ndarray]:
        """Per strategy ``(s, t)``: ``(weighted, unweighted)`` contributions ``(n, 3)`` of each sample."""
        tr, n, K = self.tr, len(o), self.k_max
        light = self.light_subpath(rng, n)
        out = {st: (np.zeros((n, 3)), np.zeros((n, 3))) for st in strategies(K) if st[0] <= self.s_max}
        cp, cn = np.zeros((n, K + 1, 3)), np.zeros((n, K + 1, 3))
        cm = np.zeros((n, K + 1), dtype=np.int64)
        cp[:, 0] = o[0]
        beta = np.ones((n, 3))
        alive = np.arange(n)

        def add(rows: np.ndarray, s: int, c: int, contrib: np.ndarray, first: tuple | None = None) -> None:
            if not len(rows):
                return
            k = s + c
            xp = np.concatenate([light["p"][rows, :s], cp[rows, c:0:-1], cp[rows, :1]], axis=1)
            xn = np.concatenate([light["n"][rows, :s], cn[rows, c:0:-1]], axis=1)
            xm = np.concatenate([light["m"][rows, :s], cm[rows, c:0:-1]], axis=1)
            if first is not None:  # s = 1: the fresh light point
                xp[:, 0], xn[:, 0] = first
            pl, pe = path_pdfs(tr, xp, xn[:, :k], xm[:, :k])
            w = mis_weights(pl, pe, self.s_max, self.p["heuristic"], tr.s["kind"][xm[:, :k]] == MIRROR)[:, s]
            out[(s, c + 1)][0][rows] += contrib * w[:, None]
            out[(s, c + 1)][1][rows] += contrib

        for c in range(1, K + 1):
            if not len(alive):
                break
            alive, _, _, x, ng, mat = tr.hits(o, d, alive)
            dd = d[alive]
            cp[alive, c], cn[alive, c], cm[alive, c] = x, ng, mat
            wo = -dd
            nz = _side(ng, wo)
            xs = x + nz * EPS
            le = np.where((dot(ng, dd) < 0)[:, None], tr.s["emission"][mat], 0.0)
            lit = le.max(axis=1) > 0
            add(alive[lit], 0, c, beta[alive[lit]] * le[lit])
            u3 = rng.random((len(alive), 3))
            usable = tr.s["kind"][mat] != MIRROR
            if c < K and self.s_max >= 1:
                y, ny, ley = tr.sample_emitter(u3)
                to = y - xs
                d2 = dot(to, to)
                wi = to / np.sqrt(d2)[:, None]
                cos_y, cos_z = -dot(ny, wi), dot(nz, wi)
                ok = np.flatnonzero((cos_y > 0) & (cos_z > 0) & usable)
                ok = ok[tr.visible(xs[ok], y[ok])]
                f = tr.brdf(mat[ok], nz[ok], wo[ok], wi[ok])
                g = (cos_z[ok] * cos_y[ok] / d2[ok] * tr.area)[:, None]
                add(alive[ok], 1, c, beta[alive[ok]] * f * ley[ok] * g, (y[ok], ny[ok]))
            for s in range(2, min(self.s_max, K - c) + 1):
                i = s - 1
                rows = np.flatnonzero((light["count"][alive] > i) & usable)
                r = alive[rows]
                ly, lprev, lm = light["p"][r, i], light["p"][r, i - 1], light["m"][r, i]
                to = ly - xs[rows]
                d2 = dot(to, to)
                wi = to / np.sqrt(d2)[:, None]
                wy = lprev - ly
                wy /= np.linalg.norm(wy, axis=1, keepdims=True)
                ny = _side(light["n"][r, i], wy)
                cos_y, cos_z = -dot(ny, wi), dot(nz[rows], wi)
                ok = np.flatnonzero((cos_y > 0) & (cos_z > 0) & (tr.s["kind"][lm] != MIRROR))
                ok = ok[tr.visible(xs[rows[ok]], ly[ok] + ny[ok] * EPS)]
                fy = tr.brdf(lm[ok], ny[ok], wy[ok], -wi[ok])
                fz = tr.brdf(mat[rows[ok]], nz[rows[ok]], wo[rows[ok]], wi[ok])
                g = (cos_y[ok] * cos_z[ok] / d2[ok])[:, None]
                add(r[ok], s, c, light["alpha"][r[ok], i] * fy * g * fz * beta[r[ok]])
            if c == K:
                break
            wi, _, w = tr.brdf_sample(mat, nz, wo, rng.random((len(alive), 2)))
            go = w.max(axis=1) > 0
            beta[alive] *= w
            o[alive], d[alive] = x + _side(ng, wi) * EPS, wi
            alive = alive[go]
        return out


def trace_bdpt(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int) -> dict[str, Any]:
    """Trace ``size = (w, h)`` with ``spp`` samples per pixel (``params``: the demo's names, missing ones from
    :data:`DEFAULTS`; ``"camera"``: an ``OrbitCamera`` bookmark). Returns ``{"image": mean (h, w, 3),
    "var": variance of one sample, "n": spp, "strategies": {(s, t): mean of w_s C_{s,t}}, "strategies_var":
    {(s, t): variance of one w_s C_{s,t}}, "unweighted": {(s, t): mean of C_{s,t}}}``, float64, top row first."""
    b = Bdpt(params)
    w, h = int(size[0]), int(size[1])
    cam = camera_of(b.p)
    rng = np.random.default_rng(seed)
    pixels = np.repeat(np.arange(w * h), spp)
    sums, squares = np.zeros((w * h, 3)), np.zeros((w * h, 3))
    per: dict[tuple[int, int], list[np.ndarray]] = {}
    for start in range(0, len(pixels), CHUNK):
        px = pixels[start:start + CHUNK]
        o, d = camera_rays(cam, (w, h), px, rng.random((len(px), 2)))
        contrib = b.radiance(o, d, rng)
        total = sum(c[0] for c in contrib.values())
        for c in range(3):
            sums[:, c] += np.bincount(px, total[:, c], w * h)
            squares[:, c] += np.bincount(px, total[:, c] ** 2, w * h)
        for st, (cw, cu) in contrib.items():
            acc = per.setdefault(st, [np.zeros((w * h, 3)) for _ in range(3)])
            for c in range(3):
                acc[0][:, c] += np.bincount(px, cw[:, c], w * h)
                acc[1][:, c] += np.bincount(px, cu[:, c], w * h)
                acc[2][:, c] += np.bincount(px, cw[:, c] ** 2, w * h)
    mean = sums / spp
    var = np.maximum(squares / spp - mean ** 2, 0.0) * spp / max(spp - 1, 1)
    return {"image": mean.reshape(h, w, 3), "var": var.reshape(h, w, 3), "n": spp,
            "strategies": {st: (a[0] / spp).reshape(h, w, 3) for st, a in per.items()},
            "unweighted": {st: (a[1] / spp).reshape(h, w, 3) for st, a in per.items()},
            "strategies_var": {st: (np.maximum(a[2] / spp - (a[0] / spp) ** 2, 0) * spp / max(spp - 1, 1)
                                    ).reshape(h, w, 3) for st, a in per.items()}}


def render_reference(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int) -> np.ndarray:
    """The CPU estimate's image ``(h, w, 3)`` float64 linear radiance (see :func:`trace_bdpt`)."""
    return trace_bdpt(params, size, spp, seed)["image"]


def pixel_estimates(params: Mapping[str, Any], size: tuple[int, int], pixels: np.ndarray, spp: int, seed: int,
                    only: tuple[int, int] | None = None, weighted: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The estimate of a few ``pixels (n,)`` (row-major, top row first) of a ``size`` image: the mean ``(n, 3)``
    and the variance of one sample ``(n, 3)`` over ``spp`` samples each; ``only = (s, t)``: that strategy's
    contribution (``weighted``: ``w_{s,t} C_{s,t}``, else ``C_{s,t}``)."""
    b = Bdpt(params)
    rng = np.random.default_rng(seed)
    px = np.repeat(np.asarray(pixels, dtype=np.int64), spp)
    o, d = camera_rays(camera_of(b.p), size, px, rng.random((len(px), 2)))
    contrib = b.radiance(o, d, rng)
    k = 0 if weighted else 1
    zero = (np.zeros((len(px), 3)),) * 2
    x = contrib.get(only, zero)[k] if only is not None else sum(c[0] for c in contrib.values())
    x = x.reshape(len(pixels), spp, 3)
    return x.mean(axis=1), x.var(axis=1, ddof=1) if spp > 1 else np.zeros((len(pixels), 3))
