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

The geometry, the table's layout and the camera are shared with the bidirectional path tracer
(:mod:`viewer.light_transport`, whose :func:`~viewer.light_transport.cornell_room` takes the material rows
this module makes from the demo's options); the names are imported from here by the demo.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from viewer.light_transport import (
    CAMERA_DEFAULTS,
    CORNELL_EYE,
    CORNELL_FOV,
    FURNACE_ALBEDO,
    FURNACE_CENTRE,
    FURNACE_EMISSION,
    FURNACE_RADIUS,
    GLOSSY,
    GREEN,
    KINDS,
    LAMBERT,
    LIGHT_GAP,
    LIGHT_LE,
    MIRROR,
    MM,
    RED,
    WHITE,
    Row,
    cornell_room,
    furnace,
    icosphere,
)

SCENES = ("cornell", "furnace")
__all__ = ["CAMERA_DEFAULTS", "CORNELL_EYE", "CORNELL_FOV", "FURNACE_ALBEDO", "FURNACE_CENTRE", "FURNACE_EMISSION",
           "FURNACE_RADIUS", "GLOSSY", "GREEN", "KINDS", "LAMBERT", "LIGHT_GAP", "LIGHT_LE", "MIRROR", "MM", "RED",
           "SCENES", "WHITE", "build_scene", "cornell_box", "furnace", "icosphere", "material"]


def material(name: str, ks: float = 0.8, gloss: float = 60.0) -> Row:
    """A white surface of kind ``name`` (``lambert``, ``mirror``, ``glossy``) with ``ks`` (0 for Lambert)
    and the Phong exponent ``gloss``, as a row of the material table."""
    return (KINDS[name], WHITE, ks if name != "lambert" else 0.0, gloss, (0.0, 0.0, 0.0))


def cornell_box(floor: str = "lambert", tall_block: str = "lambert", ks: float = 0.8, gloss: float = 60.0,
                light_size: float = 1.0) -> dict[str, np.ndarray]:
    """The Cornell box (see the module docstring) with the floor's and the tall block's material
    (``lambert``, ``mirror``, ``glossy``) and the light's size (1 = published). The light's power is
    kept: ``L_e = (17, 12, 4) / size²``. Material rows: 0 white, 1 red, 2 green, 3 light, 4 floor, 5 tall block."""
    return cornell_room("ceiling", floor=material(floor, ks, gloss), tall_block=material(tall_block, ks, gloss),
                        light_size=light_size)


def build_scene(params: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The scene named by ``params["scene"]`` with its materials (``floor``, ``tall_block``, ``ks``,
    ``gloss``, ``light_size``)."""
    if params["scene"] == "furnace":
        return furnace()
    return cornell_box(params["floor"], params["tall_block"], float(params["ks"]), float(params["gloss"]),
                       float(params["light_size"]))
