"""The texture-mapping view as the CPU sees it: each pixel of the frame ``render`` draws (labels off),
its tolerance, and whether it is an edge (a silhouette, a triangle's boundary, an overlay line).

Used by the displayed-frame checks and by "explain this pixel". The surface follows lecture
sections 4 and 7: the shared rasteriser's triangle and barycentrics ``λ`` at the pixel centre,
``λ' = (λ_i / w_i) / Σ λ_j / w_j`` (perspective-correct) or ``λ`` (affine), ``(u, v) = Σ λ'_i uv_i``,
GL_LINEAR / GL_NEAREST at ``(u, v)``; for the slide projector ``q = P_p V_p x`` and
``(u, v) = ½ q_xy / q_w + ½``, lit where ``q_w > 0`` and ``(u, v) ∈ [0, 1]²``, shaded by the face's
normal. The inset "texture space" shows the texture dimmed to 0.55 over ``[0, R]²``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.texture_mapping import reference as ref
from demos.texture_mapping.scene import matrices, mesh_of, texture_image, uv_range, world_and_clip
from viewer.compare import edge_mask
from viewer.params import Values
from viewer.raster import Raster, rasterize

BG = np.array([0.06, 0.07, 0.09])
INSET_BG = np.array([0.03, 0.03, 0.05])
UNLIT = np.array([0.16, 0.17, 0.21])  # scene.frag: outside the slide
LIGHT = np.array([0.3, 0.8, 0.5]) / np.linalg.norm([0.3, 0.8, 0.5])
DIM = 0.55  # the inset's texture (image.frag's u_dim)
TOL = 2.0 / 255.0  # GL_LINEAR's 8-bit weights (textured_quad measures 0.9/255)
NDC_CORNERS = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=np.float64)
BOX_EDGES = [(0, 1), (2, 3), (0, 2), (1, 3), (4, 5), (6, 7), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
_GEOMETRY = ("scene", "tilt", "repeat", "segments", "spin", "cam_yaw", "cam_pitch", "cam_distance", "fov",
             "interpolation", "projector_yaw", "projector_pitch", "projector_distance", "projector_fov")


def inset_layout(size: tuple[int, int], R: float, drawn: dict[str, Any] | None = None) -> dict[str, Any]:
    """The inset's ``panel`` and its square ``rect`` (GL pixels from the view's bottom-left) and the
    texture-space window the square shows, ``[-pad, R + pad]²``: as ``inset.Inset.draw`` last drew
    them at this size (``drawn``, with labels), else as it draws them without labels."""
    if drawn and drawn.get("size") == tuple(size):
        return {"rect": drawn["rect"], "panel": drawn["panel"], "pad": 0.12 * R, "R": R}
    w, h = size
    side = max(8, int(min(0.42 * h, 0.4 * w)))
    margin = max(2, int(0.02 * h))
    rect = (w - side - margin, h - side - margin, side, side)
    return {"rect": rect, "panel": rect, "pad": 0.12 * R, "R": R}


@lru_cache(maxsize=4)
def _raster(key: tuple, size: tuple[int, int]) -> tuple[Raster, np.ndarray]:
    v = dict(zip(_GEOMETRY, key, strict=True))
    values = _Values(v)
    world, clip = world_and_clip(values, size)
    mesh = mesh_of(values)
    r = rasterize(clip, mesh.triangles, size, {"uv": mesh.uv, "world": world},
                  perspective_correct=v["interpolation"] != "affine" or v["scene"] == "projector")
    return r, edge_mask(r.tri_id, 1)


class _Values:
    def __init__(self, d: dict[str, Any]) -> None:
        self.__dict__.update(d)


def raster_of(values: Values, size: tuple[int, int]) -> tuple[Raster, np.ndarray]:
    """The shared rasteriser's picture of the mesh (cached) and its triangle-id edges."""
    return _raster(tuple(getattr(values, k) for k in _GEOMETRY), tuple(size))


def sample(values: Values, tex: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """The texture unit's lookup: GL_LINEAR or GL_NEAREST, GL_REPEAT or GL_CLAMP_TO_EDGE (no mipmaps)."""
    if values.wrap == "repeat":
        return (ref.sample_bilinear if values.filter == "linear" else ref.sample_nearest)(tex, uv)
    h, w = tex.shape[:2]
    size = np.array([w, h])
    if values.filter == "nearest":
        ij = np.clip(np.floor(uv * size), 0, size - 1).astype(np.int64)
        return tex[ij[..., 1], ij[..., 0]].astype(np.float64)
    xy = uv * size - 0.5
    i0 = np.floor(xy)
    a = xy - i0
    i0 = i0.astype(np.int64)
    out = 0.0
    for di in (0, 1):
        for dj in (0, 1):
            i = np.clip(i0[..., 0] + di, 0, w - 1)
            j = np.clip(i0[..., 1] + dj, 0, h - 1)
            wt = (a[..., 0] if di else 1 - a[..., 0]) * (a[..., 1] if dj else 1 - a[..., 1])
            out = out + wt[..., None] * tex[j, i]
    return np.asarray(out, dtype=np.float64)


def float_texture(values: Values) -> np.ndarray:
    return texture_image(values).astype(np.float64) / 255.0


def surface(values: Values, size: tuple[int, int], cols: np.ndarray, rows: np.ndarray) -> dict[str, np.ndarray]:
    """The surface at pixels ``(cols, rows)``: ``covered``, ``tri``, ``uv``, ``color``, ``edge`` and for
    the projector ``q_w``, ``lit``, ``shade``."""
    r, tri_edge = raster_of(values, size)
    cov, tri = r.covered[rows, cols], r.tri_id[rows, cols]
    tex = float_texture(values)
    R = uv_range(values)
    edge = tri_edge[rows, cols].copy()
    out: dict[str, np.ndarray] = {"covered": cov, "tri": tri}
    if values.scene == "projector":
        m = matrices(values, size)
        uv, q_w = ref.projective_uv(r.attrs["world"][rows, cols], m["proj_view"], m["proj_proj"])
        uv = np.nan_to_num(uv)
    else:
        uv, q_w = r.attrs["uv"][rows, cols], None
    if values.interpolation == "uv_colour":
        c = np.concatenate([np.clip(uv / R, 0.0, 1.0), np.full((len(uv), 1), 0.25)], axis=-1)
    else:
        c = sample(values, tex, uv)
        if values.filter == "nearest":  # float32 uv within rounding of a texel border: either texel
            t = uv * np.array([tex.shape[1], tex.shape[0]])
            edge |= cov & (np.abs(t - np.round(t)) < 2e-3).any(axis=-1)
    if values.scene == "projector":
        mesh = mesh_of(values)
        world = world_and_clip(values, size)[0]
        p = world[mesh.triangles[np.maximum(tri, 0)]]
        n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
        shade = 0.55 + 0.45 * np.abs(n @ LIGHT)
        lit = (q_w > 0) & (uv >= 0).all(axis=-1) & (uv <= 1).all(axis=-1)
        c = np.where(lit[:, None], c, UNLIT) * shade[:, None]
        edge |= cov & ((np.abs(uv) < 2e-3) | (np.abs(uv - 1) < 2e-3)).any(axis=-1)  # the slide's border
        out.update(q_w=q_w, lit=lit, shade=shade, normal=n)
    out.update(uv=uv, color=c, edge=edge)
    return out


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points ``p (n, 2)`` to segments ``a b`` ``(k, 2)`` each: ``(n, k)``."""
    ab = b - a
    t = np.clip(np.einsum("nkd,kd->nk", p[:, None] - a[None], ab) / np.maximum((ab * ab).sum(-1), 1e-12), 0, 1)
    return np.linalg.norm(p[:, None] - (a[None] + t[..., None] * ab[None]), axis=-1)


def near_segments(p: np.ndarray, segs: np.ndarray, reach: float) -> np.ndarray:
    """Points ``p (n, 2)`` within ``reach`` of any segment ``segs (k, 2, 2)``: ``(n,)`` bool."""
    out = np.zeros(len(p), dtype=bool)
    for s in range(0, len(segs), 256):
        chunk = segs[s:s + 256]
        out |= (_seg_dist(p, chunk[:, 0], chunk[:, 1]) < reach).any(axis=1)
    return out


def _project(mvp: np.ndarray, pts: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    c = np.hstack([pts, np.ones((len(pts), 1))]) @ mvp.T
    w, h = size
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([(c[:, 0] / c[:, 3] + 1) * w / 2, (c[:, 1] / c[:, 3] + 1) * h / 2], -1)


def frame_pixels(values: Values, size: tuple[int, int], cols: np.ndarray, rows: np.ndarray,
                 inset: dict[str, Any] | None = None, drawn: dict[str, Any] | None = None) -> dict[str, np.ndarray]:
    """What the frame shows at pixels ``(cols, rows)``: ``color (n, 3)``, ``tol``, ``edge``, ``part``
    (0 background, 1 surface, 2 inset texture, 3 inset background) and ``surface`` (:func:`surface`).
    ``inset``: what the inset draws over the texture (:func:`inset_of`, made here when not given)."""
    w, h = size
    cols, rows = np.asarray(cols, np.int64), np.asarray(rows, np.int64)
    p = np.stack([cols + 0.5, h - rows - 0.5], -1)  # GL pixel centres
    s = surface(values, size, cols, rows)
    cov = s["covered"]
    color = np.where(cov[:, None], s["color"], BG)
    edge = s["edge"] & True
    part = cov.astype(np.int64)
    scale = max(h, 1) / 540
    m = matrices(values, size)
    if values.scene == "projector":  # the frustum (2.5 px) and the projector's dot (12 px)
        segs = frustum_segments(values)
        a, b = _project(m["proj"] @ m["view"], segs[:, 0], size), _project(m["proj"] @ m["view"], segs[:, 1], size)
        ok = np.isfinite(a).all(-1) & np.isfinite(b).all(-1)
        edge |= near_segments(p, np.stack([a[ok], b[ok]], 1), 1.25 * scale + 1.5)
        eye = _project(m["proj"] @ m["view"], ref.orbit_eye(values.projector_yaw, values.projector_pitch,
                                                             values.projector_distance)[None], size)[0]
        edge |= np.linalg.norm(p - eye, axis=-1) < 6 * scale + 1.5
    if values.show_probe:
        px, py, d = values.probe[0] * w, (1 - values.probe[1]) * h, values.footprint_px / 2
        sq = np.array([[px - d, py - d], [px + d, py - d], [px + d, py + d], [px - d, py + d], [px - d, py - d]])
        edge |= near_segments(p, np.stack([sq[:-1], sq[1:]], 1), scale + 1.5)
        edge |= np.linalg.norm(p - [px, py], axis=-1) < 4.5 * scale + 1.5
    tol = np.full(len(cols), TOL)
    if values.show_inset:
        lay = inset_layout(size, uv_range(values), drawn)
        bx, by, bw, bh = lay["panel"]
        in_panel = (p[:, 0] >= bx) & (p[:, 0] < bx + bw) & (p[:, 1] >= by) & (p[:, 1] < by + bh)
        color[in_panel], part[in_panel], edge[in_panel] = INSET_BG, 3, False
        rx, ry, side, _ = lay["rect"]
        ins = (p[:, 0] >= rx) & (p[:, 0] < rx + side) & (p[:, 1] >= ry) & (p[:, 1] < ry + side)
        R, pad = lay["R"], lay["pad"]
        uv = -pad + (p[ins] - [rx, ry]) / side * (R + 2 * pad)
        box = (uv >= 0).all(-1) & (uv <= R).all(-1)
        c = np.where(box[:, None], sample(values, float_texture(values), uv) * DIM, INSET_BG)
        color[ins], part[ins] = c, np.where(box, 2, 3)
        e = np.zeros(int(ins.sum()), dtype=bool)
        inset = inset if inset is not None else inset_of(values, size)
        to_px = side / (R + 2 * pad)
        corners = np.array([[0, 0], [R, 0], [R, R], [0, R], [0, 0]], float)
        lines = [np.stack([corners[:-1], corners[1:]], 1)]
        tri_uv, verts = inset["tri_uv"], inset["verts"]
        eg = np.stack([tri_uv, np.roll(tri_uv, -1, axis=1)], axis=2).reshape(-1, 2, 2)
        lines.append(eg[np.isfinite(eg).all(axis=(1, 2))][:3000])
        vv = verts[np.isfinite(verts).all(axis=1)]
        if len(vv) <= 400:
            e |= (np.linalg.norm(uv[:, None] - vv[None], axis=-1) * to_px < 3.5 * scale + 1.5).any(axis=1)
        fp = inset.get("footprint")
        if values.show_probe and fp is not None:
            lines.append(np.stack([fp[1:], np.roll(fp[1:], -1, axis=0)], 1))
            e |= np.linalg.norm(uv - fp[0], axis=-1) * to_px < 4.5 * scale + 1.5
        e |= near_segments(uv * to_px, np.concatenate(lines) * to_px, scale + 1.5)
        if values.filter == "nearest":
            t = uv * np.array([texture_image(values).shape[1], texture_image(values).shape[0]])
            e |= (np.abs(t - np.round(t)) < 0.02).any(axis=-1)
        e |= (np.abs(uv) * to_px < 1.0).any(-1) | (np.abs(uv - R) * to_px < 1.0).any(-1)
        edge[ins] = e
        tol[ins] = TOL
    return {"color": color, "tol": tol, "edge": edge, "part": part, "surface": s}


def frustum_segments(values: Values) -> np.ndarray:
    """The slide projector's frustum as drawn (to just past the scene) and its rays: ``(16, 2, 3)`` world."""
    pv, _ = ref.projector_matrices(values.projector_yaw, values.projector_pitch, values.projector_distance,
                                   values.projector_fov)
    _, shown = ref.projector_matrices(values.projector_yaw, values.projector_pitch, values.projector_distance,
                                      values.projector_fov, 0.5, values.projector_distance + 2.0)
    inv = np.linalg.inv(shown @ pv)
    c = np.hstack([NDC_CORNERS, np.ones((8, 1))]) @ inv.T
    c = c[:, :3] / c[:, 3:4]
    eye = ref.orbit_eye(values.projector_yaw, values.projector_pitch, values.projector_distance)
    return np.array([[c[a], c[b]] for a, b in BOX_EDGES] + [[eye, c[k]] for k in range(4)])


def probe_footprint(values: Values, size: tuple[int, int]) -> np.ndarray | None:
    """uv of the probed pixel's centre and its footprint's corners ``(5, 2)``, or ``None`` (background)."""
    w, h = size
    pixel = (values.probe[0] * w, (1 - values.probe[1]) * h)
    world, clip = world_and_clip(values, size)
    mesh = mesh_of(values)
    if values.scene == "projector":
        m = matrices(values, size)
        uv, _ = ref.projective_uv(world, m["proj_view"], m["proj_proj"])
        uv = np.nan_to_num(uv, nan=0.0, posinf=0.0, neginf=0.0)
    else:
        uv = mesh.uv
    with np.errstate(all="ignore"):
        fp = ref.pixel_footprint(clip, mesh.triangles, uv, size, pixel, values.footprint_px)
    return fp if fp is not None and np.isfinite(fp).all() else None


def inset_uv(values: Values) -> tuple[np.ndarray, np.ndarray]:
    """Triangle corners in texture space ``(m, 3, 2)`` and the vertices ``(n, 2)`` (NaN behind the projector)."""
    mesh = mesh_of(values)
    if values.scene == "projector":
        m = matrices(values, (1, 1))
        uv, q_w = ref.projective_uv(mesh.positions, m["proj_view"], m["proj_proj"])
        uv = np.where((q_w > 1e-6)[:, None], uv, np.nan)
    else:
        uv = mesh.uv
    return uv[mesh.triangles], uv


def inset_of(values: Values, size: tuple[int, int]) -> dict[str, Any]:
    """What the inset draws over the texture: triangle corners, vertices and the probe's footprint."""
    tri_uv, verts = inset_uv(values)
    return {"tri_uv": tri_uv, "verts": verts, "footprint": probe_footprint(values, size)}


def frame_image(values: Values, size: tuple[int, int], inset: dict[str, Any] | None = None,
                ) -> dict[str, np.ndarray]:
    """The whole frame: ``image (h, w, 3)``, ``tol``, ``edge`` ``(h, w)``, top row first."""
    w, h = size
    rows, cols = np.mgrid[0:h, 0:w]
    f = frame_pixels(values, size, cols.reshape(-1), rows.reshape(-1), inset)
    return {"image": f["color"].reshape(h, w, 3), "tol": f["tol"].reshape(h, w), "edge": f["edge"].reshape(h, w),
            "ignore": np.zeros((h, w), bool), "part": f["part"].reshape(h, w)}
