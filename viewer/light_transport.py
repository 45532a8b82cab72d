"""Light transport scenes and the numpy tools of the Monte Carlo light-transport demos (lecture section
6: the rendering equation, path tracing, bidirectional path tracing), in plain numpy (no GL).

The scenes are triangle soups in the layout ``shaders/path_tracing/scene.glsl`` reads (the Cornell box's
published geometry, pbrt's furnace), and :class:`SceneTracer` is their vectorised ray caster and the
three materials of ``shaders/path_tracing/material.glsl``, so that a GLSL estimator that includes those
files has a CPU twin:

- ``LAMBERT``  ``f = ρ/π``, sampled by ``cos θ/π``;
- ``MIRROR``   ``f = k_s δ(ωi − R(ωo)) / cos θi`` (no density: sampled exactly, weight ``k_s``);
- ``GLOSSY``   ``f = (1 − k_s) ρ/π + k_s (n + 2)/(2π) max(0, R(ωo)·ωi)^n`` (normalised Phong), the lobe
  ``(n + 1)/(2π) (R·ωi)^n`` drawn with probability ``P = k_s / (k_s + (1 − k_s) ρ̄)``, else ``cos θ/π``.

A scene is a dict: ``corners (m, 3, 3)`` float64, ``material (m,)`` int64 (a row of the table ``kind,
albedo (k, 3), ks, gloss, emission (k, 3)``), ``emitters (e,)`` (triangles with emission, emitting on
their normal's side ``(p1 − p0) × (p2 − p0)``), their ``areas (e,)`` and ``groups (g, 2)`` (``(first,
count)`` ranges of objects, whose bounding boxes the GPU tests first).

Scenes (``build_room``, ``cornell_room``): ``cornell``, the published Cornell box (corners in mm from the
Cornell Program of Computer Graphics' data page, scaled to metres; Bitterli's reflectances and ``L_e = (17,
12, 4)``); ``indirect``, the same room with its light turned to face the ceiling ``light_drop`` m under it,
so everything but a patch of ceiling is lit only indirectly; ``caustic``, the published light
``light_drop`` m under the ceiling facing down into a mirror tray ``TRAY_GAP`` under it, which throws its
light onto the ceiling (a caustic, ``L S D``) that lights the rest of the room (``L S D D E``);
``furnace``, an inward icosphere of albedo 0.5 emitting 0.5 (radiance exactly ``L = L_e/(1 − a) = 1``,
pbrt-v4's furnace test). The demos' options are data: the floor's and the tall block's material rows and
the light's size ``s`` (``L_e/s²``, the same power), so the path tracer's scenes are these rooms too.

The CPU references share the camera (:func:`camera_of`, the published Cornell camera as an orbit
camera; :func:`camera_rays`, one ray through a random point of each pixel).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from viewer.camera import OrbitCamera

LAMBERT, MIRROR, GLOSSY = 0, 1, 2
KINDS = {"lambert": LAMBERT, "mirror": MIRROR, "glossy": GLOSSY}
Row = tuple[int, tuple[float, float, float], float, float, tuple[float, float, float]]  # kind, albedo, ks, gloss, L_e
MM = 0.001
LIGHT_LE = (17.0, 12.0, 4.0)
WHITE, RED, GREEN = (0.725, 0.71, 0.68), (0.63, 0.065, 0.05), (0.14, 0.45, 0.091)
LIGHT_ALBEDO = (0.78, 0.78, 0.78)
FURNACE_ALBEDO = FURNACE_EMISSION = 0.5
FURNACE_CENTRE, FURNACE_RADIUS = (0.278, 0.2744, 0.2796), 2.0
LIGHT_GAP = 0.5  # mm: the light hangs this far under the ceiling (the data puts it in the ceiling's plane)
# The published camera, at (278, 273, −800) mm looking along +z, as an orbit camera: eye = target +
# d (cos φ sin θ, sin φ, cos φ cos θ) with θ = 180°; 35 mm lens on a 25 mm film: fov 2 atan(12.5/35) = 39.31°.
CORNELL_EYE = np.array([278.0, 273.0, -800.0]) * MM
CORNELL_FOV = float(np.degrees(2 * np.arctan(12.5 / 35.0)))
CAMERA_DEFAULTS: dict[str, Any] = {"yaw": 180.0, "pitch": 0.0, "distance": float(0.8 + 0.2796),
                                   "target": (0.278, 0.273, 0.2796), "fov": CORNELL_FOV, "near": 0.01, "far": 20.0}
TRAY_GAP, TRAY_HALF, TRAY_KS = 0.04, (0.2, 0.18), 0.9  # the caustic scene's mirror tray (m) and its k_s
MAX_MATERIALS, MAX_EMITTERS, MAX_GROUPS = 8, 128, 32  # scene.glsl's uniform arrays

_WALLS = {  # quads (mm) of the published data: floor, ceiling, back, green (left) and red (right) wall
    "floor": [(552.8, 0, 0), (0, 0, 0), (0, 0, 559.2), (549.6, 0, 559.2)],
    "ceiling": [(556.0, 548.8, 0), (556.0, 548.8, 559.2), (0, 548.8, 559.2), (0, 548.8, 0)],
    "back": [(549.6, 0, 559.2), (0, 0, 559.2), (0, 548.8, 559.2), (556.0, 548.8, 559.2)],
    "green": [(0, 0, 559.2), (0, 0, 0), (0, 548.8, 0), (0, 548.8, 559.2)],
    "red": [(552.8, 0, 0), (549.6, 0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0)],
}
_SHORT = [[(130, 165, 65), (82, 165, 225), (240, 165, 272), (290, 165, 114)],
          [(290, 0, 114), (290, 165, 114), (240, 165, 272), (240, 0, 272)],
          [(130, 0, 65), (130, 165, 65), (290, 165, 114), (290, 0, 114)],
          [(82, 0, 225), (82, 165, 225), (130, 165, 65), (130, 0, 65)],
          [(240, 0, 272), (240, 165, 272), (82, 165, 225), (82, 0, 225)]]
_TALL = [[(423, 330, 247), (265, 330, 296), (314, 330, 456), (472, 330, 406)],
         [(423, 0, 247), (423, 330, 247), (472, 330, 406), (472, 0, 406)],
         [(472, 0, 406), (472, 330, 406), (314, 330, 456), (314, 0, 456)],
         [(314, 0, 456), (314, 330, 456), (265, 330, 296), (265, 0, 296)],
         [(265, 0, 296), (265, 330, 296), (423, 330, 247), (423, 0, 247)]]
_LIGHT_CENTRE = np.array([278.0, 548.8 - LIGHT_GAP, 279.5])
_LIGHT_HALF = np.array([65.0, 0.0, 52.5])


def _quad(corners: Any, towards: np.ndarray) -> np.ndarray:
    """Two triangles ``(2, 3, 3)`` of a planar quad, wound so that their normal faces ``towards``."""
    q = np.asarray(corners, dtype=np.float64)
    tris = np.stack([q[[0, 1, 2]], q[[0, 2, 3]]])
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    flip = np.sum(n * (towards - tris[:, 0]), axis=1) < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return tris


def _finish(corners: np.ndarray, material: np.ndarray, rows: list[tuple], groups: list[tuple[int, int]]
            ) -> dict[str, np.ndarray]:
    kind, albedo, ks, gloss, emission = zip(*rows, strict=True)
    table = {"kind": np.array(kind, dtype=np.int64), "albedo": np.array(albedo, dtype=np.float64),
             "ks": np.array(ks, dtype=np.float64), "gloss": np.array(gloss, dtype=np.float64),
             "emission": np.array(emission, dtype=np.float64)}
    emitters = np.flatnonzero(table["emission"][material].max(axis=1) > 0)
    c = corners[emitters]
    areas = 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)
    return {"corners": corners, "material": material, **table, "emitters": emitters, "areas": areas,
            "groups": np.array(groups, dtype=np.int64).reshape(-1, 2)}


def cornell_room(light: str = "ceiling", light_drop: float = 0.08, floor: str | Row = "lambert", ks: float = 0.8,
                 gloss: float = 60.0, *, tall_block: Row | None = None, light_size: float = 1.0
                 ) -> dict[str, np.ndarray]:
    """The Cornell box; ``light = "ceiling"``: the published light facing down just under the ceiling;
    ``"up"``: the same light ``light_drop`` m under the ceiling, facing it (indirect light only below);
    ``"tray"``: the light ``light_drop`` m under the ceiling facing down, a mirror tray (``TRAY_HALF``,
    ``k_s = TRAY_KS``) ``TRAY_GAP`` under it: the room is lit through the mirror and the ceiling.

    ``floor``: ``lambert`` or ``glossy`` (``ks``, Phong exponent ``gloss``), or the floor's material row
    (:data:`Row`); ``tall_block``: its material row (``None``: white, like the short block);
    ``light_size``: the light's side lengths times ``s`` about its centre, ``L_e = (17, 12, 4)/s²`` (the
    same power). Material rows: 0 white, 1 red, 2 green, 3 light, 4 floor, then the tall block's, the tray's."""
    inside = np.array([278.0, 274.4, 279.6])
    if isinstance(floor, str):
        floor = (GLOSSY, WHITE, ks, gloss, (0, 0, 0)) if floor == "glossy" else (LAMBERT, WHITE, 0.0, 1.0, (0, 0, 0))
    le = tuple(float(x) / light_size ** 2 for x in LIGHT_LE)
    rows = [(LAMBERT, WHITE, 0.0, 1.0, (0, 0, 0)), (LAMBERT, RED, 0.0, 1.0, (0, 0, 0)),
            (LAMBERT, GREEN, 0.0, 1.0, (0, 0, 0)), (LAMBERT, LIGHT_ALBEDO, 0.0, 1.0, le), floor]
    if tall_block is not None:
        rows.append(tall_block)
    if light == "tray":
        rows.append((MIRROR, WHITE, TRAY_KS, 1.0, (0, 0, 0)))
    tris, mats = [], []

    def add(quad: Any, towards: np.ndarray, m: int) -> None:
        tris.append(_quad(quad, towards))
        mats.extend([m, m])

    for name, quad in _WALLS.items():
        add(quad, inside, {"floor": 4, "red": 1, "green": 2}.get(name, 0))
    centre = _LIGHT_CENTRE - (0.0, 0.0 if light == "ceiling" else light_drop / MM - LIGHT_GAP, 0.0)
    signs = np.array([[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]], dtype=np.float64)
    facing = centre + np.array([0.0, 100.0 if light == "up" else -100.0, 0.0])
    add(centre + signs * (_LIGHT_HALF * light_size), facing, 3)
    for blocks, m in ((_SHORT, 0), (_TALL, 0 if tall_block is None else 5)):
        mid = np.mean(np.asarray(blocks, dtype=np.float64).reshape(-1, 3), axis=0)
        for quad in blocks:
            q = np.asarray(quad, dtype=np.float64)
            add(q, 2 * q.mean(axis=0) - mid, m)  # outward: away from the block's centre
    groups = [(0, 12), (12, 10), (22, 10)]
    if light == "tray":
        tray = centre - (0.0, TRAY_GAP / MM, 0.0)
        half = np.array([TRAY_HALF[0], 0.0, TRAY_HALF[1]]) / MM
        add(tray + signs * half, tray + np.array([0.0, 100.0, 0.0]), len(rows) - 1)  # facing the light
        groups.append((32, 2))
    return _finish(np.concatenate(tris) * MM, np.array(mats, dtype=np.int64), rows, groups)


def icosphere(levels: int = 1, radius: float = 1.0) -> np.ndarray:
    """A sphere of ``20 · 4^levels`` triangles ``(m, 3, 3)`` float64 with normals pointing inward."""
    t = (1 + 5 ** 0.5) / 2
    v = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], dtype=np.float64)
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    tris = v[np.array(f)]
    tris /= np.linalg.norm(tris, axis=-1, keepdims=True)
    for _ in range(levels):
        a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
        ab, bc, ca = ((x + y) / np.linalg.norm(x + y, axis=-1, keepdims=True) for x, y in ((a, b), (b, c), (c, a)))
        tris = np.stack([np.stack(s, axis=1) for s in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))],
                        axis=1).reshape(-1, 3, 3)
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    outward = np.sum(n * tris[:, 0], axis=1) > 0
    tris[outward] = tris[outward][:, [0, 2, 1]]
    return tris * radius


def furnace() -> dict[str, np.ndarray]:
    """pbrt's furnace: an inward icosphere (80 triangles, radius 2 m), albedo 0.5, emission 0.5: ``L = 1``."""
    a, e = FURNACE_ALBEDO, FURNACE_EMISSION
    corners = icosphere(1, FURNACE_RADIUS) + np.asarray(FURNACE_CENTRE)
    return _finish(corners, np.zeros(len(corners), dtype=np.int64), [(LAMBERT, (a, a, a), 0.0, 1.0, (e, e, e))],
                   [(4 * k, 4) for k in range(20)])


def build_room(params: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """``params["scene"]``: ``cornell``, ``indirect``, ``caustic`` or ``furnace`` (with ``light_drop``, ``floor``,
    ``ks``, ``gloss`` when given)."""
    if params["scene"] == "furnace":
        return furnace()
    light = {"cornell": "ceiling", "caustic": "tray"}.get(params["scene"], "up")
    return cornell_room(light, float(params.get("light_drop", 0.08)),
                        str(params.get("floor", "lambert")), float(params.get("ks", 0.8)),
                        float(params.get("gloss", 60.0)))


# --- the camera of the CPU references --------------------------------------------------------------

def camera_of(params: Mapping[str, Any]) -> OrbitCamera:
    """``params["camera"]`` (an ``OrbitCamera`` bookmark) or the published Cornell camera."""
    cam = OrbitCamera(**CAMERA_DEFAULTS)
    if params.get("camera"):
        cam.load(params["camera"])
    return cam


def camera_rays(camera: OrbitCamera, size: tuple[int, int], pixel: np.ndarray, jitter: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Rays through ``pixel`` ``(n,)`` int (row-major, top row first) at ``jitter`` ``(n, 2)`` in [0, 1)²:
    ``x_ndc = 2 (i + u)/w − 1``, ``y_ndc = 1 − 2 (j + v)/h``, ``q = (P V)^{-1} (x, y, −1, 1)``; returns
    origins (the eye) and unit directions ``(n, 3)`` float64."""
    w, h = size
    inv = np.linalg.inv(camera.projection(w / h) @ camera.view())
    i, j = pixel % w, pixel // w
    n = len(pixel)
    ndc = np.stack([2 * (i + jitter[:, 0]) / w - 1, 1 - 2 * (j + jitter[:, 1]) / h, -np.ones(n), np.ones(n)], axis=1)
    q = ndc @ inv.T
    eye = camera.eye
    d = q[:, :3] / q[:, 3:] - eye
    return np.broadcast_to(eye, d.shape).copy(), d / np.linalg.norm(d, axis=1, keepdims=True)


# --- the GPU's layout (shaders/path_tracing/scene.glsl) -------------------------------------------

def triangle_texture_data(scene: Mapping[str, np.ndarray]) -> np.ndarray:
    """The triangles as ``(m, 4, 4)`` float32 texel rows: ``p0 (w = material), e1, e2, n (w = area)``."""
    c = np.asarray(scene["corners"], dtype=np.float64)
    e1, e2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]
    cross = np.cross(e1, e2)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    out = np.zeros((len(c), 4, 4), dtype=np.float32)
    out[:, 0, :3], out[:, 0, 3] = c[:, 0], scene["material"]
    out[:, 1, :3], out[:, 2, :3] = e1, e2
    out[:, 3, :3], out[:, 3, 3] = cross / np.maximum(2 * area, 1e-300)[:, None], area
    return out


def scene_uniforms(scene: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """The material table, the objects' boxes and the emitters (ids, area CDF, total area) as uniforms."""
    areas = np.asarray(scene["areas"], dtype=np.float64)
    if len(scene["kind"]) > MAX_MATERIALS or len(areas) > MAX_EMITTERS or len(scene["groups"]) > MAX_GROUPS:
        raise ValueError("scene too large for the shader's uniform arrays")
    cdf = np.cumsum(areas) / areas.sum()
    cdf[-1] = 1.0
    groups = np.asarray(scene["groups"], dtype=np.int64)
    c = np.asarray(scene["corners"], dtype=np.float64)
    lo = np.array([c[f:f + k].reshape(-1, 3).min(axis=0) for f, k in groups]) - 1e-4
    hi = np.array([c[f:f + k].reshape(-1, 3).max(axis=0) for f, k in groups]) + 1e-4
    return {"u_groups": groups.astype(np.int32), "u_group_lo": lo, "u_group_hi": hi, "u_group_count": len(groups),
            "u_kind": np.asarray(scene["kind"], dtype=np.int32), "u_albedo": scene["albedo"], "u_ks": scene["ks"],
            "u_gloss": scene["gloss"], "u_emission": scene["emission"],
            "u_emitters": np.asarray(scene["emitters"], dtype=np.int32), "u_emit_cdf": cdf,
            "u_emitter_count": len(areas), "u_emit_area": float(areas.sum())}


# --- the numpy twin ----------------------------------------------------------------------------------

def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of ``(n, 3)`` arrays: ``(n,)``."""
    return np.einsum("ij,ij->i", a, b)


def about(axis: np.ndarray, c: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Directions at ``cos α = c`` from unit ``axis (k, 3)``, azimuth ``phi`` (Duff et al. 2017's basis)."""
    s = np.where(axis[:, 2] >= 0, 1.0, -1.0)
    a = -1 / (s + axis[:, 2])
    b = axis[:, 0] * axis[:, 1] * a
    t = np.stack([1 + s * axis[:, 0] ** 2 * a, s * b, -s * axis[:, 0]], axis=1)
    bb = np.stack([b, s + axis[:, 1] ** 2 * a, -axis[:, 1]], axis=1)
    sn = np.sqrt(np.clip(1 - c * c, 0, 1))
    return (sn * np.cos(phi))[:, None] * t + (sn * np.sin(phi))[:, None] * bb + c[:, None] * axis


class SceneTracer:
    """One scene prepared for vectorised ray casting, light sampling and the materials' ``f``, pdf and sampling."""

    def __init__(self, scene: Mapping[str, np.ndarray]) -> None:
        self.s = scene
        c = np.asarray(scene["corners"], dtype=np.float64)
        self.p0, self.p1, self.p2 = c[:, 0], c[:, 1], c[:, 2]
        self.e1, self.e2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]
        self.n_raw = np.cross(self.e1, self.e2)
        self.e2xp0, self.p0xe1 = np.cross(self.e2, self.p0), np.cross(self.p0, self.e1)
        self.p0n = np.sum(self.p0 * self.n_raw, axis=1)
        self.normal = self.n_raw / np.linalg.norm(self.n_raw, axis=1, keepdims=True)
        areas = np.asarray(scene["areas"], dtype=np.float64)
        self.area = float(areas.sum())
        self.cdf = np.cumsum(areas) / self.area

    def nearest(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray | float = np.inf
                ) -> tuple[np.ndarray, np.ndarray]:
        """Nearest hit ``(t (n,), triangle (n,))`` of rays ``o + t d``, ``o, d (n, 3)`` (``inf``/``-1`` on a miss).

        The lecture's Möller–Trumbore, ``[t, b1, b2] = [s2·e2, s1·s, s2·d] / (s1·e1)`` with
        ``s = o − p0``, ``s1 = d × e2``, ``s2 = s × e1``, with each triple product expanded so that
        rays × triangles become matrix products (``N = e1 × e2``): ``s1·e1 = −d·N``,
        ``s1·s = e2·(o × d) − d·(e2 × p0)``, ``s2·d = −e1·(o × d) − d·(p0 × e1)``,
        ``s2·e2 = o·N − p0·N``. Tested against :func:`viewer.rays.moller_trumbore`.
        """
        od = np.cross(o, d)
        det = -(d @ self.n_raw.T)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            b1 = (od @ self.e2.T - d @ self.e2xp0.T) * inv
            b2 = (-(od @ self.e1.T) - d @ self.p0xe1.T) * inv
            t = (o @ self.n_raw.T - self.p0n) * inv
            ok = (np.abs(det) > 1e-18) & (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1) & (t > 0) & \
                (t < np.asarray(t_max)[..., None])
        t = np.where(ok, t, np.inf)
        k = np.argmin(t, axis=1) if t.shape[1] else np.zeros(len(t), dtype=np.int64)
        best = t[np.arange(len(t)), k]
        return best, np.where(np.isfinite(best), k, -1)

    def hits(self, o: np.ndarray, d: np.ndarray, alive: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One bounce of the live paths ``alive`` (rows of ``o, d (n, 3)``): the rows whose ray hits, and
        their ``t``, triangle, point ``x = o + t d``, geometric normal and material (misses drop out)."""
        t, tri = self.nearest(o[alive], d[alive])
        hit = tri >= 0
        alive, t, tri = alive[hit], t[hit], tri[hit]
        return alive, t, tri, o[alive] + t[:, None] * d[alive], self.normal[tri], self.s["material"][tri]

    def visible(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``V(a, b)`` ``(n,)`` bool: nothing between the (already offset) points ``a`` and ``b``."""
        d = b - a
        dist = np.linalg.norm(d, axis=1)
        t, _ = self.nearest(a, d / dist[:, None], dist * (1 - 1e-4))
        return ~np.isfinite(t)

    def sample_emitter(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points uniform over the emitters' area (``p_A = 1/A``) from ``u (n, 3)``: ``y, normal, L_e (n, 3)``."""
        k = np.minimum(np.searchsorted(self.cdf, u[:, 0], side="right"), len(self.cdf) - 1)
        tri = self.s["emitters"][k]
        r = np.sqrt(u[:, 1])[:, None]
        y = self.p0[tri] + self.e1[tri] * (r * (1 - u[:, 2:3])) + self.e2[tri] * (r * u[:, 2:3])
        return y, self.normal[tri], self.s["emission"][self.s["material"][tri]]

    def _lobe(self, m: np.ndarray, n: np.ndarray, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        r = 2 * dot(n, wo)[:, None] * n - wo
        return np.maximum(dot(r, wi), 0.0) ** self.s["gloss"][m]

    def lobe_prob(self, m: np.ndarray) -> np.ndarray:
        ks = self.s["ks"][m]
        diffuse = (1 - ks) * self.s["albedo"][m].mean(axis=1)
        return np.where(self.s["kind"][m] == GLOSSY, ks / np.maximum(ks + diffuse, 1e-30), 0.0)

    def brdf(self, m: np.ndarray, n: np.ndarray, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """``f_r (k, 3)`` about the unit normal ``n`` on ``wo``'s side: 0 below the horizon and for the mirror."""
        kind, rho, ks = self.s["kind"][m], self.s["albedo"][m], self.s["ks"][m][:, None]
        lobe = ((self.s["gloss"][m] + 2) / (2 * np.pi) * self._lobe(m, n, wo, wi))[:, None]
        f = np.where((kind == LAMBERT)[:, None], rho / np.pi, (1 - ks) * rho / np.pi + ks * lobe)
        return np.where(((kind != MIRROR) & (dot(n, wi) > 0))[:, None], f, 0.0)

    def brdf_pdf(self, m: np.ndarray, n: np.ndarray, wo: np.ndarray, wi: np.ndarray) -> np.ndarray:
        """The solid-angle density ``(k,)`` of :meth:`brdf_sample`'s ``wi`` (0 for the mirror)."""
        ps = self.lobe_prob(m)
        p = (1 - ps) * np.maximum(dot(n, wi), 0) / np.pi + ps * (self.s["gloss"][m] + 1) / (2 * np.pi) * \
            self._lobe(m, n, wo, wi)
        return np.where(self.s["kind"][m] == MIRROR, 0.0, p)

    def brdf_sample(self, m: np.ndarray, n: np.ndarray, wo: np.ndarray, u: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``wi (k, 3)``, ``pdf (k,)`` and the weight ``f cos θi / pdf (k, 3)`` (mirror: ``R(ωo)``, 0, ``k_s``)."""
        ps = self.lobe_prob(m)
        spec = u[:, 0] < ps
        u1 = np.clip(np.where(spec, u[:, 0] / np.maximum(ps, 1e-30), (u[:, 0] - ps) / np.maximum(1 - ps, 1e-30)), 0, 1)
        r = 2 * dot(n, wo)[:, None] * n - wo
        c = np.where(spec, u1 ** (1 / (self.s["gloss"][m] + 1)), np.sqrt(np.maximum(1 - u1, 0)))
        wi = about(np.where(spec[:, None], r, n), c, 2 * np.pi * u[:, 1])
        mirror = self.s["kind"][m] == MIRROR
        wi = np.where(mirror[:, None], r, wi)
        pdf = self.brdf_pdf(m, n, wo, wi)
        cos = dot(n, wi)
        with np.errstate(divide="ignore", invalid="ignore"):
            weight = np.where(((pdf > 0) & (cos > 0))[:, None], self.brdf(m, n, wo, wi) * cos[:, None] /
                              pdf[:, None], 0.0)
        return wi, pdf, np.where(mirror[:, None], self.s["ks"][m][:, None], weight)
