"""The path tracer's scenes as plain numpy: the Cornell box (the published geometry and camera) and
pbrt's furnace, as triangles with materials and emitters.

**The Cornell box.** Corner coordinates in millimetres from the Cornell Program of Computer Graphics'
"Cornell Box Data" page (floor, ceiling, back, red left and green right wall, short and tall block,
the 130 × 105 mm light just under the ceiling), scaled to metres (``MM``). The camera is the
published one: at (278, 273, −800) mm looking along +z, up +y, focal length 35 mm on a 25 × 25 mm
film, so the field of view is ``2 atan(12.5/35) = 39.31°`` across the shorter side. Reflectances
and the light's radiance are the RGB values of Bitterli's rendering resources (white
0.725/0.71/0.68, red 0.63/0.065/0.05, green 0.14/0.45/0.091, ``L_e = (17, 12, 4)``).

**The furnace.** A closed icosphere (80 triangles, normals inward, radius 2 m about the box's
centre, so that the Cornell camera and any orbit of it up to 0.9 m away are inside it), every
triangle Lambertian with albedo ``a = 0.5`` and emitting ``L_e = 0.5``. Whatever the geometry, the
radiance is the same everywhere, ``L = L_e + a L``, so ``L = L_e / (1 − a) = 1`` exactly (pbrt-v4's
furnace test).

A scene is a dict: ``corners (m, 3, 3)`` float64 (p0, p1, p2 of each triangle, counter-clockwise
seen from the side the normal ``(p1 − p0) × (p2 − p0)`` points to), ``material (m,)`` int64 (a row of
the material table), and the table ``kind (k,)`` int64 (``LAMBERT``, ``MIRROR``, ``GLOSSY``),
``albedo (k, 3)``, ``ks (k,)``, ``gloss (k,)`` (the Phong exponent), ``emission (k, 3)``;
``emitters (e,)`` int64 (triangles with emission, which emit on their normal's side) and their
``areas (e,)``; ``groups (g, 2)`` int64, the ``(first, count)`` triangle ranges of objects (their
bounding boxes let the GPU skip them). Materials (lecture section 6, categories of materials), with ``R(ωo)`` the mirror
direction::

    LAMBERT  f = ρ/π
    MIRROR   f = ks δ(ωi − R(ωo)) / cos θi
    GLOSSY   f = (1 − ks) ρ/π + ks (n + 2)/(2π) max(0, R(ωo)·ωi)^n      (normalised Phong)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from viewer.light_transport import icosphere

LAMBERT, MIRROR, GLOSSY = 0, 1, 2
KINDS = {"lambert": LAMBERT, "mirror": MIRROR, "glossy": GLOSSY}
MM = 0.001  # the published data is in millimetres; the scene is in metres
SCENES = ("cornell", "furnace")
FURNACE_ALBEDO = 0.5
FURNACE_EMISSION = 0.5
LIGHT_LE = (17.0, 12.0, 4.0)
WHITE = (0.725, 0.71, 0.68)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
LIGHT_GAP = 0.5  # mm: the light hangs this far under the ceiling (the data puts it in the ceiling's plane)

# The Cornell camera as an orbit camera: eye = target + d (cos φ sin θ, sin φ, cos φ cos θ) with θ = 180°.
CORNELL_EYE = np.array([278.0, 273.0, -800.0]) * MM
CORNELL_FOV = float(np.degrees(2 * np.arctan(12.5 / 35.0)))
CAMERA_DEFAULTS: dict[str, Any] = {"yaw": 180.0, "pitch": 0.0, "distance": float(0.8 + 0.2796),
                                   "target": (0.278, 0.273, 0.2796), "fov": CORNELL_FOV, "near": 0.01,
                                   "far": 20.0}
FURNACE_CENTRE = (0.278, 0.2744, 0.2796)
FURNACE_RADIUS = 2.0

# Quads (four corners, mm) of the published data, and which material each uses.
_WALLS = {
    "floor": [(552.8, 0, 0), (0, 0, 0), (0, 0, 559.2), (549.6, 0, 559.2)],
    "ceiling": [(556.0, 548.8, 0), (556.0, 548.8, 559.2), (0, 548.8, 559.2), (0, 548.8, 0)],
    "back": [(549.6, 0, 559.2), (0, 0, 559.2), (0, 548.8, 559.2), (556.0, 548.8, 559.2)],
    "green": [(0, 0, 559.2), (0, 0, 0), (0, 548.8, 0), (0, 548.8, 559.2)],
    "red": [(552.8, 0, 0), (549.6, 0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0)],
}
_SHORT = [
    [(130, 165, 65), (82, 165, 225), (240, 165, 272), (290, 165, 114)],
    [(290, 0, 114), (290, 165, 114), (240, 165, 272), (240, 0, 272)],
    [(130, 0, 65), (130, 165, 65), (290, 165, 114), (290, 0, 114)],
    [(82, 0, 225), (82, 165, 225), (130, 165, 65), (130, 0, 65)],
    [(240, 0, 272), (240, 165, 272), (82, 165, 225), (82, 0, 225)],
]
_TALL = [
    [(423, 330, 247), (265, 330, 296), (314, 330, 456), (472, 330, 406)],
    [(423, 0, 247), (423, 330, 247), (472, 330, 406), (472, 0, 406)],
    [(472, 0, 406), (472, 330, 406), (314, 330, 456), (314, 0, 456)],
    [(314, 0, 456), (314, 330, 456), (265, 330, 296), (265, 0, 296)],
    [(265, 0, 296), (265, 330, 296), (423, 330, 247), (423, 0, 247)],
]
_LIGHT_CENTRE = np.array([278.0, 548.8 - LIGHT_GAP, 279.5])
_LIGHT_HALF = np.array([65.0, 0.0, 52.5])


def _quad(corners: Any, towards: np.ndarray) -> np.ndarray:
    """Two triangles ``(2, 3, 3)`` of a planar quad, wound so that their normal points to ``towards``
    (a point on the side that faces it)."""
    q = np.asarray(corners, dtype=np.float64)
    tris = np.stack([q[[0, 1, 2]], q[[0, 2, 3]]])
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    flip = np.sum(n * (towards - tris[:, 0]), axis=1) < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return tris


def light_quad(size: float = 1.0) -> np.ndarray:
    """The light's corners ``(4, 3)`` in mm: the published 130 × 105 mm rectangle times ``size`` about its centre."""
    h = _LIGHT_HALF * size
    c = _LIGHT_CENTRE
    signs = np.array([[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]], dtype=np.float64)
    return c[None, :] + signs * h[None, :]


def _table(rows: list[tuple[int, tuple, float, float, tuple]]) -> dict[str, np.ndarray]:
    kind, albedo, ks, gloss, emission = zip(*rows, strict=True)
    return {"kind": np.array(kind, dtype=np.int64), "albedo": np.array(albedo, dtype=np.float64),
            "ks": np.array(ks, dtype=np.float64), "gloss": np.array(gloss, dtype=np.float64),
            "emission": np.array(emission, dtype=np.float64)}


def _finish(corners: np.ndarray, material: np.ndarray, table: dict[str, np.ndarray],
            groups: list[tuple[int, int]]) -> dict[str, np.ndarray]:
    emitting = table["emission"][material].max(axis=1) > 0
    emitters = np.flatnonzero(emitting)
    c = corners[emitters]
    areas = 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)
    return {"corners": corners, "material": material, **table, "emitters": emitters, "areas": areas,
            "groups": np.array(groups, dtype=np.int64).reshape(-1, 2)}


def cornell_box(floor: str = "lambert", tall_block: str = "lambert", ks: float = 0.8, gloss: float = 60.0,
                light_size: float = 1.0) -> dict[str, np.ndarray]:
    """The Cornell box (see the module docstring) with the floor's and the tall block's material
    (``lambert``, ``mirror``, ``glossy``) and the light's size (1 = published). The light's power is
    kept: ``L_e = (17, 12, 4) / size²``."""
    inside = np.array([278.0, 274.4, 279.6])
    le = tuple(float(x) / light_size ** 2 for x in LIGHT_LE)
    # material rows: 0 white, 1 red, 2 green, 3 light, 4 floor, 5 tall block
    def row(name: str, albedo: tuple) -> tuple:
        return (KINDS[name], albedo, ks if name != "lambert" else 0.0, gloss, (0.0, 0.0, 0.0))

    table = _table([(LAMBERT, WHITE, 0.0, 1.0, (0, 0, 0)), (LAMBERT, RED, 0.0, 1.0, (0, 0, 0)),
                    (LAMBERT, GREEN, 0.0, 1.0, (0, 0, 0)), (LAMBERT, (0.78, 0.78, 0.78), 0.0, 1.0, le),
                    row(floor, WHITE), row(tall_block, WHITE)])
    tris, mats = [], []

    def add(quad: Any, towards: np.ndarray, m: int) -> None:
        tris.append(_quad(quad, towards))
        mats.extend([m, m])

    for name, quad in _WALLS.items():
        add(quad, inside, {"floor": 4, "red": 1, "green": 2}.get(name, 0))
    add(light_quad(light_size), _LIGHT_CENTRE - [0, 100, 0], 3)
    for blocks, m in ((_SHORT, 0), (_TALL, 5)):
        centre = np.mean(np.asarray(blocks, dtype=np.float64).reshape(-1, 3), axis=0)
        for quad in blocks:
            q = np.asarray(quad, dtype=np.float64)
            add(q, 2 * q.mean(axis=0) - centre, m)  # outward: away from the block's centre
    corners = np.concatenate(tris) * MM
    return _finish(corners, np.array(mats, dtype=np.int64), table, [(0, 12), (12, 10), (22, 10)])


def furnace() -> dict[str, np.ndarray]:
    """pbrt's furnace: an inward icosphere of 80 triangles, albedo 0.5, emission 0.5 — radiance 1 everywhere."""
    a, e = FURNACE_ALBEDO, FURNACE_EMISSION
    table = _table([(LAMBERT, (a, a, a), 0.0, 1.0, (e, e, e))])
    corners = icosphere(1, FURNACE_RADIUS) + np.asarray(FURNACE_CENTRE)
    return _finish(corners, np.zeros(len(corners), dtype=np.int64), table, [(4 * k, 4) for k in range(20)])


def build_scene(params: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The scene named by ``params["scene"]`` with its materials (``floor``, ``tall_block``, ``ks``,
    ``gloss``, ``light_size``)."""
    if params["scene"] == "furnace":
        return furnace()
    return cornell_box(params["floor"], params["tall_block"], float(params["ks"]), float(params["gloss"]),
                       float(params["light_size"]))
