"""The transforms demo's declared checks.

GPU sides (names of :class:`TransformsDemo` methods) run the window's own vertex shader
(``transforms/surface.vert``, its matrices built in GLSL from the parameters): captured by
transform feedback (positions, normals, tangents), or drawn into an offscreen target with the
window's program and uniforms. CPU sides are :mod:`demos.transforms.reference` through
:mod:`demos.transforms.scene`, and :mod:`viewer.raster` for the pixels.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.transforms import reference as ref
from demos.transforms import scene
from viewer.check_run import CheckRun
from viewer.checks import Check, Differs, ImageClose, MaxRelativeError, ScalarAtLeast, ScalarAtMost
from viewer.compare import edge_mask
from viewer.raster import rasterize

BASIS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
INTERP_TIMES = (0.0, 0.25, 0.5, 0.75, 1.0)
PIXEL_SIZE = (320, 240)  # the home camera sees the F small: 816-1723 covered pixels (sphere 4413) here


def mesh_of(values: Any) -> scene.Mesh:
    return scene.uv_sphere() if scene.mesh_for(values.mode) == "sphere" else scene.letter_f()


def check_rows(values: Any) -> np.ndarray:
    """Capture input ``(4 + n, 12)``: the origin and the unit points ``e_x, e_y, e_z`` (their images
    are M's columns), then the mode's mesh."""
    basis = np.hstack([BASIS, np.tile([0, 0, 1, 1, 0, 0, 1, 1, 1], (4, 1))])
    return np.vstack([basis, mesh_of(values).rows()]).astype(np.float64)


def check_times(values: Any) -> tuple[float, ...]:
    """The interpolation parameters a capture runs at (several in the interpolate mode)."""
    return (*INTERP_TIMES, float(values.t)) if values.mode == "interpolate" else (float(values.t),)


def world_and_normals(captured: np.ndarray) -> np.ndarray:
    """``(n, 6)``: captured world positions and unit normals (the shader normalises per pixel)."""
    n = captured[:, 3:6]
    return np.hstack([captured[:, :3], n / np.linalg.norm(n, axis=-1, keepdims=True)])


def matrix_from_capture(captured: np.ndarray) -> np.ndarray:
    """M from the images of the origin and the unit points: column j = M e_j − M 0, column 3 = M 0."""
    M = np.eye(4)
    M[:3, 3] = captured[0, :3]
    M[:3, :3] = (captured[1:4, :3] - captured[0, :3]).T
    return M


def perpendicular_rows() -> np.ndarray:
    """The sphere's vertices twice: with the tangent along the parallel, then along the meridian."""
    mesh = scene.uv_sphere()
    rows = mesh.rows().astype(np.float64)
    other = rows.copy()
    other[:, 6:9] = scene.sphere_check_tangents(mesh)
    return np.vstack([rows, other])


def _expected_view(run: CheckRun, view: int) -> np.ndarray:
    v = run.values
    rows = check_rows(v)
    out = []
    for t in check_times(v):
        M = scene.model_matrix(v, view, t)
        N = ref.normal_matrix(M) if not (v.mode == "normals" and view == 1) else M[:3, :3]
        n = rows[:, 3:6] @ N.T
        out.append(np.hstack([ref.transform_points(M, rows[:, :3]), n / np.linalg.norm(n, axis=-1, keepdims=True)]))
    return np.vstack(out)


def expected_view0(run: CheckRun) -> np.ndarray:
    """CPU world positions and unit normals of view 0 (M from the reference, N = (M⁻¹)ᵀ)."""
    return _expected_view(run, 0)


def expected_view1(run: CheckRun) -> np.ndarray:
    return _expected_view(run, 1)


def expected_angles(run: CheckRun) -> np.ndarray:
    """The parameters' (θz, θy, θx) in radians (cases stay inside euler_zyx's ranges)."""
    v = run.values
    return np.radians([v.theta_z, v.theta_y, v.theta_x])


def expected_locked_angles(run: CheckRun) -> np.ndarray:
    """At θy = ±90° the convention: θx = 0 and θz carries θz ∓ θx."""
    v = run.values
    z = v.theta_z - v.theta_x if v.theta_y > 0 else v.theta_z + v.theta_x
    return np.radians([z, v.theta_y, 0.0])


def nothing(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


# --- pixels ----------------------------------------------------------------------------------

def _raster(run: CheckRun, view: int, correct_normals: bool = False) -> dict[str, np.ndarray]:
    """CPU image of ``view``'s object from the check camera: clip = VP · M · p by the reference,
    :func:`viewer.raster.rasterize` (perspective-correct normals and colours), Lambert per pixel."""
    v = run.values
    mesh = mesh_of(v)
    M = scene.model_matrix(v, view)
    N = ref.normal_matrix(M) if correct_normals else scene.normal_transform(v, view)
    cam = scene.check_camera()
    w, h = run.size
    vp = cam.projection(w / h) @ cam.view()
    world = ref.transform_points(M, mesh.positions)
    clip = np.hstack([world, np.ones((len(world), 1))]) @ vp.T
    r = rasterize(clip, mesh.triangles, run.size, {"normal": mesh.normals @ N.T, "color": mesh.colors})
    img = np.empty((h, w, 3))
    img[:] = scene.BACKGROUND
    cov = r.covered
    img[cov] = scene.shade(r.attrs["color"][cov], r.attrs["normal"][cov])
    if scene.mesh_for(v.mode) == "letter":  # flat faces: colour jumps where the face direction changes
        _, face = np.unique(mesh.normals[::3].round(6), axis=0, return_inverse=True)
        labels = np.where(r.tri_id >= 0, face.reshape(-1)[np.maximum(r.tri_id, 0)], -1)
    else:  # smooth: only the silhouette is an edge
        labels = cov.astype(np.int8)
    return {"image": img, "edge": edge_mask(labels), "covered": cov}


def expected_pixels0(run: CheckRun) -> dict[str, np.ndarray]:
    return _raster(run, 0)


def expected_pixels1(run: CheckRun) -> dict[str, np.ndarray]:
    return _raster(run, 1)


def expected_correct_pixels1(run: CheckRun) -> dict[str, np.ndarray]:
    """View 1's geometry shaded with the *correct* normals (the normal matrix), covered pixels only."""
    out = _raster(run, 1, correct_normals=True)
    return {"image": out["image"], "ignore": ~out["covered"]}


def expected_displayed(run: CheckRun) -> dict[str, np.ndarray]:
    """Every view of the frame on the CPU (:func:`demos.transforms.explain.view_picture`: the object,
    the axis-angle ghost, the reference's matrices, the check camera), laid out as ``displayed_views``;
    face and silhouette boundaries and every pixel an overlay may cover are edges."""
    from demos.transforms.explain import view_picture

    v = run.values
    rects = scene.split((0, 0, *run.size), scene.view_count(v.mode))
    pics = [view_picture(v, k, scene.check_camera(), (r[2], r[3]), run.size[1] / 540) for k, r in enumerate(rects)]
    stack = np.hstack if len(pics) == 1 or rects[0][3] == rects[1][3] else np.vstack
    return {"image": stack([p["image"] for p in pics]), "edge": stack([p["edge"] for p in pics])}


# --- the declarations -------------------------------------------------------------------------

CASES: dict[str, dict[str, Any]] = {
    "order": {"mode": "order"},
    "order_steep": {"mode": "order", "theta_z": -70.0, "theta_y": 50.0, "theta_x": 10.0,
                    "translate": (-1.0, 1.5, 2.0), "scale": (0.6, 2.2, 1.4)},
    "euler": {"mode": "euler"},
    "euler_tilted": {"mode": "euler", "theta_z": -150.0, "theta_y": -70.0, "theta_x": 120.0},
    "axis_angle": {"mode": "axis_angle"},
    "axis_angle_z": {"mode": "axis_angle", "axis": (0.0, 0.0, -0.5), "angle": -250.0},
    "interpolate": {"mode": "interpolate"},
    "interpolate_long_way": {"mode": "interpolate", "from_angles": (100.0, 0.0, 0.0),
                             "to_angles": (-100.0, 0.0, 0.0), "t": 0.3},  # q_a·q_b < 0: slerp negates q_b
    "normals": {"mode": "normals"},
}
TWO_VIEWS = {"order", "order_steep", "interpolate", "interpolate_long_way", "normals"}

WHY_CAPTURE = ("the GLSL matrices (float32, ~1e-7 relative rounding per operation, a few dozen operations "
               "for a product of three rotations or a slerp) against float64: measured 5e-8 to 4e-7; 1e-5 "
               "leaves that room (acos instead of the half-angle atan in slerp measured 1.5e-5 here) and "
               "catches any wrong entry, sign or order (those are off by O(1))")
WHY_PIXELS = ("the window's program against viewer.raster with the reference's matrices: measured every pixel "
              "within 0.5/255 (8-bit rounding of the same value), edges too; 2/255 is DESIGN's interior "
              "tolerance for float32 against float64 lighting, at most 0.1 % over; pixels next to a face or "
              "silhouette edge are not counted (another driver may resolve centre ties otherwise); a wrong "
              "matrix moves the F by many pixels and fails on a large share")

CAPTURE_CHECKS = tuple(
    Check(f"matrix_{case}_view{k}", f"capture_view{k}", (expected_view0, expected_view1)[k],
          MaxRelativeError(1e-5), WHY_CAPTURE, params=p, size=(32, 32), what="buffer")
    for case, p in CASES.items() for k in ((0, 1) if case in TWO_VIEWS else (0,))
)
PIXEL_CHECKS = tuple(
    Check(f"pixels_{case}_view{k}", f"pixels_view{k}", (expected_pixels0, expected_pixels1)[k],
          ImageClose(tol=2 / 255, max_fraction=0.001), WHY_PIXELS, params=CASES[case], size=PIXEL_SIZE)
    for case, ks in (("order", (0, 1)), ("euler_tilted", (0,)), ("axis_angle", (0,)), ("interpolate", (0, 1)),
                     ("normals", (0, 1)))
    for k in ks
)
EULER_CHECKS = (
    Check("euler_round_trip", "euler_of_gpu_matrix", expected_angles, MaxRelativeError(1e-5, scale=1.0),
          "the GLSL R = Rz Ry Rx decomposed by the CPU's euler_zyx gives back the parameters, in radians: "
          "float32 entries (~1e-7) through asin/atan2 amplify by 1/cos θy ≈ 1.9 at θy = 58°, so 1e-5 rad is "
          "ample; a wrong angle or order is off by tenths",
          params={"mode": "euler", "theta_z": 35.0, "theta_y": -58.0, "theta_x": 160.0}, size=(32, 32), what="buffer"),
    Check("euler_gimbal_lock_plus90", "euler_of_gpu_matrix", expected_locked_angles,
          MaxRelativeError(1e-5, scale=1.0),
          "at θy = +90° the float32 matrix has cos θy ≈ 4e-8 < GIMBAL_EPS, so the decomposition takes the lock "
          "branch: θx = 0 and θz = θz − θx within float32 rounding (1e-5 rad)",
          params={"mode": "euler", "theta_z": 30.0, "theta_y": 90.0, "theta_x": 75.0}, size=(32, 32), what="buffer"),
    Check("euler_gimbal_lock_minus90", "euler_of_gpu_matrix", expected_locked_angles,
          MaxRelativeError(1e-5, scale=1.0),
          "at θy = −90° only θz + θx is defined: θx = 0 and θz = θz + θx within float32 rounding (1e-5 rad)",
          params={"mode": "euler", "theta_z": -40.0, "theta_y": -90.0, "theta_x": 25.0}, size=(32, 32),
          what="buffer"),
)
NORMAL_CHECKS = (
    Check("normal_matrix_keeps_normals_perpendicular", "max_cos_view0", nothing, ScalarAtMost(1e-5),
          "largest |cos| between GPU normals by (M⁻¹)ᵀ and GPU tangents by M over the stretched sphere: 0 "
          "exactly in float64, float32 rounding of inverse() and the products leaves ~1e-7; 1e-5 is far below "
          "the tilt a wrong matrix makes (tenths)", params=CASES["normals"], size=(32, 32), what="scalar"),
    Check("normals_by_m_are_not_perpendicular", "max_cos_view1", nothing, ScalarAtLeast(0.3),
          "teaching point: with S = (2.2, 0.5, 1) the normals by M itself lean off the surface, |cos| up to "
          "0.90 with its tangents (measured); 0.3 fails only if the mistake stopped showing",
          params=CASES["normals"], size=(32, 32), what="scalar"),
    Check("normals_by_m_shade_wrongly", "pixels_view1", expected_correct_pixels1, Differs(tol=0.04, min_fraction=0.3),
          "teaching point: the window's wrong-normal view against the CPU shading with the correct normals "
          "differs by more than 0.04 on 0.90 of the covered pixels (measured); at least 0.3 means the picture "
          "shows the mistake, not a few edge pixels", params=CASES["normals"], size=PIXEL_SIZE),
)
WHY_DISPLAYED = ("the frame the window shows (every view, overlays drawn, in an offset sub-view) against the "
                 "CPU pictures of the explanations: as the pixel checks, interiors within 8-bit rounding; "
                 "boundaries and every pixel an overlay (grid, axes, frames, rings, paths, normals) may cover "
                 "are not counted")
DISPLAYED_CHECKS = tuple(
    Check(f"displayed_{case}", "displayed_views", expected_displayed, ImageClose(tol=2 / 255, max_fraction=0.001),
          WHY_DISPLAYED, params=CASES[case], size=size)
    for case, size in (("order", (480, 320)), ("euler_tilted", (480, 320)), ("axis_angle", (480, 320)),
                       ("interpolate_long_way", (480, 320)), ("normals", (480, 320)), ("order_steep", (240, 400)))
)
CHECKS: tuple[Check, ...] = (*CAPTURE_CHECKS, *PIXEL_CHECKS, *EULER_CHECKS, *NORMAL_CHECKS, *DISPLAYED_CHECKS)
