"""Walking rays through the structures, vectorised over rays in lockstep (``shaders/acceleration/
traverse.glsl`` does the same per pixel, in float32).

**Counters, the same for every structure.** ``nodes_visited``: how many nodes a ray takes off its
stack and tests its box against (trees), how many cells it enters (grid), or both (hybrid: the
cells entered plus the nodes of the cells' trees); ``primitive_tests``: how many ray–primitive
tests it makes, repeats included (a primitive in two cells or leaves is tested twice: no
mailboxing). Brute force is a one-leaf tree: 1 node, ``n`` tests per ray.

**Tree traversal** (one loop for BVHs, k-d trees and octrees). Push the root. Pop a node; test
its box against ``[t_min, t_best]`` (:func:`~demos.acceleration.primitives.box_test`, ``t0 <= t1``);
on a miss go on popping (``t_best`` is widened by ``BOX_TOL``, see there). A leaf tests its
primitives; a hit counts when ``t_min < t < t_best``, or
``t = t_best`` with a lower id (so the order of the tests never changes the answer). An interior
node pushes its children far to near, so the **near child** is popped first: two children split on
axis ``a`` are near = lower when ``d_a ≥ 0``; ``2^D`` children in the order ``i XOR m`` (``i = 0 …``,
bit ``j`` of ``m`` set when ``d_j < 0``). Empty leaves are never pushed.

**Grid traversal** (3D-DDA, Amanatides & Woo; the shader's walk and slab test are
``shaders/common/dda.glsl``, shared with the ray-tracing demo): clip the ray to the grid's box, start in the cell of
the entry point, test the cell's primitives (hybrid: walk its tree with ``[t_min, t_best]``), stop
once ``t_best ≤`` the cell's exit; else step across the nearest face (ties x, y, z).

Every walk also returns margins: the smallest gap of any decision it took (how close a primitive
test came to an edge; how close a box test or a DDA step came to a tie) — rays where float32 may
decide otherwise than float64; the checks set such pixels aside.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from demos.acceleration.grids import Grid
from demos.acceleration.primitives import BIG, PARALLEL, box_test
from demos.acceleration.trees import ALL_AXES, Tree

#: the shader's fixed stack size (traverse.glsl: STACK)
STACK = 64
#: a node is entered when its box starts before ``t_best (1 + BOX_TOL)``: a neighbour whose box starts
#: *at* the best hit (coplanar triangles of the ground in two leaves) is entered in float32 and float64
#: alike (pbrt's robust box test widens the exit in the same way, by ``1 + 2γ₃``)
BOX_TOL = 1e-4
#: a primitive test: ``f(o (m, D), d (m, D), ids (m,)) -> (t, inside, margin)``, all ``(m,)``
PrimTest = Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass
class Walk:
    """The result of walking ``n`` rays: ``triangle (n,)`` int64 (-1: miss), ``t (n,)`` float64 (``inf`` on a
    miss), ``nodes_visited``, ``primitive_tests (n,)`` int64, ``margin (n,)`` (the closest call of a primitive test, in
    barycentrics / segment parameter) and ``box_margin (n,)`` float64 (of a box or DDA decision, scene
    units), and, when logged,
    ``events``: ``[(kind, ray, node_or_primitive, passed)]`` with kind ``node`` / ``cell`` / ``test``."""

    triangle: np.ndarray
    t: np.ndarray
    nodes_visited: np.ndarray
    primitive_tests: np.ndarray
    margin: np.ndarray
    box_margin: np.ndarray
    events: list[tuple[str, int, int, bool]] | None = None


class _State:
    def __init__(self, o: np.ndarray, d: np.ndarray, t_min, t_max, log: bool) -> None:
        n = len(o)
        self.o, self.d = o, d
        self.t_lo = np.broadcast_to(np.asarray(t_min, dtype=np.float64), (n,)).copy()
        self.best_t = np.broadcast_to(np.asarray(t_max, dtype=np.float64), (n,)).copy()
        self.t_hi = self.best_t.copy()
        self.best_id = np.full(n, -1, dtype=np.int64)
        self.nodes = np.zeros(n, dtype=np.int64)
        self.tests = np.zeros(n, dtype=np.int64)
        self.margin = np.full(n, np.inf)
        self.box_margin = np.full(n, np.inf)
        self.events: list[tuple[str, int, int, bool]] | None = [] if log else None

    def note(self, kind: str, rays: np.ndarray, what: np.ndarray, passed: np.ndarray) -> None:
        if self.events is not None:
            self.events += [(kind, int(r), int(w), bool(p)) for r, w, p in zip(rays, what, passed, strict=True)]

    def test(self, prim: PrimTest, rr: np.ndarray, ids: np.ndarray) -> None:
        """Test primitives ``ids`` against rays ``rr`` (one each) and keep the nearest hit."""
        t, inside, mg = prim(self.o[rr], self.d[rr], ids)
        bt = self.best_t[rr]
        with np.errstate(invalid="ignore"):
            near = (t > self.t_lo[rr]) & (t <= bt + 1e-6 * np.maximum(np.abs(bt), 1.0))
            better = (t < bt) | ((t == bt) & (ids < self.best_id[rr]))
            hit = inside & (t > self.t_lo[rr]) & better
        np.minimum.at(self.margin, rr[near], mg[near])
        self.best_t[rr[hit]] = t[hit]
        self.best_id[rr[hit]] = ids[hit]
        self.note("test", rr, ids, hit)

    def result(self) -> Walk:
        hit = self.best_id >= 0
        return Walk(self.best_id, np.where(hit, self.best_t, np.inf), self.nodes, self.tests, self.margin,
                    self.box_margin, self.events)


def walk_tree_rays(tree: Tree, prim: PrimTest, s: _State, rays: np.ndarray, roots: np.ndarray) -> None:
    """Walk ``rays`` (indices into the state) through ``tree`` from node ``roots`` (``(m,)``; -1: none)."""
    m, dim = len(rays), s.o.shape[1]
    stack = np.zeros((m, STACK), dtype=np.int64)
    stack[:, 0] = roots
    sp = (roots >= 0).astype(np.int64)
    local = np.arange(m)
    while True:
        act = local[sp > 0]
        if not len(act):
            return
        r = rays[act]
        sp[act] -= 1
        node = stack[act, sp[act]]
        s.nodes[r] += 1
        bt = s.best_t[r]
        ok, _, _, mg = box_test(s.o[r], s.d[r], tree.lo[node], tree.hi[node], s.t_lo[r], bt + BOX_TOL * np.abs(bt))
        np.minimum.at(s.box_margin, r, mg)
        s.note("node", r, node, ok)
        code = tree.code[node]
        leaf = ok & (code < 0)
        la, ln = act[leaf], node[leaf]
        cnt = -code[leaf] - 1
        s.tests[rays[la]] += cnt
        for k in range(int(cnt.max()) if len(cnt) else 0):
            sel = cnt > k
            s.test(prim, rays[la[sel]], tree.items[tree.first[ln[sel]] + k])
        inner = ok & (code >= 0)
        ia, inn, c = act[inner], node[inner], code[inner]
        f = tree.first[inn]
        di = s.d[rays[ia]]
        binary = c < ALL_AXES
        ax = np.where(binary, c, 0)
        neg_ax = (di[np.arange(len(ia)), ax] < 0).astype(np.int64)
        mask = np.sum((di < 0).astype(np.int64) << np.arange(dim), axis=1)
        np.minimum.at(s.box_margin, rays[ia], np.where(binary, np.abs(di[np.arange(len(ia)), ax]), np.abs(di).min(1)))
        width = 2 ** dim
        for i in reversed(range(width)):  # far to near: the near child ends on top
            child = np.where(binary, f + (i ^ neg_ax), f + (i ^ mask))
            use = (~binary | (i < 2)) & (tree.code[np.minimum(child, tree.nodes - 1)] != -1)
            use &= ~binary | (i < 2)
            a, ch = ia[use], child[use]
            if np.any(sp[a] >= STACK):
                raise RuntimeError(f"traversal stack of {STACK} entries overflowed")
            stack[a, sp[a]] = ch
            sp[a] += 1


def walk_tree(tree: Tree, prim: PrimTest, o: np.ndarray, d: np.ndarray, t_min=0.0, t_max=BIG,
              log: bool = False) -> Walk:
    """The nearest hit of every ray ``o + t d`` (``(n, D)`` float64) in ``tree``, ``t_min < t < t_max``."""
    s = _State(o, d, t_min, t_max, log)
    walk_tree_rays(tree, prim, s, np.arange(len(o)), np.zeros(len(o), dtype=np.int64))
    return s.result()


def walk_grid(grid: Grid, prim: PrimTest, o: np.ndarray, d: np.ndarray, t_min=0.0, t_max=BIG,
              log: bool = False) -> Walk:
    """The nearest hit of every ray through a uniform or hybrid grid by DDA (module docstring)."""
    s = _State(o, d, t_min, t_max, log)
    n, dim = o.shape
    lo, hi, res, size = grid.lo, grid.hi, grid.res, grid.cell
    ok, t0, t1, mg = box_test(o, d, np.broadcast_to(lo, o.shape), np.broadcast_to(hi, o.shape), s.t_lo, s.t_hi)
    s.box_margin = np.minimum(s.box_margin, mg)
    flat = np.abs(d) < PARALLEL
    safe = np.where(flat, 1.0, d)
    q = (o + t0[:, None] * d - lo) / size
    cell = np.clip(np.floor(q), 0, res - 1).astype(np.int64)
    frac = np.abs(q - np.clip(np.round(q), 1, res - 1)) * size  # to the nearest inner cell boundary
    frac = np.where(res > 1, frac, np.inf)
    s.box_margin = np.minimum(s.box_margin, np.where(ok, frac.min(1), np.inf))
    step = np.where(flat, 0, np.where(d > 0, 1, -1)).astype(np.int64)
    tmax = np.where(flat, BIG, (lo + (cell + (step > 0)) * size - o) / safe)
    tdelta = np.where(flat, BIG, size / np.abs(safe))
    strides = np.cumprod(np.r_[1, res[:-1]])
    active = ok.copy()
    rows = np.arange(n)
    for _ in range(int(res.sum()) + 3):
        if not active.any():
            break
        r = rows[active]
        c = (cell[r] * strides).sum(1)
        s.nodes[r] += 1
        s.note("cell", r, c, np.ones(len(r), bool))
        if grid.root is not None:
            walk_tree_rays(grid.tree, prim, s, r, grid.root[c])
        else:
            first, count = grid.first[c], grid.count[c]
            s.tests[r] += count
            for k in range(int(count.max()) if len(count) else 0):
                sel = count > k
                s.test(prim, r[sel], grid.items[first[sel] + k])
        tm = tmax[r]
        srt = np.sort(tm, axis=1)
        t_exit = srt[:, 0]
        gap = srt[:, 1] - srt[:, 0] if dim > 1 else np.full(len(r), np.inf)
        done = (s.best_t[r] <= t_exit) | (t_exit >= t1[r])
        axis = np.argmin(tm, axis=1)
        cell[r, axis] += step[r, axis]
        left = (cell[r, axis] < 0) | (cell[r, axis] >= res[axis])
        # near ties that change the walk: two faces at once, the best hit at the exit, the range's end
        # inside the grid (at the grid's own face the ray leaves whichever way it is decided)
        s.box_margin[r] = np.minimum.reduce([s.box_margin[r], np.where(left, np.inf, gap), np.abs(s.best_t[r] - t_exit),
                                         np.where(left, np.inf, np.abs(t_exit - t1[r]))])
        tmax[r, axis] += tdelta[r, axis]
        active[r[done | left]] = False
    return s.result()
