"""The photon-map picture on the CPU: camera rays, direct light by shadow rays, and the two maps.

For each pixel the camera ray is followed through the specular sphere (both the reflected and the
refracted ray, weighted by Fresnel's ``F`` and ``1 − F``, up to ``SPECULAR_DEPTH`` vertices) to the
diffuse points ``x`` it sees; at each of them

    L(x) = L_direct(x) + L_caustic(x) + L_global(x)

- ``L_direct``: the light sampled by shadow rays (``S`` stratified points ``y`` of the square,
  ``(ρ/π) Σ L_e cos θ_x cos θ_y / |x − y|² · A / S``, the specular sphere casting a shadow: light
  through glass is the caustic map's job);
- ``L_caustic``, ``L_global``: the radiance estimate (:func:`reference.radiance_estimate`) over the
  nearest photons of the caustic map (L S+ D) and of the global map (diffuse hits after ≥ 1 diffuse
  bounce), so that every light path is counted once. No final gathering: the global map is read
  directly at the visible point (its blotches are the point of the lecture's picture).

``mode="all"`` instead estimates everything, direct light included, from every stored photon (the
lecture's estimate as it stands). The light seen directly (or through the sphere) adds ``L_e``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.photon_mapping import reference as ref
from demos.photon_mapping import scene
from viewer.rays import generate_rays

SPECULAR_DEPTH = 4
MODES = ("full", "all", "global", "caustic")
MAP_KINDS = {"global": (ref.GLOBAL,), "caustic": (ref.CAUSTIC,), "all": (ref.DIRECT, ref.CAUSTIC, ref.GLOBAL)}


@dataclass
class Visible:
    """The diffuse points the camera sees: ``pixel (m,)`` int64 (row-major, top row first),
    ``weight (m,)`` float64 (Fresnel products), ``point, normal, rho (m, 3)``; ``emitted (h·w,)``
    float64: L_e reaching each pixel directly or through the sphere."""

    pixel: np.ndarray
    weight: np.ndarray
    point: np.ndarray
    normal: np.ndarray
    rho: np.ndarray
    emitted: np.ndarray


def visible_points(view: np.ndarray, projection: np.ndarray, size: tuple[int, int], le: float,
                   glass: bool = True, spheres: bool = True) -> Visible:
    """Follow the primary ray of every pixel centre through specular bounces (module docstring)."""
    w, h = size
    eye, d = generate_rays(view, projection, size)
    d = d.reshape(-1, 3)
    o = np.tile(eye, (len(d), 1))
    pix = np.arange(len(d))
    wgt = np.ones(len(d))
    emitted = np.zeros(w * h)
    out = []
    for _ in range(SPECULAR_DEPTH):
        if not len(o):
            break
        t, ids, n = scene.intersect(o, d, spheres=spheres)
        hit = np.isfinite(t)
        o, d, pix, wgt, t, ids, n = (x[hit] for x in (o, d, pix, wgt, t, ids, n))
        p = o + t[:, None] * d
        light = ids == scene.ID_LIGHT
        np.add.at(emitted, pix[light], wgt[light] * le)
        diffuse = (ids != scene.ID_SPECULAR) & ~light
        out.append((pix[diffuse], wgt[diffuse], p[diffuse], n[diffuse], scene.albedo(ids[diffuse])))
        sp = ids == scene.ID_SPECULAR
        ps, ns, ds, pxs, ws = p[sp], n[sp], d[sp], pix[sp], wgt[sp]
        if glass:
            f, refl, refr = scene.fresnel_weights(ds, ns)
            trans = f < 1.0
            o = np.concatenate([ps + scene.EPS * np.sign(np.sum(refl * ns, 1))[:, None] * ns,
                                (ps + scene.EPS * np.sign(np.sum(refr * ns, 1))[:, None] * ns)[trans]])
            d = np.concatenate([refl, refr[trans]])
            pix = np.concatenate([pxs, pxs[trans]])
            wgt = np.concatenate([ws * f, (ws * (1.0 - f))[trans]])
        else:
            o, d = ps + scene.EPS * ns, scene.specular_bounce(ds, ns, np.zeros(len(ds)), False)
            pix, wgt = pxs, ws
    cat = [np.concatenate([part[i] for part in out]) if out else np.zeros((0, 3)) for i in range(5)]
    return Visible(cat[0].astype(np.int64), cat[1], cat[2].reshape(-1, 3), cat[3].reshape(-1, 3),
                   cat[4].reshape(-1, 3), emitted)


def direct_light(points: np.ndarray, normals: np.ndarray, rho: np.ndarray, le: float, samples: int = 16,
                 seed: int = 0, spheres: bool = True) -> np.ndarray:
    """``L_direct`` at ``points (m, 3)`` by ``samples`` stratified shadow rays to the square light,
    ``(m, 3)`` float64: ``(ρ/π) (A/S) Σ_j L_e cos θ_x cos θ_y / r² · V`` (V: not blocked by a sphere)."""
    m = len(points)
    side = max(round(float(np.sqrt(samples))), 1)
    rng = np.random.default_rng(seed)
    total = np.zeros(m)
    lx, lz = scene.LIGHT_CENTRE
    for j in range(side * side):
        a, b = divmod(j, side)
        u = (a + rng.random(m)) / side
        v = (b + rng.random(m)) / side
        y = np.stack([lx + (2 * u - 1) * scene.LIGHT_HALF, np.ones(m), lz + (2 * v - 1) * scene.LIGHT_HALF], 1)
        to = y - points
        r2 = np.sum(to * to, axis=1)
        r = np.sqrt(r2)
        wi = to / r[:, None]
        cos_x = np.maximum(np.sum(wi * normals, axis=1), 0.0)
        cos_y = np.maximum(wi[:, 1], 0.0)  # the light faces down: cos θ_y = −(−ŷ)·ω_i
        vis = np.ones(m, dtype=bool)
        if spheres:
            o = points + scene.EPS * normals
            t, ids, _ = scene.intersect(o, wi)
            vis = ~((ids == scene.ID_SPECULAR) | (ids == scene.ID_DIFFUSE)) | (t > r)
        total += np.where(vis, le * cos_x * cos_y / np.maximum(r2, 1e-12), 0.0)
    return rho / np.pi * (total * scene.LIGHT_AREA / (side * side))[:, None]


@dataclass
class EstimateImage:
    """``radiance (h, w, 3)`` float32 linear, top row first; ``radius (h, w)`` float32 (the search radius
    of the map shown, 0 where no diffuse point is seen); ``maps``: photons per map."""

    radiance: np.ndarray
    radius: np.ndarray
    maps: dict[str, int]


Maps = dict[str, tuple[ref.KdTree, np.ndarray]]


def build_maps(records: np.ndarray) -> Maps:
    """The k-d trees of the ``global``, ``caustic`` and ``all`` maps of ``records``, each with its
    photons' RGB powers ``(m, 3)`` (a map without photons has ``None`` for its tree)."""
    out = {}
    for name, kinds in MAP_KINDS.items():
        pos, pw, _ = ref.photon_map(records, kinds)
        out[name] = (ref.build_kdtree(pos) if len(pos) else None, pw)
    return out


def estimate_image(maps: Maps, view: np.ndarray, projection: np.ndarray, size: tuple[int, int],
                   power: float, n: int, n_caustic: int, mode: str = "full", glass: bool = True,
                   spheres: bool = True) -> EstimateImage:
    """The photon-map picture of ``size`` (module docstring) from the maps of :func:`build_maps`."""
    w, h = size
    le = scene.light_radiance(power)
    vis = visible_points(view, projection, size, le, glass, spheres)
    img = np.zeros((w * h, 3))
    img += vis.emitted[:, None]
    radius = np.zeros(w * h)
    contrib = np.zeros((len(vis.pixel), 3))
    parts = {"full": ("caustic", "global"), "all": ("all",), "global": ("global",), "caustic": ("caustic",)}[mode]
    if mode == "full" and len(vis.pixel):
        contrib += direct_light(vis.point, vis.normal, vis.rho, le, spheres=spheres)
    counts = {}
    for name in parts:
        tree, pw = maps[name]
        counts[name] = len(pw)
        if tree is None or not len(vis.pixel):
            continue
        est, r = ref.radiance_estimate(tree, pw, vis.point, vis.rho, n_caustic if name == "caustic" else n)
        contrib += est
        if name == parts[-1]:
            first = np.unique(vis.pixel, return_index=True)[1]  # the directly seen point of each pixel
            radius[vis.pixel[first]] = r[first]
    np.add.at(img, vis.pixel, contrib * vis.weight[:, None])
    return EstimateImage(img.reshape(h, w, 3).astype(np.float32), radius.reshape(h, w).astype(np.float32), counts)


# --- how the views show it (display.frag), for the checks and the inspector ---------------------------

def srgb(c: np.ndarray) -> np.ndarray:
    """``display.frag``'s encoding of radiance × exposure (clamped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c > 0.0031308, 1.055 * c ** (1 / 2.4) - 0.055, 12.92 * c)


def radius_range(radius: np.ndarray) -> float:
    """The top of the radius view's colour bar: the 98th percentile of the radii shown, rounded up to
    1, 2 or 5 × 10^k metres (so the bar's ticks stay round)."""
    r = radius[radius > 0]
    top = float(np.percentile(r, 98)) if r.size else 0.1
    mag = 10.0 ** np.floor(np.log10(max(top, 1e-6)))
    return float(min(s * mag for s in (1.0, 2.0, 5.0, 10.0) if s * mag >= top))


def ramp_colour(f: np.ndarray, ramp: np.ndarray) -> np.ndarray:
    """``ramp`` ``(k, 3)`` as a LINEAR-filtered, clamped texture read at ``f`` in [0, 1]: ``(..., 3)``."""
    s = np.clip(np.asarray(f, dtype=np.float64) * len(ramp) - 0.5, 0, len(ramp) - 1)
    i = np.floor(s).astype(int)
    j = np.minimum(i + 1, len(ramp) - 1)
    a = (s - i)[..., None]
    ramp = np.asarray(ramp, dtype=np.float64)
    return (1 - a) * ramp[i] + a * ramp[j]
