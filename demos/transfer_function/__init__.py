"""Volume rendering (lecture section 8): GPU ray casting with an editable transfer function.

The frog's labelled scan (shipped with pyvista), the Marschner–Lobb test signal, a synthetic
field or a user's file is ray cast through a 3D texture: ray–box entry and exit (slab
method), fixed steps, trilinear or nearest reconstruction, pre- or post-interpolative
classification, opacity correction, front-to-back (with early ray termination) or
back-to-front compositing, optional gradient shading, and empty-space skipping over a min–max
macro-cell grid walked by 3D-DDA (``show = skipped_cells`` maps what each ray skipped). The inset
edits the transfer function over the volume's histogram; ``explain`` works one pixel's ray.

CPU reference (plain numpy, importable without a GL context or any heavy import):
:func:`transfer_function`, :func:`composite_front_to_back`, :func:`composite_back_to_front`,
:func:`opacity_correction` (``reference``); :func:`sample_trilinear`, :func:`sample_nearest`,
:func:`ray_box`, :func:`ray_cast`, :func:`skip_counts` (``raycast``); :func:`minmax_grid`,
:func:`empty_cells`, :func:`macro_walk` (``skipping``); volumes: :func:`marschner_lobb`, :func:`load_volume`.
"""

from demos.transfer_function.demo import DEMO, TransferFunctionDemo
from demos.transfer_function.raycast import (
    generate_rays,
    gradient,
    ray_box,
    ray_cast,
    sample_nearest,
    sample_trilinear,
    shade,
    skip_counts,
)
from demos.transfer_function.reference import (
    REFERENCE_STEP,
    classify_voxels,
    composite_back_to_front,
    composite_front_to_back,
    opacity_correction,
    piecewise_linear,
    tf_lut,
    transfer_function,
    value_histogram,
)
from demos.transfer_function.scene import cast_settings, cpu_image
from demos.transfer_function.skipping import empty_cells, macro_walk, max_opacity, minmax_grid
from demos.transfer_function.volumes import (
    MAX_VOXELS,
    Volume,
    VolumeError,
    get_volume,
    load_volume,
    marschner_lobb,
    marschner_lobb_volume,
    synthetic_field,
)

__all__ = [
    "DEMO", "MAX_VOXELS", "REFERENCE_STEP", "TransferFunctionDemo", "Volume", "VolumeError", "cast_settings",
    "classify_voxels", "composite_back_to_front", "composite_front_to_back", "cpu_image", "empty_cells",
    "generate_rays", "get_volume", "gradient", "load_volume", "macro_walk", "marschner_lobb",
    "marschner_lobb_volume", "max_opacity", "minmax_grid", "opacity_correction", "piecewise_linear", "ray_box",
    "ray_cast", "sample_nearest", "sample_trilinear", "shade", "skip_counts", "synthetic_field", "tf_lut",
    "transfer_function", "value_histogram",
]
