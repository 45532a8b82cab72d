"""What one set of parameter values shows, in plain numpy (shared by the demo and its checks).

:func:`build_view` turns the values into a :class:`MeshView`: the mesh of the current level or
collapse step, its triangles with one colour each, the overlays (cage, wireframe, boundary and
non-manifold edges, quadric-error edges), the title and the live numbers. For a subdivision
level ≥ 1 it also holds the stencil of that last level and the previous level's positions:
the demo evaluates that level on the GPU (``W V`` by transform feedback) and draws those.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from demos.meshes import reference as ref

SHORT = {"lecture_closed": "the lecture's box, closed", "open_box": "the lecture's box, open at the bottom",
         "icosahedron": "the icosahedron", "nut": "pyvista's nut (genus 1)", "cube": "the cube",
         "pyramid": "a pyramid (1 quad, 4 triangles)", "open_cube": "the cube without its top"}
NON_MANIFOLD = (1.0, 0.2, 0.85)  # edges with 3 or more faces
BOUNDARY = (0.2, 0.9, 1.0)  # edges with one face
CAGE = (1.0, 0.55, 0.15)  # the level-0 control cage
LIMIT = (0.3, 1.0, 0.6)  # Loop's limit positions
QEM_FLOOR = 24  # every simplification run goes down to this many faces; a target takes its prefix


@dataclass
class MeshView:
    title: str
    vertices: np.ndarray  # (n, 3) float64, the CPU positions of what is drawn
    faces: Any  # (m, 3) int64 or a list of polygons
    triangles: np.ndarray  # (t, 3) int64
    tri_face: np.ndarray  # (t,) int64: the polygon of each triangle
    face_colors: np.ndarray  # (m, 3) base colour of each polygon
    segments: list[tuple[np.ndarray, np.ndarray, float]] = field(default_factory=list)  # (k,2,3), (k,4), width
    points: list[tuple[np.ndarray, np.ndarray, float]] = field(default_factory=list)  # (k,3), (k,4), size
    labels: list[tuple[str, np.ndarray]] = field(default_factory=list)  # text at a 3D point
    info: dict[str, Any] = field(default_factory=dict)
    stencil: ref.Stencil | None = None  # the last level's W (GPU evaluates W · previous)
    previous: np.ndarray | None = None  # (n_prev, 3) the positions W applies to
    legend: list[tuple[str, tuple[float, ...]]] = field(default_factory=list)  # (series name, rgb)
    colorbar: tuple[np.ndarray, float, float, str] | None = None  # (colors (n, 3), lo, hi, quantity)


def _edges(faces: Any) -> np.ndarray:
    return ref.unique_edges(faces)


@lru_cache(maxsize=32)
def _levels(scheme: str, name: str, level: int) -> tuple[tuple[np.ndarray, Any], ...]:
    """Levels 0..level of ``scheme`` on source ``name`` (cached: stepping back and forth is free)."""
    v, f = ref.source_mesh(name)
    out = [(v, f)]
    for _ in range(level):
        v, f = (ref.loop_subdivide if scheme == "loop" else ref.catmull_clark)(v, f)
        out.append((v, f))
    return tuple(out)


@lru_cache(maxsize=4)
def qem_run(name: str) -> tuple[np.ndarray, np.ndarray, ref.Simplified]:
    """The whole greedy run on a source down to :data:`QEM_FLOOR` faces (a lower target's run
    passes through exactly the states of a higher one's, so every target is a prefix of it)."""
    v, f = ref.source_mesh(name)
    return v, f, ref.simplify_qem(v, f, QEM_FLOOR)


def topology_info(vertices: np.ndarray, faces: Any) -> dict[str, Any]:
    """The live numbers: V, E, F, χ, manifold?, oriented?, boundary and non-manifold edges, genus."""
    he = ref.half_edges(faces)
    n = len(vertices)
    chi = ref.euler_characteristic(n, faces)
    manifold = ref.is_manifold(faces, n)
    info = {"V": n, "E": len(he.edges), "F": len(faces), "χ = V − E + F": chi,
            "manifold": manifold, "oriented": ref.is_oriented(faces),
            "boundary edges": int((he.edge_faces == 1).sum()),
            "non-manifold edges": int((he.edge_faces > 2).sum())}
    if manifold and info["boundary edges"] == 0:
        info["genus (χ = 2 − 2g, one piece)"] = (2 - chi) / 2
    return info


def _base(title: str, v: np.ndarray, f: Any) -> MeshView:
    tris, tri_face = ref.triangulate(f)
    colors = np.tile(np.asarray(ref.SURFACE), (len(f), 1))
    return MeshView(title, v, f, tris, tri_face, colors)


def _rgba(c, alpha: float = 1.0) -> np.ndarray:
    return np.array([*c, alpha], dtype=np.float64)


def _lecture(values) -> MeshView:
    v, f = ref.source_mesh("lecture")
    view = _base("The lecture's face-vertex mesh, as printed", v, f)
    table = ref.lecture_table()
    sel_v, sel_f = int(values.vertex), int(values.face)
    if sel_v >= 0:
        row = table[sel_v]
        view.face_colors[list(row.derived)] = ref.COLORS["derived"]
        view.face_colors[list(row.extra)] = ref.COLORS["wrong"]
        view.face_colors[list(row.missing)] = ref.COLORS["missing"]
        view.points.append((v[[sel_v]], _rgba(ref.COLORS["selected"])[None], 14.0))
    if sel_f >= 0:
        view.face_colors[sel_f] = ref.COLORS["selected"]
        view.points.append((v[f[sel_f]], np.tile(_rgba(ref.COLORS["selected"]), (3, 1)), 11.0))
    he = ref.half_edges(f)
    bad = he.edges[he.edge_faces > 2]
    view.segments.append((v[_edges(f)], np.tile([0.08, 0.08, 0.1, 0.9], (len(he.edges), 1)), 1.5))
    view.segments.append((v[bad], np.tile([*NON_MANIFOLD, 1.0], (len(bad), 1)), 4.0))
    bnd = he.edges[he.edge_faces == 1]
    view.segments.append((v[bnd], np.tile([*BOUNDARY, 1.0], (len(bnd), 1)), 4.0))
    view.points.append((v, np.tile([0.95, 0.95, 1.0, 1.0], (len(v), 1)), 7.0))
    view.labels = [(f"v{k}", v[k]) for k in range(len(v))]
    view.info = topology_info(v, f)
    view.info["printed vertex→face rows that disagree"] = sum(not r.agrees for r in table)
    view.legend = [("edges with 3 faces (non-manifold)", NON_MANIFOLD), ("boundary edges", BOUNDARY)]
    return view


def _subdivided(values) -> MeshView:
    scheme = values.mode
    name = values.loop_mesh if scheme == "loop" else values.cc_mesh
    level = int(values.level)
    levels = _levels(scheme, name, level)
    v, f = levels[-1]
    label = "Loop" if scheme == "loop" else "Catmull–Clark"
    view = _base(f"{label} subdivision, level {level}: {SHORT[name]}", v, f)
    if level >= 1:
        pv, pf = levels[-2]
        make = ref.loop_stencils if scheme == "loop" else ref.catmull_clark_stencils
        view.stencil, _ = make(pf, len(pv))
        view.previous = pv
    if values.show_wireframe:
        e = _edges(f)
        view.segments.append((v[e], np.tile([0.1, 0.1, 0.14, 0.7], (len(e), 1)), 1.0))
    if values.show_cage and level >= 1:
        cv, cf = levels[0]
        e = _edges(cf)
        view.segments.append((cv[e], np.tile([*CAGE, 1.0], (len(e), 1)), 2.5))
        view.points.append((cv, np.tile([*CAGE, 1.0], (len(cv), 1)), 7.0))
    if scheme == "loop" and values.show_limit:
        lim = ref.loop_limit(v, f)
        view.points.append((lim, np.tile([*LIMIT, 1.0], (len(lim), 1)), 5.0))
    bnd = ref.boundary_edges(f)
    view.segments.append((v[bnd], np.tile([*BOUNDARY, 1.0], (len(bnd), 1)), 3.0))
    view.info = topology_info(v, f)
    view.info["χ at level 0"] = ref.euler_characteristic(*levels[0])
    if values.show_cage and level:
        view.legend.append(("the control cage (level 0)", CAGE))
    if scheme == "loop" and values.show_limit:
        view.legend.append(("limit positions", LIMIT))
    if len(bnd):
        view.legend.append(("boundary edges", BOUNDARY))
    return view


def cost_colorbar(scale: float) -> tuple[np.ndarray, float, float, str]:
    """The QEM edges' colour bar ``(colors (64, 3), 0, scale, quantity)``, linear in the cost (an
    edge of cost ``c`` is coloured ``error_color(sqrt(c / scale))``, red from ``scale`` on)."""
    return ref.error_color(np.sqrt(np.linspace(0.0, 1.0, 64))), 0.0, float(scale), "collapse cost v̄ᵀQv̄"


def qem_steps(name: str, target: int) -> int:
    """Collapses of the run needed to reach ``target`` faces (all of them if it never does)."""
    _, _f, run = qem_run(name)
    for k, c in enumerate(run.collapses):
        if c.faces <= target:
            return k + 1
    return len(run.collapses)


def _simplify(values) -> MeshView:
    name = values.simplify_mesh
    v0, f0, run = qem_run(name)
    k = min(int(values.collapses), qem_steps(name, int(values.target_faces)))
    state = ref.replay(v0, f0, run.collapses, k)
    used = np.unique(state.faces)
    v, f = state.vertices, state.faces  # merged vertices stay as unused rows
    view = _base(f"QEM simplification: {k} collapses, {len(f)} faces", v, f)
    edges = _edges(f)
    _, err = ref.collapse_targets(v, state.quadrics, edges)
    positive = err[err > 1e-12]
    scale = float(np.quantile(positive, 0.9)) if len(positive) else 1.0  # red from the costliest 10 %
    t = np.sqrt(err / max(scale, 1e-300))
    view.segments.append((v[edges], np.c_[ref.error_color(t), np.ones(len(edges))], 2.0))
    nxt = run.collapses[k] if k < len(run.collapses) else None
    if nxt is not None:
        both = np.flatnonzero(np.isin(f, [nxt.keep, nxt.remove]).sum(axis=1) == 2)
        view.face_colors[both] = ref.COLORS["collapse"]
        seg = v[[[nxt.keep, nxt.remove]]]
        view.segments.append((seg, np.array([[1.0, 1.0, 1.0, 1.0]]), 5.0))
        view.points.append((np.array([nxt.position]), np.array([[1.0, 1.0, 1.0, 1.0]]), 11.0))
    view.info = topology_info(v[used], _reindex(f, used))
    view.info["last collapse error v̄ᵀQv̄"] = run.collapses[k - 1].error if k else 0.0
    view.info["next collapse error"] = nxt.error if nxt else None
    view.info["target reached"] = len(f) <= int(values.target_faces)
    if nxt is not None:
        view.legend.append(("the next collapse", (1.0, 1.0, 1.0)))
    view.colorbar = cost_colorbar(scale)
    return view


def _reindex(f: np.ndarray, used: np.ndarray) -> np.ndarray:
    remap = np.full(int(used.max()) + 1 if len(used) else 1, -1)
    remap[used] = np.arange(len(used))
    return remap[f]


def build_view(values) -> MeshView:
    """The :class:`MeshView` of ``values`` (one of the four modes)."""
    return {"lecture": _lecture, "loop": _subdivided, "catmull_clark": _subdivided,
            "simplify": _simplify}[values.mode](values)


def triangle_colors(view: MeshView) -> np.ndarray:
    """``(t, 3)`` base colour of every drawn triangle (its polygon's)."""
    return view.face_colors[view.tri_face]


def split_rect(w: int, h: int, mode: str, strip: int = 0,
               ) -> tuple[tuple[int, int, int, int], tuple[int, int, int, int] | None]:
    """``(mesh_rect, table_rect)`` in view pixels, top-left origin (x, y, w, h); the table only in
    the lecture mode: right of the mesh in a wide view, below it in a tall one. The 3D view leaves
    ``strip`` pixels at its bottom for the live numbers, so they cover nothing."""
    if mode != "lecture":
        return (0, 0, w, max(1, h - strip)), None
    if w >= h:
        mw = int(w * 0.5)
        return (0, 0, mw, max(1, h - strip)), (mw, 0, w - mw, h)
    mh = int(h * 0.55)
    return (0, 0, w, max(1, mh - strip)), (0, mh, w, h - mh)
