"""What the transfer-function demo's parameters describe: the volume, the transfer-function nodes
in effect, the ray caster's settings (the numbers the GPU's uniforms are set from), and the CPU
image of the same settings through the demo's starting camera.

Shared by the demo (its GL side) and its checks (their CPU side); no GL here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.transfer_function.presets import preset_nodes
from demos.transfer_function.raycast import ray_cast
from demos.transfer_function.reference import CAMERA, REFERENCE_STEP
from demos.transfer_function.volumes import Volume, get_volume
from viewer.camera import OrbitCamera
from viewer.params import Values


def effective_nodes(values: Values) -> tuple[np.ndarray, np.ndarray]:
    """The opacity ``(n, 2)`` and colour ``(m, 4)`` nodes in effect (the preset's, or ``custom``)."""
    return preset_nodes(values.tf_preset, values.opacity_nodes, values.color_nodes, values.volume)


def volume_of(values: Values) -> Volume:
    """The prepared volume the parameters name (cached)."""
    return get_volume(values.volume, values.resolution, values.volume_file if values.volume == "file" else "")


def cast_settings(values: Values) -> dict[str, Any]:
    """Keyword arguments of :func:`ray_cast` (after ``volume, view, projection, size``) — the same
    numbers the GPU's uniforms are set from."""
    vol = volume_of(values)
    bmin, bmax = vol.box()
    opacity, colors = effective_nodes(values)
    return {
        "box_min": bmin, "box_max": bmax, "step": values.step, "opacity_nodes": opacity,
        "color_nodes": colors, "classification": values.classification, "compositing": values.compositing,
        "reconstruction": values.reconstruction, "opacity_correct": values.opacity_correction,
        "reference_step": REFERENCE_STEP, "termination": values.termination, "shading": values.shading,
        "background": values.background, "skipping": values.skipping, "macro_cell": values.macro_cell,
    }


def check_camera(size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The demo's starting camera (:data:`~demos.transfer_function.reference.CAMERA`): ``(view, projection)``
    ``(4, 4)`` float64 for a view of ``size`` pixels."""
    cam = OrbitCamera(**CAMERA)
    return cam.view(), cam.projection(size[0] / size[1])


def cpu_image(values: Values, size: tuple[int, int], as_float: bool = False, **overrides: Any) -> np.ndarray:
    """The numpy ray caster with the demo's default camera and the parameters' settings."""
    view, proj = check_camera(size)
    s = cast_settings(values) | overrides
    return ray_cast(volume_of(values).data, view, proj, size, as_float=as_float, **s)
