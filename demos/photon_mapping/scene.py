"""The photon-mapping demo's scene, in numpy float64: a Cornell-like box, two spheres, one area light.

The same scene is written in GLSL in ``shaders/photon_mapping/scene.glsl``; both follow this file,
line for line, so that a photon traced here with the same seed lands where the GPU's lands.

- The box is ``[-1, 1]³`` with five one-sided walls (their normals point inwards; the front ``z = +1``
  is open, so photons leave through it and an orbiting camera sees in through the walls' backs).
  Walls: floor (y = −1), ceiling (y = +1), back (z = −1), left (x = −1, red), right (x = +1, green).
- The light is the square ``|x − cx| ≤ h, |z − cz| ≤ h`` of the ceiling: a Lambertian emitter of
  radiance ``L_e`` facing down, so its power is ``Φ = π L_e A`` with ``A = (2h)²``; it reflects nothing.
- Sphere 0 is specular (glass of index 1.5 with Schlick's Fresnel, or a mirror): the caustic.
- Sphere 1 is a white Lambert ball on the floor.

Random numbers are the PCG hash (O'Neill; Jarzynski & Olano 2020) on uint32, identical in GLSL and
numpy: photon ``i`` under seed ``s`` starts from ``pcg(i + pcg(s))`` and each draw is
``s ← pcg(s)``, ``u = (s >> 8) / 2²⁴`` (24 bits, exact in float32 and float64).
"""

from __future__ import annotations

import numpy as np

from viewer.random import pcg

BACKGROUND = (0.06, 0.065, 0.08)
CAMERA_DEFAULTS = {"yaw": 0.0, "pitch": 0.0, "distance": 3.9, "target": (0.0, 0.0, 0.0), "fov": 38.0}

WHITE = (0.73, 0.73, 0.73)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
#: the walls: (axis, plane coordinate, inward normal sign, albedo, name); ids 0..4
WALLS = ((1, -1.0, 1.0, WHITE, "floor"), (1, 1.0, -1.0, WHITE, "ceiling"), (2, -1.0, 1.0, WHITE, "back"),
         (0, -1.0, 1.0, RED, "left"), (0, 1.0, -1.0, GREEN, "right"))
LIGHT_CENTRE = (0.0, -0.15)  # (x, z) on the ceiling
LIGHT_HALF = 0.25  # half the side of the square light (m)
SPHERES = (((0.38, -0.32, 0.22), 0.3), ((-0.45, -0.65, -0.35), 0.35))  # (centre, radius); 0 specular, 1 diffuse
SPHERE_ALBEDO = WHITE
IOR = 1.5
EPS = 1e-4  # origins of new rays are pushed this far off the surface
ID_SPECULAR, ID_DIFFUSE, ID_LIGHT, ID_NONE = 5, 6, 7, -1
NAMES = ("floor", "ceiling", "back wall", "left wall", "right wall", "specular sphere", "white sphere", "light")
LIGHT_AREA = (2 * LIGHT_HALF) ** 2

_U32 = np.uint32


def light_radiance(power: float) -> float:
    """``L_e = Φ / (π A)`` of the Lambertian square light of power ``Φ`` (W)."""
    return float(power) / (np.pi * LIGHT_AREA)


# --- random numbers -----------------------------------------------------------------------------

def photon_states(count: int, seed: int) -> np.ndarray:
    """The first state of photons ``0 .. count−1`` under ``seed``: ``pcg(i + pcg(seed))``, ``(count,)`` uint32."""
    with np.errstate(over="ignore"):
        return pcg(np.arange(count, dtype=_U32) + pcg(np.array([seed], dtype=_U32))[0])


# --- geometry -----------------------------------------------------------------------------------

def onb(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tangents ``t, b`` completing unit normals ``n (m, 3)`` to a right-handed basis (Duff et al. 2017)."""
    sign = np.where(n[:, 2] >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + n[:, 2])
    b = n[:, 0] * n[:, 1] * a
    t = np.stack([1.0 + sign * n[:, 0] * n[:, 0] * a, sign * b, -sign * n[:, 0]], axis=1)
    bt = np.stack([b, sign + n[:, 1] * n[:, 1] * a, -n[:, 1]], axis=1)
    return t, bt


def cosine_direction(n: np.ndarray, u1: np.ndarray, u2: np.ndarray) -> np.ndarray:
    """Cosine-weighted directions about unit normals ``n (m, 3)``: ``r = √u1, φ = 2π u2``,
    ``d = r cos φ t + r sin φ b + √(1 − u1) n`` (pdf ``cos θ / π``)."""
    t, b = onb(n)
    r, phi = np.sqrt(u1), 2.0 * np.pi * u2
    z = np.sqrt(np.maximum(1.0 - u1, 0.0))
    return (r * np.cos(phi))[:, None] * t + (r * np.sin(phi))[:, None] * b + z[:, None] * n


def intersect(o: np.ndarray, d: np.ndarray, light_centre: tuple[float, float] = LIGHT_CENTRE,
              spheres: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The nearest hit of rays ``o + t d`` (``(m, 3)`` float64) with the scene.

    Returns ``t (m,)`` (``inf`` on a miss), the surface id ``(m,)`` int64 (0–4 walls, 5 specular
    sphere, 6 white sphere, 7 light, −1 none) and the unit normal ``(m, 3)`` on the side the ray
    came from for walls (inward) and the outward normal for spheres. Walls are one-sided: a ray
    meets a wall only travelling against its inward normal.
    """
    m = len(o)
    best = np.full(m, np.inf)
    ids = np.full(m, ID_NONE, dtype=np.int64)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k, (axis, c, s, _, _) in enumerate(WALLS):
            t = (c - o[:, axis]) / d[:, axis]
            p = o + t[:, None] * d
            others = [a for a in range(3) if a != axis]
            inside = (np.abs(p[:, others[0]]) <= 1.0) & (np.abs(p[:, others[1]]) <= 1.0)
            ok = (d[:, axis] * s < 0.0) & (t > 0.0) & inside & (t < best)
            best = np.where(ok, t, best)
            ids = np.where(ok, k, ids)
        for k, (centre, radius) in enumerate(SPHERES if spheres else ()):
            oc = o - np.asarray(centre)
            b = np.sum(oc * d, axis=1)
            c = np.sum(oc * oc, axis=1) - radius * radius
            disc = b * b - c
            sq = np.sqrt(np.maximum(disc, 0.0))
            t0, t1 = -b - sq, -b + sq
            t = np.where(t0 > EPS, t0, t1)
            ok = (disc > 0.0) & (t > EPS) & (t < best)
            best = np.where(ok, t, best)
            ids = np.where(ok, ID_SPECULAR + k, ids)
    p = o + np.where(np.isfinite(best), best, 0.0)[:, None] * d
    normal = np.zeros((m, 3))
    for k, (axis, _, s, _, _) in enumerate(WALLS):
        normal[ids == k, axis] = s
    for k, (centre, radius) in enumerate(SPHERES):
        sel = ids == ID_SPECULAR + k
        normal[sel] = (p[sel] - np.asarray(centre)) / radius
    lx, lz = light_centre
    on_light = (ids == 1) & (np.abs(p[:, 0] - lx) <= LIGHT_HALF) & (np.abs(p[:, 2] - lz) <= LIGHT_HALF)
    ids = np.where(on_light, ID_LIGHT, ids)
    normal[on_light] = (0.0, -1.0, 0.0)
    return best, ids, normal


def albedo(ids: np.ndarray) -> np.ndarray:
    """The Lambert albedo ρ (RGB) of surfaces ``ids`` ``(m,)``: ``(m, 3)`` float64 (0 for the light,
    the specular sphere and misses)."""
    table = np.zeros((9, 3))
    for k, wall in enumerate(WALLS):
        table[k] = wall[3]
    table[ID_DIFFUSE] = SPHERE_ALBEDO
    return table[np.where(ids < 0, 8, ids)]


def specular_bounce(d: np.ndarray, n: np.ndarray, u: np.ndarray, glass: bool) -> np.ndarray:
    """The new direction at the specular sphere (outward normals ``n``, unit ``d``, one uniform ``u`` each).

    Mirror: ``r = d − 2 (d·n) n``. Glass (index 1.5): with ``n_f`` facing the ray and ``η`` the ratio of
    indices, ``k = 1 − η² (1 − cos²θ_i)``; ``k < 0`` is total internal reflection, else Schlick's
    ``F = F0 + (1 − F0)(1 − c)⁵`` (``c`` the cosine on the air side) picks reflection when ``u < F``,
    else the refracted ``η d + (η cos θ_i − √k) n_f``.
    """
    cos_dn = np.sum(d * n, axis=1)
    refl = d - 2.0 * cos_dn[:, None] * n
    if not glass:
        return refl
    entering = cos_dn < 0.0
    nf = np.where(entering[:, None], n, -n)
    eta = np.where(entering, 1.0 / IOR, IOR)
    cosi = -np.sum(d * nf, axis=1)
    k = 1.0 - eta * eta * (1.0 - cosi * cosi)
    cost = np.sqrt(np.maximum(k, 0.0))
    c = np.where(entering, cosi, cost)
    f0 = ((IOR - 1.0) / (IOR + 1.0)) ** 2
    fresnel = f0 + (1.0 - f0) * (1.0 - c) ** 5
    refr = eta[:, None] * d + (eta * cosi - cost)[:, None] * nf
    take_refl = (k < 0.0) | (u < fresnel)
    out = np.where(take_refl[:, None], refl, refr)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def fresnel_weights(d: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For camera rays at the glass sphere: ``(F, reflected dir, refracted dir)`` with the same
    formulas as :func:`specular_bounce` (``F = 1`` under total internal reflection)."""
    cos_dn = np.sum(d * n, axis=1)
    refl = d - 2.0 * cos_dn[:, None] * n
    entering = cos_dn < 0.0
    nf = np.where(entering[:, None], n, -n)
    eta = np.where(entering, 1.0 / IOR, IOR)
    cosi = -np.sum(d * nf, axis=1)
    k = 1.0 - eta * eta * (1.0 - cosi * cosi)
    cost = np.sqrt(np.maximum(k, 0.0))
    c = np.where(entering, cosi, cost)
    f0 = ((IOR - 1.0) / (IOR + 1.0)) ** 2
    fresnel = np.where(k < 0.0, 1.0, f0 + (1.0 - f0) * (1.0 - c) ** 5)
    refr = eta[:, None] * d + (eta * cosi - cost)[:, None] * nf
    refr = refr / np.maximum(np.linalg.norm(refr, axis=1, keepdims=True), 1e-300)
    return fresnel, refl, refr
