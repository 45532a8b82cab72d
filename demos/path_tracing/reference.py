"""CPU reference path tracer (lecture section 6: the rendering equation, the light transport equation,
path tracing), vectorised numpy over every path of a small image, seeded.

The radiance through a pixel is the rendering equation ``L_o(p, ωo) = L_e + ∫ f(p, ωo, ωi) L_i(p, ωi)
|cos θi| dωi`` unrolled into the path integral, estimated with one ray per bounce ("instead of
shooting multiple rays per intersection, we shoot only one ray") and many paths per pixel. A path
``p̄_k = (p_k, …, p_1, p_0 = camera)`` of ``k`` scene vertices contributes ``P(p̄_k)``; the lecture's
partition is ``L(p_1 → p_0) = P(p̄_1) + P(p̄_2) + Σ_{i≥3} P(p̄_i)``: emitted, direct, indirect.

Estimators (``estimator``), with ``β`` the path throughput ``Π f cos θ / p``:

- ``plain``: BSDF sampling only; emission is counted wherever a path hits an emitter: ``β L_e``.
- ``nee`` (next-event estimation): at every non-mirror vertex ``x`` a point ``y`` on the lights,
  uniform by area (``p_A = 1/A``), adds ``β f(x, ωo, ωi) L_e(y) cos θ_x cos θ_y V(x, y) / (|y − x|² p_A)``;
  emission reached by a BSDF ray then counts only from the camera or after a mirror.
- ``mis``: both, weighted by Veach's power heuristic ``w_a = p_a² / (p_a² + p_b²)``, the light's
  density in solid angle being ``p_ω = p_A |y − x|² / cos θ_y``.

Russian roulette (``rr``) from bounce ``rr_start`` on continues with ``q = min(max β, 0.95)`` and
divides ``β`` by ``q`` (unbiased); ``max_bounces`` truncates (biased by the missing paths).
Materials and scenes are in :mod:`demos.path_tracing.scene`. Camera rays go through a uniformly
random point of each pixel (a box filter), ``r(t) = o + t d`` from the orbit camera's matrices. The ray
caster, the light sampling, the materials and the camera are :mod:`viewer.light_transport`'s (shared with
the bidirectional path tracer); this module is the estimators and the GPU's random streams.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from demos.path_tracing.scene import MIRROR, build_scene
from viewer.camera import OrbitCamera
from viewer.light_transport import SceneTracer, camera_of, camera_rays, dot
from viewer.random import pcg

ESTIMATORS = ("plain", "nee", "mis")
ALL_LENGTHS = (1, 1 << 20)
PARTS = {"emitted": (1, 1), "direct": (2, 2), "indirect": (3, 1 << 20)}  # path lengths of P(p̄1), P(p̄2), Σ P(p̄i)
DEFAULTS: dict[str, Any] = {"scene": "cornell", "floor": "lambert", "tall_block": "lambert", "ks": 0.8,
                            "gloss": 60.0, "light_size": 1.0, "estimator": "mis", "max_bounces": 8, "rr": True,
                            "rr_start": 3, "seed": 1}
EPS = 1e-5  # ray origins leave the surface by this much (m), as in trace.frag
CHUNK = 8192  # paths traced at once


class Tracer(SceneTracer):
    """One scene prepared for vectorised tracing (:class:`~viewer.light_transport.SceneTracer`: the ray
    caster, light sampling and materials) and the path tracer's estimators (see the module docstring)."""

    def radiance(self, o: np.ndarray, d: np.ndarray, rng: np.random.Generator | PcgStreams, p: Mapping[str, Any],
                 record: list[dict[str, Any]] | None = None) -> np.ndarray:
        """``(n, 3, 3)``: the emitted, direct and indirect parts of each path's radiance.

        ``rng``: numpy's generator, or :class:`PcgStreams` (one GLSL stream per path, drawn in the
        shader's order: 3 numbers for the light sample, 2 for the BSDF, 1 for the roulette).
        ``record``: when given, path 0's vertices are appended (point, triangle, material, emitted and
        next-event contributions, throughput), for "explain this pixel"."""
        n_paths = len(o)
        out = np.zeros((n_paths, 3, 3))
        beta = np.ones((n_paths, 3))
        specular = np.ones(n_paths, dtype=bool)
        last_pdf = np.zeros(n_paths)
        alive = np.arange(n_paths)
        est = ESTIMATORS.index(p["estimator"])
        bounces = int(p["max_bounces"])

        def add(rows: np.ndarray, length: int, value: np.ndarray) -> None:
            out[rows, min(length, 3) - 1] += value
            if record is not None and len(rows) and rows[0] == 0 and record:
                record[-1]["emitted" if length == depth + 1 else "nee"] = np.asarray(value[0])

        def draw(k: int) -> np.ndarray:
            if isinstance(rng, PcgStreams):
                return rng.take(alive, k)
            return rng.random((len(alive), k))

        for depth in range(bounces + 1):
            if not len(alive):
                break
            alive, t, tri, x, ng, mat = self.hits(o, d, alive)
            dd = d[alive]
            cos_hit = dot(ng, dd)
            le = np.where((cos_hit < 0)[:, None], self.s["emission"][mat], 0.0)
            w = np.ones(len(alive))
            if est == 1:
                w = np.where(specular[alive], 1.0, 0.0)
            elif est == 2:
                with np.errstate(divide="ignore"):
                    light_pdf = t * t / (np.abs(cos_hit) * self.area)
                w = np.where(specular[alive], 1.0, _power(last_pdf[alive], light_pdf))
            if record is not None and len(alive) and alive[0] == 0:
                record.append({"x": x[0], "triangle": int(tri[0]), "material": int(mat[0]), "beta": beta[0].copy(),
                               "emitted": np.zeros(3), "nee": np.zeros(3), "mis weight": float(w[0])})
            add(alive, depth + 1, beta[alive] * le * w[:, None])
            if depth == bounces:
                break
            wo = -dd
            n = ng * np.where(dot(ng, wo) > 0, 1.0, -1.0)[:, None]
            xs = x + n * EPS
            u3 = draw(3)
            if est != 0:
                y, nl, le_y = self.sample_emitter(u3)
                to = y - xs
                dist2 = dot(to, to)
                wi = to / np.sqrt(dist2)[:, None]
                cos_l, cos_s = -dot(nl, wi), dot(n, wi)
                ok = (cos_l > 0) & (cos_s > 0) & (self.s["kind"][mat] != MIRROR)
                rows = np.flatnonzero(ok)
                if len(rows):
                    dist = np.sqrt(dist2[rows])
                    t_occ, _ = self.nearest(xs[rows], wi[rows], dist * (1 - 1e-4))
                    vis = rows[~np.isfinite(t_occ)]
                    light_pdf = dist2[vis] / (cos_l[vis] * self.area)
                    f = self.brdf(mat[vis], n[vis], wo[vis], wi[vis])
                    wl = _power(light_pdf, self.brdf_pdf(mat[vis], n[vis], wo[vis], wi[vis])) if est == 2 else 1.0
                    g = cos_s[vis] / light_pdf * wl  # cos θx / p_ω (p_ω already holds cos θy / d²)
                    add(alive[vis], depth + 2, beta[alive[vis]] * f * le_y[vis] * g[:, None])
            wi, pdf, weight = self.brdf_sample(mat, n, wo, draw(2))
            go = weight.max(axis=1) > 0
            beta[alive] *= weight
            specular[alive] = self.s["kind"][mat] == MIRROR
            last_pdf[alive] = pdf
            if p["rr"] and depth + 1 >= int(p["rr_start"]):
                q = np.minimum(beta[alive].max(axis=1), 0.95)
                go &= draw(1)[:, 0] < q
                beta[alive] /= np.where(q > 0, q, 1.0)[:, None]
            side = np.where(dot(ng, wi) > 0, 1.0, -1.0)[:, None]
            o[alive] = x + side * ng * EPS
            d[alive] = wi
            alive = alive[go]
        return out


def sample_state(x: np.ndarray, y: np.ndarray, seed: int, k: np.ndarray) -> np.ndarray:
    """``shaders/path_tracing/random.glsl``: the streams of samples ``k`` of pixels (x, y) (GL's y up), broadcast."""
    with np.errstate(over="ignore"):
        inner = pcg(np.uint32(seed & 0xFFFFFFFF) + pcg(np.asarray(k, dtype=np.uint32)))
        return pcg(np.asarray(x, dtype=np.uint32) + pcg(np.asarray(y, dtype=np.uint32) + inner))


def same_seed_paths(tracer: Tracer, params: Mapping[str, Any], camera: OrbitCamera, size: tuple[int, int],
                    xs: np.ndarray, ys: np.ndarray, spp: int, seed: int,
                    record: list[dict[str, Any]] | None = None) -> np.ndarray:
    """The ``spp`` paths of each pixel ``(xs, ys)`` (GL's y up) of a ``size`` trace exactly as ``trace.frag``
    draws them (its PCG streams, its jitter, its order of random numbers): ``(len(xs) · spp, 3, 3)``
    parts (emitted, direct, indirect), pixel-major. ``params``: the demo's values (:data:`DEFAULTS`)."""
    p = {**DEFAULTS, **dict(params)}
    xs, ys = (np.repeat(np.asarray(a, dtype=np.int64), spp) for a in (xs, ys))
    k = np.tile(np.arange(spp), len(xs) // max(spp, 1))
    streams = PcgStreams(sample_state(xs, ys, int(seed), k))
    jitter = streams.take(np.arange(len(xs)), 2)
    inv = np.linalg.inv(camera.projection(size[0] / max(size[1], 1)) @ camera.view())
    ndc = (np.stack([xs, ys], 1) + jitter) / np.array(size, dtype=np.float64) * 2 - 1
    q = np.c_[ndc, -np.ones(len(xs)), np.ones(len(xs))] @ inv.T
    eye = np.asarray(camera.eye, dtype=np.float64)
    d = q[:, :3] / q[:, 3:] - eye
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    return tracer.radiance(np.broadcast_to(eye, d.shape).copy(), d, streams, p, record)


def same_seed_image(params: Mapping[str, Any], camera: OrbitCamera, size: tuple[int, int], spp: int, seed: int,
                    window: tuple[int, int] = ALL_LENGTHS) -> np.ndarray:
    """The GPU's own estimate of a ``size`` trace, reproduced on the CPU with its seeds (see
    :func:`same_seed_paths`): ``(h, w, 3)`` float64 linear, top row first; only paths whose vertex
    count is in ``window`` count (the partition view's sub-views)."""
    p = {**DEFAULTS, **dict(params)}
    w, h = int(size[0]), int(size[1])
    yy, xx = np.mgrid[h - 1:-1:-1, 0:w]
    parts = same_seed_paths(Tracer(build_scene(p)), p, camera, (w, h), xx.ravel(), yy.ravel(), spp, seed)
    lo, hi = window
    mask = np.array([lo <= 1 <= hi, lo <= 2 <= hi, hi >= 3])
    return parts[:, mask].sum(axis=1).reshape(h, w, spp, 3).mean(axis=2)


class PcgStreams:
    """One GLSL ``rand`` stream per path: ``s = pcg(s)``, ``(s >> 8) / 2²⁴`` in [0, 1)."""

    def __init__(self, states: np.ndarray) -> None:
        self.s = np.asarray(states, dtype=np.uint32).copy()

    def take(self, rows: np.ndarray, k: int) -> np.ndarray:
        """The next ``k`` numbers of the streams ``rows``: ``(len(rows), k)`` float64."""
        out = np.empty((len(rows), k))
        for j in range(k):
            self.s[rows] = pcg(self.s[rows])
            out[:, j] = (self.s[rows] >> np.uint32(8)).astype(np.float64) / 16777216.0
        return out


def _power(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Veach's power heuristic ``a² / (a² + b²)`` (β = 2)."""
    a2, b2 = a * a, b * b
    with np.errstate(invalid="ignore", over="ignore"):
        return np.where(a2 + b2 > 0, a2 / np.maximum(a2 + b2, 1e-300), 0.0)


def trace_reference(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int,
                    window: tuple[int, int] = ALL_LENGTHS) -> dict[str, Any]:
    """Path-trace ``size = (w, h)`` with ``spp`` paths per pixel, seeded by ``seed``.

    ``params``: the demo's parameter names (missing ones from :data:`DEFAULTS`; ``"camera"``: an
    ``OrbitCamera`` bookmark). Only paths whose vertex count is in ``window`` count in ``image``.
    Returns ``{"image": mean (h, w, 3), "var": variance of one path (h, w, 3), "n": spp, "emitted",
    "direct", "indirect": the partition's means (h, w, 3)}``, float64, top row first; the three
    parts sum to the image with the full window (they are the same paths).
    """
    p = {**DEFAULTS, **dict(params)}
    w, h = int(size[0]), int(size[1])
    tracer = Tracer(build_scene(p))
    cam = camera_of(p)
    rng = np.random.default_rng(seed)
    pixels = np.repeat(np.arange(w * h), spp)
    sums = np.zeros((w * h, 3))
    squares = np.zeros((w * h, 3))
    parts = np.zeros((w * h, 3, 3))
    lo, hi = window
    mask = np.array([lo <= k <= hi for k in (1, 2)] + [hi >= 3])
    for start in range(0, len(pixels), CHUNK):
        px = pixels[start:start + CHUNK]
        o, d = camera_rays(cam, (w, h), px, rng.random((len(px), 2)))
        contrib = tracer.radiance(o, d, rng, p)
        if lo > 3:
            raise ValueError("windows starting past 3 vertices are not supported by the CPU reference")
        total = contrib[:, mask].sum(axis=1)
        for c in range(3):
            sums[:, c] += np.bincount(px, total[:, c], w * h)
            squares[:, c] += np.bincount(px, total[:, c] ** 2, w * h)
            for k in range(3):
                parts[:, k, c] += np.bincount(px, contrib[:, k, c], w * h)
    mean = sums / spp
    var = np.maximum(squares / spp - mean ** 2, 0.0) * spp / max(spp - 1, 1)
    out = {"image": mean.reshape(h, w, 3), "var": var.reshape(h, w, 3), "n": spp}
    for k, name in enumerate(PARTS):
        out[name] = (parts[:, k] / spp).reshape(h, w, 3)
    return out


def render_reference(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int) -> np.ndarray:
    """The CPU path tracer's image: ``(h, w, 3)`` float64 linear radiance, top row first (see
    :func:`trace_reference`)."""
    return trace_reference(params, size, spp, seed)["image"]
