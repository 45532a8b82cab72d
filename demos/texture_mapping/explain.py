"""Explain a pixel of the texture-mapping view (lecture sections 4 and 7): the triangle under it, the
screen-space barycentrics ``λ``, the perspective-correct ``λ'`` (or not: affine), the interpolated
``(u, v)``, the texture lookup; for the slide projector the world point, ``q = P_p V_p x``,
``(u, v) = ½ q_xy / q_w + ½`` and the shading; or the inset's texel.

The final colour is the CPU picture of the frame (:mod:`demos.texture_mapping.frame`, as the
displayed-frame checks), at their tolerance (2/255); triangle boundaries, overlay lines and texel
or slide borders are edges.
"""

from __future__ import annotations

import numpy as np

from demos.texture_mapping.frame import frame_pixels, inset_layout
from demos.texture_mapping.scene import matrices, mesh_of, texture_image, uv_range, world_and_clip
from viewer.explain import ExplainStep, Explanation
from viewer.params import Values
from viewer.raster import barycentric, perspective_correct, window_coords

PARTS = ("background", "surface", "inset: the texture in texture space", "inset background")


def _surface_steps(values: Values, size: tuple[int, int], col: int, row: int, f: dict) -> list[ExplainStep]:
    s = f["surface"]
    k = int(s["tri"][0])
    mesh = mesh_of(values)
    world, clip = world_and_clip(values, size)
    t = mesh.triangles[k]
    p = np.array([col + 0.5, size[1] - row - 0.5])
    steps = [ExplainStep("the pixel centre in window coordinates (y up)", r"p = (x + \tfrac{1}{2},\; y + \tfrac{1}{2})",
                         {"p": p})]
    cw = clip[t, 3]
    if (cw > 1e-9).all():
        win = window_coords(clip[t], size)
        lam = barycentric(win[:, 0], win[:, 1], np.array(p[0]), np.array(p[1]))
        steps.append(ExplainStep("the front-most triangle covering p: its corners in the window and their clip w",
                                 r"x_w = \left(\tfrac{x}{w} + 1\right)\tfrac{W}{2},\; y_w = "
                                 r"\left(\tfrac{y}{w} + 1\right)\tfrac{H}{2}",
                                 {"triangle": k, "corners (x_w, y_w)": win[:, :2], "w_i": cw}))
        steps.append(ExplainStep("the barycentric coordinates in the window", r"\lambda_i = A_i / A",
                                 {"lambda": lam}))
        persp = values.interpolation != "affine" or values.scene == "projector"
        if persp:
            lp = perspective_correct(lam, cw)
            steps.append(ExplainStep("perspective-correct weights (GL's smooth)",
                                     r"\lambda'_i = \frac{\lambda_i / w_i}{\sum_j \lambda_j / w_j}", {"lambda'": lp}))
        else:
            lp = lam
            steps.append(ExplainStep("affine interpolation (noperspective): the window's weights as they are",
                                     r"\lambda'_i = \lambda_i", {"lambda'": lp}))
        if values.scene == "projector":
            x = lp @ world[t]
            m = matrices(values, size)
            q = (m["proj_proj"] @ m["proj_view"]) @ np.append(x, 1.0)
            steps.append(ExplainStep("the world point under the pixel", r"x = \sum_i \lambda'_i x_i", {"x": x}))
            steps.append(ExplainStep("through the texture projection matrix (the slide projector's P V)",
                                     r"q = P_p V_p\, x,\quad (u, v) = \tfrac{1}{2}\, q_{xy} / q_w + \tfrac{1}{2}",
                                     {"q": q, "(u, v)": s["uv"][0]}))
        else:
            steps.append(ExplainStep("the interpolated texture coordinates", r"(u, v) = \sum_i \lambda'_i (u_i, v_i)",
                                     {"(u_i, v_i)": mesh.uv[t], "(u, v)": s["uv"][0]}))
    uv = s["uv"][0]
    if values.interpolation == "uv_colour":
        steps.append(ExplainStep("(u, v) shown as colour", r"c = (u / R,\; v / R,\; 0.25)",
                                 {"R": uv_range(values), "c": f["color"][0] if values.scene != "projector" else "-"}))
    else:
        th, tw = texture_image(values).shape[:2]
        xy = uv * np.array([tw, th])
        if values.filter == "linear":
            a = xy - 0.5
            steps.append(ExplainStep(f"GL_LINEAR ({values.wrap}): the four texels whose centres surround uv",
                                     r"c = \sum_{a,b \in \{0,1\}} w_a(\alpha)\, w_b(\beta)\, c[j_0 + b, i_0 + a],\;"
                                     r"\alpha = \mathrm{frac}(u\,w - \tfrac{1}{2})",
                                     {"(i0, j0)": tuple(int(v) for v in np.floor(a)),
                                      "(alpha, beta)": a - np.floor(a)}))
        else:
            steps.append(ExplainStep(f"GL_NEAREST ({values.wrap}): the texel that contains uv",
                                     r"c = c[\lfloor v h \rfloor, \lfloor u w \rfloor]",
                                     {"texel (i, j)": tuple(int(v) for v in np.floor(xy))}))
    if values.scene == "projector":
        lit = bool(s["lit"][0])
        steps.append(ExplainStep("lit by the slide only in front of the projector and inside [0, 1]²",
                                 r"q_w > 0,\; 0 \le u, v \le 1", {"q_w": float(s["q_w"][0]), "lit": lit}))
        steps.append(ExplainStep("shaded by the face's normal (so that faces read apart)",
                                 r"s = 0.55 + 0.45\,|N \cdot L|,\quad c = (\text{lit} ? c_{tex} : c_{unlit})\, s",
                                 {"N": s["normal"][0], "s": float(s["shade"][0])}))
    return steps


def explain_pixel(values: Values, pixel: tuple[int, int], size: tuple[int, int],
                  drawn: dict | None = None) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    col, row = int(pixel[0]), int(pixel[1])
    f = frame_pixels(values, size, np.array([col]), np.array([row]), drawn=drawn)
    part = int(f["part"][0])
    value = f["color"][0]
    steps = [ExplainStep("what the pixel shows", "", {"part": PARTS[part]})]
    if part == 1:
        steps += _surface_steps(values, size, col, row, f)
    elif part == 2:
        lay = inset_layout(size, uv_range(values), drawn)
        rx, ry, side, _ = lay["rect"]
        uv = -lay["pad"] + (np.array([col + 0.5, size[1] - row - 0.5]) - [rx, ry]) / side * (lay["R"] + 2 * lay["pad"])
        steps.append(ExplainStep("the inset maps [-pad, R + pad]² onto its square; the texture at (u, v), dimmed",
                                 r"c = 0.55\; \mathrm{texture}(u, v)", {"(u, v)": uv, "c": value}))
    else:
        steps.append(ExplainStep("no triangle covers the pixel" if part == 0 else "the inset's panel", "",
                                 {"RGB": value}))
    steps.append(ExplainStep("the colour the pixel shows", "", {"RGB": value}))
    return Explanation((col, row), tuple(steps), value, tolerance=float(f["tol"][0]), edge=bool(f["edge"][0]),
                       overlays=(("point", (col + 0.5, row + 0.5)),))
