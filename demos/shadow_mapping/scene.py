"""The shadow-mapping scene: a ground plane and a few occluders, generated in plain numpy.

Every object is an indexed triangle mesh; :func:`build_scene` concatenates them into one
:class:`Scene` whose arrays go both to the GPU (one vertex buffer, one index buffer) and to the
CPU references (the rasteriser and the shadow rays), so both sides see the same triangles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from viewer.transforms import rotate_x, rotate_y, rotate_z, translate


@dataclass(frozen=True)
class Mesh:
    """One object: ``positions (n, 3)``, ``normals (n, 3)``, ``colors (n, 3)`` float64 and
    ``triangles (m, 3)`` int64 indices into them (counter-clockwise seen from outside)."""

    positions: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    triangles: np.ndarray

    def transformed(self, m: np.ndarray) -> Mesh:
        """The mesh moved by a rigid ``(4, 4)`` transform ``m`` (normals by its rotation part)."""
        p = self.positions @ m[:3, :3].T + m[:3, 3]
        n = self.normals @ m[:3, :3].T
        return Mesh(p, n / np.linalg.norm(n, axis=1, keepdims=True), self.colors, self.triangles)


@dataclass(frozen=True)
class Scene:
    """All objects concatenated.

    ``positions``, ``normals``, ``colors``: ``(n, 3)`` float64; ``triangles``: ``(m, 3)`` int64;
    ``object_ranges``: ``[(first, count)]`` triangle ranges, one per object (for bounding boxes
    in the ray cast); ``ground_half``: half the ground plane's side.
    """

    positions: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    triangles: np.ndarray
    object_ranges: tuple[tuple[int, int], ...]
    ground_half: float

    @property
    def corners(self) -> np.ndarray:
        """``(m, 3, 3)`` float64: the three corner positions of every triangle."""
        return self.positions[self.triangles]

    def face_labels(self) -> np.ndarray:
        """``(m,)`` int: one label per smooth object (sphere, torus) or flat face (each box side, the
        ground), so that label changes are where the shading jumps (silhouettes and creases)."""
        obj = np.zeros(len(self.triangles), dtype=np.int64)
        for k, (first, count) in enumerate(self.object_ranges):
            obj[first:first + count] = k
        n = self.normals[self.triangles]  # (m, 3, 3)
        flat = np.all(np.abs(n - n[:, :1]).max(axis=2) < 1e-9, axis=1)
        key = np.where(flat[:, None], np.round(n[:, 0], 6), 9.0)
        _, labels = np.unique(np.column_stack([obj, key]), axis=0, return_inverse=True)
        return labels.reshape(-1)

    def vertex_data(self) -> np.ndarray:
        """Interleaved ``(n, 9)`` float32 rows (position, normal, colour) for the GPU."""
        return np.hstack([self.positions, self.normals, self.colors]).astype(np.float32)


def _solid(mesh_p: np.ndarray, mesh_n: np.ndarray, tris: np.ndarray, color: tuple[float, float, float]) -> Mesh:
    return Mesh(mesh_p.astype(np.float64), mesh_n.astype(np.float64),
                np.tile(np.asarray(color, dtype=np.float64), (len(mesh_p), 1)), tris.astype(np.int64))


def ground(half: float, color: tuple[float, float, float], cells: int = 8) -> Mesh:
    """The plane ``y = 0``, ``|x|, |z| ≤ half``, as a ``cells × cells`` grid of quads (normal +y)."""
    t = np.linspace(-half, half, cells + 1)
    x, z = np.meshgrid(t, t, indexing="xy")
    p = np.stack([x.ravel(), np.zeros(x.size), z.ravel()], axis=1)
    i = np.arange(cells)
    a = (i[None, :] + (cells + 1) * i[:, None]).ravel()  # corner (col, row) of every cell
    b, c, d = a + 1, a + cells + 1, a + cells + 2
    tris = np.concatenate([np.stack([a, c, b], 1), np.stack([b, c, d], 1)])  # CCW seen from +y
    n = np.tile([0.0, 1.0, 0.0], (len(p), 1))
    return _solid(p, n, tris, color)


_FACES = [  # (normal, tangent u, tangent v) with u × v = normal
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
]


def box(half: tuple[float, float, float], color: tuple[float, float, float]) -> Mesh:
    """An axis-aligned flat-shaded box centred at the origin, half sides ``half`` (24 vertices)."""
    h = np.asarray(half, dtype=np.float64)
    ps, ns, ts = [], [], []
    for k, (n, u, v) in enumerate(_FACES):
        n, u, v = (np.asarray(x, dtype=np.float64) for x in (n, u, v))
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            ps.append((n + su * u + sv * v) * h)
            ns.append(n)
        ts += [(4 * k, 4 * k + 1, 4 * k + 2), (4 * k, 4 * k + 2, 4 * k + 3)]
    return _solid(np.array(ps), np.array(ns), np.array(ts), color)


def _grid_triangles(rows: int, cols: int, wrap_cols: bool) -> np.ndarray:
    """Two triangles per cell of a ``(rows + 1) × cols`` (wrapped) or ``× (cols + 1)`` vertex grid."""
    stride = cols if wrap_cols else cols + 1
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    r, c = r.ravel(), c.ravel()
    c1 = (c + 1) % cols if wrap_cols else c + 1
    a, b = r * stride + c, r * stride + c1
    d, e = (r + 1) * stride + c, (r + 1) * stride + c1
    return np.concatenate([np.stack([a, d, b], 1), np.stack([b, d, e], 1)])


def sphere(radius: float, color: tuple[float, float, float], stacks: int = 14, slices: int = 24) -> Mesh:
    """A UV sphere: ``p = r (sin φ cos θ, cos φ, -sin φ sin θ)``, smooth normals ``p / r``."""
    phi = np.linspace(0.0, np.pi, stacks + 1)[:, None]
    theta = np.linspace(0.0, 2 * np.pi, slices, endpoint=False)[None, :]
    n = np.stack([np.sin(phi) * np.cos(theta), np.cos(phi) * np.ones_like(theta),
                  -np.sin(phi) * np.sin(theta)], axis=-1).reshape(-1, 3)
    tris = _grid_triangles(stacks, slices, wrap_cols=True)
    area = np.linalg.norm(np.cross(n[tris[:, 1]] - n[tris[:, 0]], n[tris[:, 2]] - n[tris[:, 0]]), axis=1)
    return _solid(radius * n, n, tris[area > 1e-12], color)  # drop the degenerate pole triangles


def torus(major: float, minor: float, color: tuple[float, float, float], rings: int = 28,
          sides: int = 12) -> Mesh:
    """A torus around the y axis: ``p = (R + r cos ψ)(cos θ, 0, -sin θ) + r sin ψ (0, 1, 0)``."""
    theta = np.linspace(0.0, 2 * np.pi, rings, endpoint=False)[:, None]
    psi = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)[None, :]
    ring = np.stack([np.cos(theta), np.zeros_like(theta), -np.sin(theta)], axis=-1)  # (rings, 1, 3)
    n = np.cos(psi)[..., None] * ring + np.sin(psi)[..., None] * np.array([0.0, 1.0, 0.0])
    p = major * ring + minor * n
    # rows = rings (wrapped), cols = sides (wrapped)
    r, c = np.meshgrid(np.arange(rings), np.arange(sides), indexing="ij")
    r, c = r.ravel(), c.ravel()
    r1, c1 = (r + 1) % rings, (c + 1) % sides
    a, b, d, e = r * sides + c, r * sides + c1, r1 * sides + c, r1 * sides + c1
    tris = np.concatenate([np.stack([a, d, b], 1), np.stack([b, d, e], 1)])
    return _solid(p.reshape(-1, 3), n.reshape(-1, 3), tris, color)


GROUND_HALF = 4.0
#: the objects of :func:`build_scene`, in their order (``Scene.object_ranges``)
OBJECT_NAMES = ("ground", "red box", "blue pillar", "yellow sphere", "green torus")


def build_scene() -> Scene:
    """Ground plane, two boxes, a sphere and a standing torus, all resting on ``y = 0``."""
    deg = np.radians
    objects = [
        ground(GROUND_HALF, (0.78, 0.76, 0.72)),
        box((0.55, 0.55, 0.55), (0.86, 0.36, 0.30)).transformed(translate(-1.5, 0.55, -0.5) @ rotate_y(deg(25))),
        box((0.28, 1.0, 0.28), (0.32, 0.62, 0.88)).transformed(translate(1.35, 1.0, -1.35) @ rotate_y(deg(10))),
        sphere(0.7, (0.95, 0.78, 0.30)).transformed(translate(1.3, 0.7, 0.7)),
        torus(0.55, 0.17, (0.40, 0.78, 0.45)).transformed(
            translate(-1.0, 0.72, 1.7) @ rotate_y(deg(-35)) @ rotate_x(deg(90)) @ rotate_z(0.0)),
    ]
    positions, normals, colors, triangles, ranges = [], [], [], [], []
    base = first = 0
    for m in objects:
        positions.append(m.positions)
        normals.append(m.normals)
        colors.append(m.colors)
        triangles.append(m.triangles + base)
        ranges.append((first, len(m.triangles)))
        base += len(m.positions)
        first += len(m.triangles)
    return Scene(np.vstack(positions), np.vstack(normals), np.vstack(colors), np.vstack(triangles),
                 tuple(ranges), GROUND_HALF)

#: the orbit camera's start (and the checks' camera): the whole ground, shadows falling to the right
CAMERA = {"yaw": 38.0, "pitch": 32.0, "distance": 9.0, "target": (0.0, 0.4, 0.1)}
