"""The texture-mapping demo's declared checks and their CPU sides.

GPU sides (``TextureMappingDemo.uv_image`` / ``textured_image``) interpolate in GLSL from the
parameters. CPU sides read only ``run.values`` and ``run.size``: the shared rasteriser
(:func:`viewer.raster.rasterize`) with ``perspective_correct=True/False``, the texture projection
matrix (:func:`projective_uv`) and GL-exact bilinear sampling (:func:`sample_bilinear`).
Pixels within one pixel of a triangle-id change (silhouettes, the quad's diagonal) are left out:
there a tie or a sub-pixel shift picks another triangle by construction.
"""

from __future__ import annotations

import numpy as np

from demos.texture_mapping import reference as ref
from demos.texture_mapping.frame import frame_image
from demos.texture_mapping.scene import matrices, mesh_of, texture_image, world_and_clip
from viewer.check_run import CheckRun
from viewer.checks import Check, Differs, ImageClose
from viewer.compare import edge_mask
from viewer.raster import rasterize
from viewer.textures import sample_bilinear, sample_nearest


def cpu_uv(run: CheckRun, perspective_correct: bool | None = None) -> dict[str, np.ndarray]:
    """CPU ``uv (h, w, 2)`` float64 with ``covered`` and ``edge`` masks for the run's parameters.

    Vertex uv: :func:`texture_coordinates` (perspective-correct unless ``interpolation=affine``, or
    as forced). Projector: world positions interpolated perspective-correctly, then
    :func:`projective_uv`.
    """
    v = run.values
    size = tuple(run.size)
    world, clip = world_and_clip(v, size)
    mesh = mesh_of(v)
    if v.scene == "projector":
        r = rasterize(clip, mesh.triangles, size, {"world": world}, perspective_correct=True)
        m = matrices(v, size)
        uv = np.zeros((*r.covered.shape, 2))
        uv[r.covered], _ = ref.projective_uv(r.attrs["world"][r.covered], m["proj_view"], m["proj_proj"])
        covered, tri_id = r.covered, r.tri_id
    else:
        pc = v.interpolation != "affine" if perspective_correct is None else perspective_correct
        t = ref.texture_coordinates(clip, mesh.triangles, mesh.uv, size, perspective_correct=pc)
        uv, covered, tri_id = t["uv"], t["covered"], t["tri_id"]
    return {"image": uv, "covered": covered, "edge": edge_mask(tri_id, 1)}


def expected_uv(run: CheckRun) -> dict[str, np.ndarray]:
    """The interpolation the parameters ask for."""
    return cpu_uv(run)


def expected_affine_uv(run: CheckRun) -> dict[str, np.ndarray]:
    """Affine uv (``Σ λ_i u_i``), compared on interior covered pixels (for the Differs teaching check)."""
    out = cpu_uv(run, perspective_correct=False)
    return {"image": out["image"], "ignore": ~out["covered"] | out["edge"]}


def expected_texture(run: CheckRun) -> dict[str, np.ndarray]:
    """The textured image: ``sample_bilinear`` (or ``sample_nearest``) of the texture at the CPU uv,
    ``(h, w, 3)`` float64 in [0, 1], black background."""
    out = cpu_uv(run)
    tex = texture_image(run.values).astype(np.float64) / 255.0
    sample = sample_bilinear if run.values.filter == "linear" else sample_nearest
    img = np.zeros((*out["covered"].shape, 3))
    img[out["covered"]] = sample(tex, out["image"][out["covered"]])
    return {"image": img, "covered": out["covered"], "edge": out["edge"]}


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The whole frame on the CPU (labels off): the surface, the probe, the projector's frustum, the inset."""
    return frame_image(run.values, run.size)


SIZE = (160, 120)
FRAME = {"size": (240, 160), "what": "image"}
PROJECTOR_VIEW = {"scene": "projector", "cam_yaw": -25.0, "cam_pitch": 28.0, "cam_distance": 6.5}
_FRAME_WHY = ("the frame the window draws (render(), labels off) into a view offset by (29, 17) in a larger "
              "framebuffer, against the CPU picture of every pixel (demos/texture_mapping/frame.py): 2/255 for "
              "GL_LINEAR's 8-bit weights; triangle boundaries, overlay lines and dots, texel and slide borders "
              "are left out; ")
UV = {"size": SIZE, "what": "image"}
TILTED = {"scene": "quad", "tilt": 60.0, "repeat": 2}

CHECKS: tuple[Check, ...] = (
    Check("uv_perspective_quad", "uv_image", expected_uv, ImageClose(1e-4, 0.0),
          "GPU smooth uv vs the rasteriser's λ' = (λ/w)/Σλ/w on the 60°-tilted quad (uv in [0, 2]); "
          "measured max interior error 6.8e-7 (float32); 1e-4 uv is far below the 91 % of pixels a "
          "noperspective v_uv puts over it",
          params=TILTED, **UV),
    Check("uv_affine_quad", "uv_image", expected_uv, ImageClose(1e-4, 0.0),
          "GPU noperspective uv vs the rasteriser's screen-space λ on the tilted quad: measured max "
          "2.9e-7; a smooth qualifier instead puts 91 % of interior pixels over 1e-4",
          params=TILTED | {"interpolation": "affine"}, **UV),
    Check("uv_perspective_sphere", "uv_image", expected_uv, ImageClose(1e-4, 0.0),
          "perspective-correct uv over the 24-segment sphere (many small triangles at varying depth): "
          "measured max 4.1e-7; noperspective puts 53 % of pixels over 1e-4",
          params={"scene": "sphere", "cam_pitch": 30.0}, **UV),
    Check("affine_differs_when_tilted", "uv_image", expected_affine_uv, Differs(0.01, 0.3),
          "teaching point: on the tilted quad perspective-correct and affine uv differ by more than 0.01 "
          "on 100 % of interior pixels (median 0.25, max 0.34 in uv); at least 30 %. With noperspective "
          "v_uv on the GPU the share is 0",
          params=TILTED, **UV),
    Check("affine_agrees_when_facing", "uv_image", expected_affine_uv, ImageClose(1e-4, 0.0),
          "facing the camera every w_i is equal, so λ' = λ: perspective-correct GPU uv equals the CPU "
          "affine uv: measured max 2.8e-7, so 1e-4 on every interior pixel",
          params={"scene": "quad", "tilt": 0.0, "repeat": 2}, **UV),
    Check("textured_quad", "textured_image", expected_texture, ImageClose(2 / 255, 0.0),
          "GL_LINEAR without mipmaps is exactly defined (texel centres, REPEAT): measured max interior "
          "error 0.9/255 (llvmpipe's 8-bit filter weights); wrong interpolation gives 72 % of pixels "
          "over 2/255, uv swapped in the lookup 43 %",
          params=TILTED | {"filter": "linear"}, **UV),
    Check("textured_cube_nearest", "textured_image", expected_texture, ImageClose(2 / 255, 0.0),
          "GL_NEAREST on the cube: measured identical on every interior pixel (texel boundaries are "
          "not hit at float32 precision here); noperspective gives 54 % over 2/255, swapped uv 38 %",
          params={"scene": "cube", "filter": "nearest", "cam_pitch": 25.0, "cam_distance": 3.4}, **UV),
    Check("frame_quad", "gpu_frame", expected_frame, ImageClose(2 / 255, 0.001),
          _FRAME_WHY + "default view: the tilted quad and the inset's texture dimmed to 0.55 (measured 0 pixels "
          "over; the inset's texture as bgr puts 5.8 % over, dimmed to 0.6 instead 5.9 %)", **FRAME),
    Check("frame_projector", "gpu_frame", expected_frame, ImageClose(2 / 255, 0.001),
          _FRAME_WHY + "the slide projector: lit where q_w > 0 and (u, v) in [0, 1]², else the unlit grey, both "
          "shaded by the face's normal (measured 0 over; lit colour 10 % brighter puts 4.4 % over, the unlit "
          "green 0.187 12.6 %, the shade's slope 10 % steeper 6.9 %, the face normal from world.zyx 11.4 %)",
          params=PROJECTOR_VIEW, **FRAME),
    Check("frame_uv_colour", "gpu_frame", expected_frame, ImageClose(2 / 255, 0.001),
          _FRAME_WHY + "(u, v)/R as red and green on the cube (measured 0 over; blue 0.3 instead of 0.25 puts "
          "21.6 % over)", params={"scene": "cube", "interpolation": "uv_colour", "cam_pitch": 25.0,
                                  "cam_distance": 3.4}, **FRAME),
    Check("projective_uv", "uv_image", expected_uv, ImageClose(1e-4, 0.0),
          "the slide projector's (u, v) = ½ q_xy/q_w + ½ per fragment vs projective_uv of the CPU's "
          "interpolated world points: measured max 7.9e-7; dropping the division by q_w gives 61 % over 1e-4",
          params={"scene": "projector", "cam_yaw": -25.0, "cam_pitch": 28.0, "cam_distance": 6.5}, **UV),
)
