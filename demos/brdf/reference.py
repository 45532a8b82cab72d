"""CPU reference of the BRDF demo: the lecture's categories of materials as BRDFs, their sampling,
pdfs and albedos, in plain numpy (lecture section 6, "Categories of different materials", "BRDF",
"Rendering equation").

Directions are unit vectors in the **local frame** (z = the surface normal), ``(n, 3)`` float64;
``wo`` points to the viewer, ``wi`` to the light; both leave the surface. A material is a dict
``{"type": "mirror" | "lambert" | "phong" | "blinn_phong" | "retro", ...}`` with scalar reflectances
``kd`` (diffuse), ``ks`` (specular) and exponent ``n``. The BRDF (lecture)::

    f_r(p, ωo, ωi) = dL_o(p, ωo) / (L_i(p, ωi) cos θi dωi)                [1/sr]

- ``mirror`` (ideal specular): ``f = ks δ(ωi − R(ωo)) / cos θi`` with ``R(ω) = (−x, −y, z)``: only
  :func:`sample` can find it (``pdf = inf``, weight ``ks``); :func:`evaluate` and :func:`pdf` are 0.
- ``lambert`` (ideal diffuse, "uniform reflection in all directions"): ``f = kd / π``.
- ``phong`` (glossy, "majority of light in the reflection direction"), normalised Phong lobe
  (Lafortune & Willems 1994)::

      f = kd/π + ks (n + 2)/(2π) max(0, R(ωo)·ωi)^n

  ``(n + 2)/(2π)`` makes ``∫ f cos θi dωi = ks`` at normal incidence (``∫ cos^{n+1} θ dω = 2π/(n+2)``);
  elsewhere the lobe is cut by the horizon and the albedo is lower, so ``kd + ks ≤ 1`` conserves energy.
- ``blinn_phong``: ``f = kd/π + ks N(n) max(0, N·H)^n`` with ``H = (ωo + ωi)/|ωo + ωi|`` and
  ``N(n) = 1 / (8π [2(1 − 2^{−(n+4)/2})/(n+4) − (1 − 2^{−(n+2)/2})/(n+2)])``, the exact value that
  gives albedo ``ks`` at normal incidence (the popular ``(n + 8)/(8π)`` approximates it from above and
  reflects 7 % more energy than arrives at ``n = 10``). ``N(0) = 1/π``.
- ``retro`` (retro-reflective, "back toward the source"): the Phong lobe about ``ωo`` itself::

      f = kd/π + ks (n + 2)/(2π) max(0, ωo·ωi)^n

Every BRDF here is reciprocal (``f(ωo, ωi) = f(ωi, ωo)``) and 0 unless both directions are above
the surface. Sampling draws the lobe with probability ``P = ks/(kd + ks)`` (reusing ``u1``), else the
cosine-weighted hemisphere; the lobe's axis ``a`` is ``R(ωo)``, ``ωo`` or (Blinn–Phong, for ``H``) the
normal, with ``cos α = u1^{1/(n+1)}``, ``φ = 2π u2`` (density ``(n+1)/(2π) cos^n α`` about ``a``; a
Blinn–Phong ``ωi = 2(ωo·H)H − ωo`` has ``pdf = p_H / (4 |ωo·H|)``). A sample below the horizon has
``f = 0`` (it counts as 0; it is not drawn again), so the pdf is the lobe's over the whole sphere.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from viewer.random import pcg

Material = Mapping[str, Any]
TYPES = ("mirror", "lambert", "phong", "blinn_phong", "retro")
LOBED = ("phong", "blinn_phong", "retro")
TYPE_CODE = {t: i for i, t in enumerate(TYPES)}  # the GLSL's m.type

# shared by the demo and its checks
BACKGROUND = (0.055, 0.06, 0.075)
CAMERA_DEFAULTS: dict[str, Any] = {"yaw": 35.0, "pitch": 22.0, "distance": 3.6, "fov": 40.0, "near": 0.05,
                                   "far": 50.0, "target": (0.0, 0.4, 0.0)}
CHECK_MATERIALS: dict[str, dict[str, Any]] = {
    "lambert": {"type": "lambert", "kd": 0.8},
    "phong": {"type": "phong", "kd": 0.25, "ks": 0.7, "n": 12.0},
    "blinn_phong": {"type": "blinn_phong", "kd": 0.2, "ks": 0.75, "n": 30.0},
    "retro": {"type": "retro", "kd": 0.15, "ks": 0.8, "n": 8.0},
}


def material(type: str, kd: float = 0.0, ks: float = 0.0, n: float = 1.0) -> dict[str, Any]:
    """A material dict (unused keys of a type are kept: they do nothing)."""
    if type not in TYPES:
        raise ValueError(f"unknown material type {type!r}; valid: {', '.join(TYPES)}")
    return {"type": type, "kd": float(kd), "ks": float(ks), "n": float(n)}


def _p(m: Material, key: str) -> float:
    return float(m.get(key, 0.0 if key in ("kd", "ks") else 1.0))


# --- directions --------------------------------------------------------------------------------

def direction(theta_deg: float, phi_deg: float = 0.0) -> np.ndarray:
    """The unit direction at polar angle θ from the normal and azimuth φ: ``(3,)`` float64."""
    t, p = np.radians(theta_deg), np.radians(phi_deg)
    return np.array([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])


def _rows(v: np.ndarray, n: int | None = None) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    a = a.reshape(-1, 3)
    return np.broadcast_to(a, (n, 3)) if n is not None and len(a) == 1 else a


def mirror_direction(w: np.ndarray) -> np.ndarray:
    """``R(ω) = 2 (ω·N) N − ω`` with N = z: ``(−x, −y, z)``."""
    return np.asarray(w, dtype=np.float64) * np.array([-1.0, -1.0, 1.0])


def frame(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents ``(t, b)`` with ``t × b = a`` for unit axes ``a`` ``(n, 3)`` (Duff et al. 2017,
    branchless; the GLSL uses the same)."""
    a = np.asarray(a, dtype=np.float64)
    s = np.where(a[:, 2] >= 0, 1.0, -1.0)
    p = -1.0 / (s + a[:, 2])
    q = a[:, 0] * a[:, 1] * p
    t = np.stack([1 + s * a[:, 0] ** 2 * p, s * q, -s * a[:, 0]], axis=1)
    b = np.stack([q, s + a[:, 1] ** 2 * p, -a[:, 1]], axis=1)
    return t, b


def about(a: np.ndarray, cos_alpha: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Directions at angle α from the axes ``a`` ``(n, 3)`` and azimuth φ about them: ``(n, 3)``."""
    t, b = frame(a)
    s = np.sqrt(np.clip(1.0 - cos_alpha ** 2, 0.0, 1.0))
    return (s * np.cos(phi))[:, None] * t + (s * np.sin(phi))[:, None] * b + cos_alpha[:, None] * a


def blinn_norm(n: float) -> float:
    """``N(n)`` such that ``∫ N (N·H)^n cos θi dωi = 1`` at normal incidence (see the module docstring)."""
    h = 0.5
    return float(1.0 / (8 * np.pi * (2 * (1 - h ** ((n + 4) / 2)) / (n + 4) - (1 - h ** ((n + 2) / 2)) / (n + 2))))


def lobe_axis(m: Material, wo: np.ndarray) -> np.ndarray:
    """The axis the lobe is drawn about: ``R(ωo)`` (Phong), ``ωo`` (retro), the normal (Blinn–Phong's H)."""
    wo = _rows(wo)
    if m["type"] == "retro":
        return wo
    if m["type"] == "blinn_phong":
        return np.broadcast_to(np.array([0.0, 0.0, 1.0]), wo.shape)
    return mirror_direction(wo)


# --- the BRDFs -------------------------------------------------------------------------------

def _half(wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """The half vector flipped into the upper hemisphere (so every sampled H is found again)."""
    h = wo + wi
    h = h / np.maximum(np.linalg.norm(h, axis=1, keepdims=True), 1e-300)
    return h * np.where(h[:, 2] < 0, -1.0, 1.0)[:, None]


def lobe(m: Material, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """The specular lobe per unit ``ks`` (no horizon test): ``(n,)`` float64."""
    n = _p(m, "n")
    t = m["type"]
    if t == "blinn_phong":
        c = np.maximum(_half(wo, wi)[:, 2], 0.0)
        return blinn_norm(n) * c ** n
    c = np.maximum(np.sum(lobe_axis(m, wo) * wi, axis=1), 0.0)
    return (n + 2) / (2 * np.pi) * c ** n


def evaluate(m: Material, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """``f_r(ωo, ωi)`` in 1/sr for ``(n, 3)`` directions (0 below either horizon; 0 for the mirror's delta)."""
    wi = _rows(wi)
    wo = _rows(wo, len(wi))
    wi = _rows(wi, len(wo))
    above = (wo[:, 2] > 0) & (wi[:, 2] > 0)
    t = m["type"]
    if t == "mirror":
        return np.zeros(len(wo))
    f = np.full(len(wo), _p(m, "kd") / np.pi)
    if t in LOBED:
        f = f + _p(m, "ks") * lobe(m, wo, wi)
    return np.where(above, f, 0.0)


def _spec_prob(m: Material) -> float:
    if m["type"] not in LOBED:
        return 0.0
    kd, ks = _p(m, "kd"), _p(m, "ks")
    return ks / (kd + ks) if kd + ks > 0 else 0.0


def lobe_pdf(m: Material, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """The density of the lobe sampler over the whole sphere: ``(n+1)/(2π) cos^n α`` about the axis
    (Blinn–Phong: ``p_H(H) / (4 |ωo·H|)``)."""
    n = _p(m, "n")
    if m["type"] == "blinn_phong":
        h = _half(wo, wi)
        ph = (n + 1) / (2 * np.pi) * np.maximum(h[:, 2], 0.0) ** n
        return ph / np.maximum(4 * np.abs(np.sum(wo * h, axis=1)), 1e-300)
    c = np.maximum(np.sum(lobe_axis(m, wo) * wi, axis=1), 0.0)
    return (n + 1) / (2 * np.pi) * c ** n


def pdf(m: Material, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """The density over solid angle of :func:`sample`'s ``ωi`` given ``ωo``: ``(n,)`` (0 for the mirror)."""
    wi = _rows(wi)
    wo = _rows(wo, len(wi))
    wi = _rows(wi, len(wo))
    if m["type"] == "mirror":
        return np.zeros(len(wo))
    ps = _spec_prob(m)
    diffuse = np.maximum(wi[:, 2], 0.0) / np.pi
    return (1 - ps) * diffuse + (ps * lobe_pdf(m, wo, wi) if ps > 0 else 0.0)


def sample(m: Material, wo: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Draw ``ωi`` given ``ωo`` from ``u`` ``(n, 2)`` in [0, 1)²: ``(wi (n, 3), pdf (n,))``.

    The mirror returns ``R(ωo)`` and ``pdf = inf`` (a delta). Otherwise the lobe is chosen when
    ``u1 < P`` (``u1 ← u1/P``), else the diffuse part (``u1 ← (u1 − P)/(1 − P)``).
    """
    u = np.asarray(u, dtype=np.float64).reshape(-1, 2)
    wo = _rows(wo, len(u))
    if m["type"] == "mirror":
        return mirror_direction(wo), np.full(len(u), np.inf)
    ps = _spec_prob(m)
    spec = u[:, 0] < ps
    u1 = np.where(spec, u[:, 0] / max(ps, 1e-300), (u[:, 0] - ps) / max(1 - ps, 1e-300))
    u1 = np.clip(u1, 0.0, 1.0)
    phi = 2 * np.pi * u[:, 1]
    # diffuse: the cosine-weighted hemisphere (the uniform disk lifted)
    r = np.sqrt(u1)
    wi = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(0.0, 1 - u1))], axis=1)
    if ps > 0:
        n = _p(m, "n")
        c = u1 ** (1.0 / (n + 1.0))
        w = about(lobe_axis(m, wo), c, phi)
        if m["type"] == "blinn_phong":
            w = 2 * np.sum(wo * w, axis=1)[:, None] * w - wo  # w was H: reflect ωo about it
        wi = np.where(spec[:, None], w, wi)
    return wi, pdf(m, wo, wi)


def sample_weight(m: Material, wo: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(ωi, f cos θi / pdf)``: one sample of the reflection integral's integrand over its pdf
    (the mirror's weight is ``ks``; a sample below the horizon weighs 0)."""
    wi, p = sample(m, wo, u)
    wo = _rows(wo, len(wi))
    if m["type"] == "mirror":
        return wi, np.where(wo[:, 2] > 0, _p(m, "ks"), 0.0)
    f = evaluate(m, wo, wi)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(p > 0, f * np.maximum(wi[:, 2], 0.0) / p, 0.0)
    return wi, w


# --- albedo by quadrature --------------------------------------------------------------------

def _phi_integral(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``∫_0^{2π} max(0, a + b cos φ) dφ`` for ``b ≥ 0`` (closed form)."""
    b = np.maximum(b, 1e-300)
    x = np.clip(-a / b, -1.0, 1.0)
    return np.where(a >= b, 2 * np.pi * a, np.where(a <= -b, 0.0,
                    2 * (a * np.arccos(x) + b * np.sqrt(np.maximum(1 - x * x, 0.0)))))


def albedo(m: Material, wo: np.ndarray, nodes: int = 512) -> np.ndarray:
    """The directional albedo ``ρ(ωo) = ∫_H f(ωo, ωi) cos θi dωi`` ``(n,)`` by quadrature (no sampling).

    Diffuse part: ``kd`` exactly. Lobes are integrated in their own warped coordinates
    ``t = cos^{n+1} α`` (Gauss–Legendre, ``nodes`` points, per 1/8 of [0, 1]): Phong/retro with the φ
    integral in closed form (:func:`_phi_integral`); Blinn–Phong over H with ``dωi = 4 (ωo·H) dωH`` and
    a midpoint rule in φ.
    """
    wo = _rows(wo)
    above = wo[:, 2] > 0
    t = m["type"]
    if t == "mirror":
        return np.where(above, _p(m, "ks"), 0.0)
    out = np.full(len(wo), _p(m, "kd"))
    if t in LOBED and _p(m, "ks") > 0:
        n = _p(m, "n")
        x, w = np.polynomial.legendre.leggauss(nodes // 8)
        edges = np.linspace(0, 1, 9)
        tt = ((edges[:-1, None] + edges[1:, None]) / 2 + (x[None] * (edges[1] - edges[0]) / 2)).ravel()
        ww = np.tile(w * (edges[1] - edges[0]) / 2, 8)
        c = tt ** (1.0 / (n + 1.0))
        s = np.sqrt(np.maximum(1 - c * c, 0.0))
        if t == "blinn_phong":
            k = 256
            phi = (np.arange(k) + 0.5) / k * 2 * np.pi
            lobe_alb = np.empty(len(wo))
            for i, o in enumerate(wo):
                h = np.stack([s[:, None] * np.cos(phi), s[:, None] * np.sin(phi),
                              np.broadcast_to(c[:, None], (len(c), k))], axis=-1)
                oh = h @ o
                wiz = 2 * oh * h[..., 2] - o[2]
                g = np.where(oh > 0, 4 * oh * np.maximum(wiz, 0.0), 0.0).mean(axis=1) * 2 * np.pi
                lobe_alb[i] = blinn_norm(n) / (n + 1) * np.sum(ww * g)
        else:
            az = lobe_axis(m, wo)[:, 2]
            g = _phi_integral(c[None, :] * az[:, None], s[None, :] * np.sqrt(np.maximum(1 - az ** 2, 0))[:, None])
            lobe_alb = (n + 2) / (n + 1) / (2 * np.pi) * (g @ ww)
        out = out + _p(m, "ks") * lobe_alb
    return np.where(above, out, 0.0)


def albedo_normal_incidence(m: Material) -> float:
    """``ρ(N)`` in closed form: ``kd + ks`` for every lobed type (the normalisations are chosen so),
    ``kd`` for Lambert, ``ks`` for the mirror."""
    t = m["type"]
    if t == "mirror":
        return _p(m, "ks")
    return _p(m, "kd") + (_p(m, "ks") if t in LOBED else 0.0)


def reflected_radiance_sky(m: Material, wo: np.ndarray, sky: float = 1.0) -> np.ndarray:
    """The rendering equation under a uniform sky ``L_i = sky`` (no emission, nothing occludes):
    ``L_o(ωo) = ∫_H f L_i cos θi dωi = sky · ρ(ωo)``."""
    return sky * albedo(m, wo)


def mass_below_horizon(m: Material, wo: np.ndarray, nodes: int = 4096) -> float:
    """The probability that :func:`sample` returns ``ωi`` below the horizon for one ``ωo`` ``(3,)``.

    Only lobes about an axis off the normal reach below. Blinn–Phong's ``ωi`` density is singular at
    ``ωi = −ωo`` (where ``ωo·H → 0``), so cell quadrature fails there; over H it is smooth: with
    ``t = cos^{n+1} θH`` uniform, ``ωi.z < 0 ⟺ cos φ < cos θo (1 − 2c²) / (2 s c sin θo)`` (c, s: cos and
    sin θH), whose share of φ is closed form; t is integrated by the midpoint rule. Phong/retro: the
    lobe about the axis ``a`` below the plane, with the same φ share and ``a_z`` in place of θo.
    """
    o = _rows(wo)[0]
    ps = _spec_prob(m)
    if ps == 0:
        return 0.0
    n = _p(m, "n")
    t = (np.arange(nodes) + 0.5) / nodes
    c = t ** (1.0 / (n + 1.0))
    s = np.sqrt(np.maximum(1 - c * c, 0.0))
    if m["type"] == "blinn_phong":
        ct, st = o[2], np.sqrt(max(1 - o[2] ** 2, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            x = ct * (1 - 2 * c * c) / (2 * s * c * st)
        x = np.where(np.isfinite(x), x, np.where(1 - 2 * c * c >= 0, np.inf, -np.inf))
    else:
        az = float(lobe_axis(m, o[None])[0, 2])
        # direction z = c a_z + s cos φ √(1 − a_z²) < 0  ⟺  cos φ < −c a_z / (s √(1 − a_z²))
        with np.errstate(divide="ignore", invalid="ignore"):
            x = -c * az / (s * np.sqrt(max(1 - az * az, 0.0)))
        x = np.where(np.isfinite(x), x, -np.inf)
    share = np.where(x >= 1, 1.0, np.where(x <= -1, 0.0, 1 - np.arccos(np.clip(x, -1, 1)) / np.pi))
    return float(ps * share.mean())


def sampler_cells(m: Material, wo: np.ndarray, n_mu: int = 32, n_phi: int = 64,
                  nodes: int = 8) -> tuple[np.ndarray, np.ndarray | None]:
    """The probability of each (μ, φ) cell under :func:`pdf` for one ``ωo`` ``(3,)``, and the cells to
    compare as one bin: ``((n_mu, n_phi) float64, mask or None)``. For Blinn–Phong the lower hemisphere
    is one bin holding :func:`mass_below_horizon` (spread evenly for the picture)."""
    from viewer.stats import integrate_pdf_grid

    o = _rows(wo)[0]
    cells = integrate_pdf_grid(lambda d: pdf(m, o, d), n_mu, n_phi, nodes)
    if m["type"] != "blinn_phong":
        return cells, None
    pool = np.zeros((n_mu, n_phi), dtype=bool)
    pool[: n_mu // 2] = True
    cells[pool] = mass_below_horizon(m, o) / pool.sum()
    return cells, pool


# --- the shaders' random streams ---------------------------------------------------------------

def seed_state(pixel: tuple[int, int], seed: int) -> np.ndarray:
    """``shaders/brdf/random.glsl``'s ``seed_state``: the stream of pixel (x, y) (GL's y up) under ``seed``."""
    with np.errstate(over="ignore"):
        return pcg(np.uint32(pixel[0]) + pcg(np.uint32(pixel[1]) + pcg(np.uint32(seed))))


def stream_uniforms(state: np.ndarray, n: int) -> np.ndarray:
    """The next ``n`` numbers of ``rand(s)``: ``s = pcg(s)``, ``(s >> 8) / 2²⁴`` in [0, 1): ``(n,)`` float64."""
    out = np.empty(n)
    s = np.uint32(state)
    for k in range(n):
        s = pcg(s)
        out[k] = float(s >> np.uint32(8)) / 16777216.0
    return out
