"""The GPU sides of the transfer-function demo's checks (named as strings in ``checks.py``): the frame
the window draws, and raw passes of the ray caster with empty-space skipping on and off.

A mixin of :class:`~demos.transfer_function.demo.TransferFunctionDemo`, which provides ``_sync``
(the GL objects for the current values) and ``_cast`` (one pass of ``raycast.frag``).
"""

from __future__ import annotations

import numpy as np

from demos.transfer_function.reference import to_uint8
from demos.transfer_function.scene import check_camera
from viewer.check_run import CheckRun
from viewer.render import render_image

SHOW = ("volume", "skipped_cells")
SHOW_CODE = {"volume": 0, "skipped_cells": 1}  # raycast.frag's u_show
RAW_SKIPPED = 2  # u_show: the skipped-cell count itself into a float target (checks)


class GpuSides:
    """What the checks read from the GPU."""

    def gpu_image(self, run: CheckRun) -> np.ndarray:
        """The ray-cast frame at the check's size, ``(h, w, 3)`` uint8: the window's own render path,
        with labels off (the title's words are no part of the ray caster's picture)."""
        return render_image(run.ctx, self, run.size, labels=False)

    def _raw(self, run: CheckRun, show: int, skipping: bool) -> np.ndarray:
        """One ray-cast pass at the check camera into an RGBA32F target, ``(h, w, 4)`` top row first."""
        self._sync()
        with self.gl.offscreen(run.size, dtype="f4", depth=False) as target:
            self._cast(*check_camera(run.size), target.rect, show, skipping)
            return target.read(components=4)

    def gpu_skip_difference(self, run: CheckRun) -> float:
        """The largest channel difference, in 8-bit steps of [0, 1], between the picture with empty-space
        skipping and without it (same frame otherwise)."""
        on = self._raw(run, SHOW_CODE["volume"], True)[..., :3]
        off = self._raw(run, SHOW_CODE["volume"], False)[..., :3]
        return float(np.max(np.abs(to_uint8(on).astype(int) - to_uint8(off).astype(int)))) / 255.0

    def gpu_skipped_cells(self, run: CheckRun) -> np.ndarray:
        """How many empty macro cells each pixel's ray skipped (with the values' ``skipping``: the heat view
        walks the cells either way), ``(h, w)`` int64."""
        return np.rint(self._raw(run, RAW_SKIPPED, bool(run.values.skipping))[..., 0]).astype(np.int64)

    def gpu_skipped_picture(self, run: CheckRun) -> np.ndarray:
        """The skipped-cells view as the window draws it (``show = skipped_cells``: the heat colour where the
        ray has samples, the background where it has none), ``(h, w, 3)`` in [0, 1]."""
        return self._raw(run, SHOW_CODE["skipped_cells"], bool(run.values.skipping))[..., :3]
