"""The shadow-mapping demo's declared checks and their CPU sides.

The GPU side is ``ShadowMappingDemo.shadow_mask``: the shadow test alone, per pixel of the check
camera's view. The CPU sides start from the shared rasteriser's view of the same camera (so they
never read anything the GPU computed): its per-pixel world positions and normals are the visible
points; then either the shadow-map algorithm (reference 1) or shadow rays (reference 2).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.shadow_mapping.frame import (
    BACKGROUND,
    BORDER,
    PANEL,
    inset_grey,
    inset_rects,
    inset_side,
    overlay_mask,
    surface_colors,
)
from demos.shadow_mapping.light import SPOT_LIGHT, light_of
from demos.shadow_mapping.reference import (
    encode_mask,
    light_direction,
    light_matrices,
    light_space,
    render_shadow_map,
    shadow_map_visibility,
    shadow_rays,
)
from demos.shadow_mapping.scene import CAMERA, build_scene
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, Differs, ImageClose
from viewer.compare import edge_mask
from viewer.params import Values


def check_camera(size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The checks' camera (the demo's starting orbit camera): ``(view, projection)`` for ``size``."""
    cam = OrbitCamera(**CAMERA)
    return cam.view(), cam.projection(size[0] / size[1])


@lru_cache(maxsize=4)
def camera_view(size: tuple[int, int]) -> dict[str, np.ndarray]:
    """What the check camera sees, from the shared CPU rasteriser: ``covered (h, w)`` bool,
    ``world (h, w, 3)``, ``normal (h, w, 3)`` float64 (unit) and ``color (h, w, 3)`` (albedo), ``tri_id``
    and ``face (h, w)`` int (smooth surface or flat face, -1 on the background), top row first."""
    from viewer.raster import rasterize

    scene = build_scene()
    view, proj = check_camera(size)
    clip = np.hstack([scene.positions, np.ones((len(scene.positions), 1))]) @ (proj @ view).T
    r = rasterize(clip, scene.triangles, size, {"world": scene.positions, "normal": scene.normals,
                                                "color": scene.colors},
                  perspective_correct=True, cull_back=False)
    normal = np.asarray(r.attrs["normal"], dtype=np.float64)
    normal = normal / np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-300)
    tri_id = np.asarray(r.tri_id)
    out = {"covered": np.asarray(r.covered, dtype=bool), "world": np.asarray(r.attrs["world"], dtype=np.float64),
           "normal": normal, "color": np.asarray(r.attrs["color"], dtype=np.float64), "tri_id": tri_id,
           "face": np.where(tri_id >= 0, scene.face_labels()[np.maximum(tri_id, 0)], -1)}
    for a in out.values():
        a.setflags(write=False)
    return out


def _light_key(values: Values) -> tuple[Any, ...]:
    light = light_of(values)
    return (light.kind, light.position, light.target, light.near, light.far, light.extent, light.fov)


@lru_cache(maxsize=8)
def _ray_cast(key: tuple[Any, ...], size: tuple[int, int]) -> dict[str, np.ndarray]:
    kind, position, target, near, far, extent, fov = key
    scene = build_scene()
    cam = camera_view(size)
    sel = cam["covered"]
    lit = np.zeros(sel.shape, dtype=bool)
    lit[sel] = shadow_rays(cam["world"][sel], kind, position, target, scene.corners, scene.object_ranges,
                           skip=cam["tri_id"][sel])
    n_dot_l = np.zeros(sel.shape)
    n_dot_l[sel] = np.einsum("ij,ij->i", cam["normal"][sel],
                             light_direction(kind, position, target, cam["world"][sel]))
    view, proj = light_matrices(kind, position, target, near, far, extent, fov)
    uv, z, _ = light_space(cam["world"][sel], view, proj)
    inside = np.zeros(sel.shape, dtype=bool)
    inside[sel] = np.all((uv >= 0) & (uv <= 1), axis=1) & (z >= near) & (z <= far)
    out = {"lit": lit, "n_dot_l": n_dot_l, "inside": inside}
    for a in out.values():
        a.setflags(write=False)
    return out


def ray_cast(values: Values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """Reference 2 for the check camera: ``lit (h, w)`` bool by shadow rays (Möller–Trumbore),
    ``n_dot_l (h, w)``, and ``inside (h, w)``: the point lies in the light's frustum."""
    return _ray_cast(_light_key(values), tuple(size))


def expected_shadow_map(run: CheckRun) -> np.ndarray:
    """Reference 1 for the check camera: the shadow-map algorithm on the CPU, encoded as ``mask.frag``."""
    v = run.values
    scene = build_scene()
    light = light_of(v)
    view, proj = light.matrices()
    depth = render_shadow_map(scene.positions, scene.triangles, view, proj, int(v.map_size))
    cam = camera_view(tuple(run.size))
    sel = cam["covered"]
    vis = np.ones(sel.shape)
    vis[sel] = shadow_map_visibility(cam["world"][sel], cam["normal"][sel], depth, light.kind, light.position,
                                     light.target, view, proj, light.near, light.far, light.extent,
                                     light.fov, v.bias_constant,
                                     v.bias_slope, int(v.pcf))
    return encode_mask(sel, vis)


BAND_PX = 1
ACNE_MIN_COS = 0.1


def _exact(run: CheckRun) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """The exact mask image, the ray cast, and the pixels next to a shadow boundary."""
    rc = ray_cast(run.values, run.size)
    cam = camera_view(tuple(run.size))
    image = encode_mask(cam["covered"], rc["lit"])
    boundary = edge_mask(cam["covered"] & ~rc["lit"], BAND_PX)
    return image, rc, boundary


def expected_ray_cast(run: CheckRun) -> dict[str, np.ndarray]:
    """The exact mask (shadow rays), ignoring the pixels that touch a shadow boundary (``BAND_PX``:
    there a texel of the map and a pixel of the view disagree by construction) and the points
    outside the light's frustum (the map knows nothing about them)."""
    image, rc, boundary = _exact(run)
    cam = camera_view(tuple(run.size))
    return {"image": image, "ignore": boundary | (cam["covered"] & ~rc["inside"])}


def expected_lit_surfaces(run: CheckRun) -> dict[str, np.ndarray]:
    """The exact mask, compared only on truly lit surfaces facing the light (``N·L > 0.1``), inside
    the light's frustum and off shadow boundaries: there, every pixel read as shadowed is acne."""
    image, rc, boundary = _exact(run)
    region = rc["lit"] & rc["inside"] & (rc["n_dot_l"] > ACNE_MIN_COS) & ~boundary
    return {"image": image, "ignore": ~region}


def expected_cast_shadows(run: CheckRun) -> dict[str, np.ndarray]:
    """The exact mask, compared only where a surface facing the light (``N·L > 0.1``) lies in another
    object's shadow, off shadow boundaries: there, every pixel read as lit is light leaking."""
    image, rc, boundary = _exact(run)
    region = ~rc["lit"] & rc["inside"] & (rc["n_dot_l"] > ACNE_MIN_COS) & ~boundary
    return {"image": image, "ignore": ~region}


# --- the displayed path: the window's frame (scene.frag, inset.frag) against the CPU's picture ----------

OFFSET = (13, 7)  # px: the view sits inside a larger target, as the window's sub-view does


def displayed_frame(run: CheckRun) -> np.ndarray:
    """The demo's own ``render`` (the window's programs and uniforms, no labels) into a view offset by
    ``OFFSET`` inside a larger target (:func:`viewer.render.render_in_view`), ``(h, w, 3)`` uint8, top
    row first."""
    from viewer.render import render_in_view

    return render_in_view(run.ctx, run.demo, run.size, OFFSET)


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU's picture of the same view: the background, every visible point shaded as scene.frag
    (:func:`demos.shadow_mapping.frame.surface_colors`: Lambert times the CPU shadow map's
    visibility), and the inset (the CPU map's texel under each pixel as grey). Ignored: 1 px around
    silhouettes and creases (face label changes) and around shadow boundaries (where a texel or depth
    tie may flip a tap), the frustum's lines and dot (not this demo's shaders), and map pixels whose
    centre falls within 10⁻³ texel of a texel boundary."""
    v = run.values
    w, h = run.size
    cam = camera_view((w, h))
    sel = cam["covered"]
    image = np.empty((h, w, 3))
    image[:] = BACKGROUND
    vis = np.ones((h, w))
    image[sel], vis[sel] = surface_colors(v, cam["world"][sel], cam["normal"][sel], cam["color"][sel])
    view, proj = check_camera((w, h))
    ignore = edge_mask(cam["face"], 1) | edge_mask(np.round(vis * 1000).astype(int), 1) \
        | overlay_mask(v, proj @ view, (w, h))
    side = inset_side(w, h)
    if v.show_map and side >= 16:
        panel, border, (mx, my, _, _) = inset_rects((0, 0, w, h), side)
        for (x, y, rw, rh), colour in ((panel, PANEL), (border, BORDER)):
            image[h - y - rh:h - y, x:x + rw] = colour
            ignore[h - y - rh:h - y, x:x + rw] = False
        j, i = np.mgrid[side - 1:-1:-1, 0:side]  # rows top first; j counted from the bottom
        uv = np.stack([(i.ravel() + 0.5) / side, (j.ravel() + 0.5) / side], axis=1)
        image[h - my - side:h - my, mx:mx + side] = inset_grey(v, uv).reshape(side, side, 3)
        f = uv * int(v.map_size)
        tie = (np.abs(f - np.round(f)) < 1e-3).any(axis=1).reshape(side, side)
        ignore[h - my - side:h - my, mx:mx + side] = tie
    return {"image": image, "ignore": ignore}


SIZE = (160, 120)
SPOT = SPOT_LIGHT
#: the noon sun: the light looks straight down, where look_at's up must be +x (+y is parallel to it)
OVERHEAD = {"light_position": (0.3, 8.0, 0.2), "light_target": (0.3, 0.0, 0.2), "light_near": 4.0}
#: a box that covers only part of the scene: the ground beside it (uv outside [0, 1]²) or beyond its far
#: plane is unknown to the map and counts as lit
SMALL_BOX = {"light_extent": 3.0, "pcf": 0}
NEAR_FAR = {"light_near": 5.5, "light_far": 10.5, "pcf": 0}
PETER_PANNING_BIAS = 0.7  # the artifacts story's step 2
_MASK = {"size": SIZE, "what": "mask"}
_FRAME = {"size": (160, 118), "what": "image"}  # a 47-px inset: few pixel centres on a texel boundary

CHECKS = (
    Check("frame_directional", displayed_frame, expected_frame, ImageClose(2.5 / 255, 0.001),
          "the window's own frame in an offset view: every surface pixel is scene.frag's Lambert term times "
          "the shadow test, the inset inset.frag's grey of the map's texel, both against the CPU's float64 "
          "reference (its own shadow map), off silhouettes and shadow boundaries; measured at most 0.5/255 "
          "everywhere (8-bit rounding); 0.1 % (19 px) is left for ties on other drivers, less than a box "
          "top with a 10 % wrong albedo (44 px)",
          params={}, **_FRAME),
    Check("frame_spot", displayed_frame, expected_frame, ImageClose(2.5 / 255, 0.001),
          "as frame_directional for the spot light: the cone's smoothstep, the perspective map and its "
          "linear depth in the inset", params=SPOT, **_FRAME),
    Check("frame_coarse_map", displayed_frame, expected_frame, ImageClose(2.5 / 255, 0.001),
          "as frame_directional with the aliasing step's 128×128 map and one tap: staircase shadows in the "
          "scene, and texels large enough in the inset that a one-texel shift of its lookup shows",
          params={"map_size": "128", "pcf": 0}, **_FRAME),
    Check("map_directional", "shadow_mask", expected_shadow_map, Agreement(0.998),
          "both sides run the same texel-exact algorithm (texel = floor(uv·res), same bias, 3×3 PCF) on "
          "the same triangles; measured 100 % agreement. 0.2 % (38 px) is left for edge ties and float32 "
          "uv·res rounding across texel boundaries on other drivers; a bias 0.05 off already gives 99.65 %",
          params={}, **_MASK),
    Check("map_spot_pcf5", "shadow_mask", expected_shadow_map, Agreement(0.998),
          "perspective light projection (distances along its rays) with 5×5 PCF and a 512 map: the same "
          "texel-exact algorithm, measured 100 %; a one-texel shift of the lookup gives 97.5 %",
          params=SPOT | {"map_size": "512", "pcf": 2}, **_MASK),
    Check("map_overhead", "shadow_mask", expected_shadow_map, Agreement(0.998),
          "a light straight above (light_up() switches to +x): the same texel-exact algorithm as "
          "map_directional, measured 100 %; with +y as up the light's view is undefined and nothing matches",
          params=OVERHEAD, **_MASK),
    Check("outside_the_light_box", "shadow_mask", expected_shadow_map, Agreement(0.998),
          "a 3-unit box leaves the ground's corners beside the light's frustum (uv outside [0, 1]²): the map "
          "knows nothing there, so both sides count them lit; measured 100 %; a test that reads the map's "
          "clamped edge texels there shadows the far side of the ground",
          params=SMALL_BOX, **_MASK),
    Check("beyond_the_far_plane", "shadow_mask", expected_shadow_map, Agreement(0.998),
          "near 5.5 and far 10.5 cut the ground's far side out of the light's depth range: lit on both "
          "sides (the map holds its far plane there); measured 100 %",
          params=NEAR_FAR, **_MASK),
    Check("exact_directional", "shadow_mask", expected_ray_cast, Agreement(0.99),
          "a 2048 map with the default bias puts shadow edges within a texel (0.006) plus the bias of "
          "the exact ones — less than a pixel of this view — so away from the 1-px boundary band the "
          "shadow map matched the shadow rays on 100 % of pixels; 1 % is left for other drivers",
          params={"map_size": "2048", "pcf": 0}, **_MASK),
    Check("exact_spot", "shadow_mask", expected_ray_cast, Agreement(0.99),
          "as exact_directional for the spot light (perspective map, rays towards the light's position): "
          "measured 99.98 % off the 1-px boundary band",
          params=SPOT | {"map_size": "2048", "pcf": 0}, **_MASK),
    Check("acne_without_bias", "shadow_mask", expected_lit_surfaces, Differs(0.5, 0.2),
          "teaching point: with zero bias the deeper half of each texel's patch shadows itself, so "
          "about half of the truly lit surfaces read as shadowed (measured 51 %); at least 20 %",
          params={"bias_constant": 0.0, "bias_slope": 0.0, "pcf": 0}, **_MASK),
    Check("acne_removed_by_bias", "shadow_mask", expected_lit_surfaces, Agreement(0.995),
          "teaching point: the default slope-scaled bias (0.005 + 1.5 texels · tan θ) removes the acne: "
          "measured 0 acne pixels; at most 0.5 % of truly lit surfaces may still read as shadowed",
          params={"pcf": 0}, **_MASK),
    Check("peter_panning_with_large_bias", "shadow_mask", expected_cast_shadows, Differs(0.5, 0.03),
          "teaching point: a 0.7 constant bias pushes shadows away from their objects, so light leaks "
          "into truly shadowed ground near contacts (measured 6.6 % of cast-shadow pixels at 160×120; "
          "0 % with the default bias); at least 3 %",
          params={"bias_constant": PETER_PANNING_BIAS, "bias_slope": 0.0, "pcf": 0}, **_MASK),
    Check("cast_shadows_kept_by_default_bias", "shadow_mask", expected_cast_shadows, Agreement(0.99),
          "the default bias is small enough that truly shadowed surfaces stay shadowed: measured 100 % "
          "of cast-shadow pixels off the boundary band; 1 % is left for other drivers",
          params={"pcf": 0}, **_MASK),
)
