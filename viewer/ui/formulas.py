"""Typeset formulas as GL textures for the notes panel (:mod:`viewer.ui.notes_view` draws them).

:meth:`FormulaImages.image` gives the texture of a formula typeset by :func:`viewer.typeset.typeset`
at the panel's font size, in its text colour (so F2's large theme and every UI scale re-typeset
it). Typesetting runs on a background thread (a large matrix takes ~0.25 s the first time; the
disk cache makes later runs instant); until a formula is ready the panel shows a placeholder,
never the LaTeX source. A formula the typesetter refuses is shown with its error.
"""

from __future__ import annotations

import hashlib
import logging
from concurrent.futures import Future, ThreadPoolExecutor

import moderngl
import numpy as np

from viewer.typeset import Formula, TypesetError, typeset

log = logging.getLogger("cglab.formulas")

MAX_TEXTURES = 600
ASCENT = 0.93  # the UI font's baseline below a line's top, in font sizes (Roboto in imgui's metrics)


class FormulaImages:
    """Formula textures for one window (one GL context)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._specs: dict[str, tuple[str, float, str, bool]] = {}  # key -> (tex, px, colour, display)
        self._jobs: dict[str, Future[Formula]] = {}
        self._textures: dict[str, tuple[moderngl.Texture, tuple[float, float]]] = {}
        self.errors: dict[str, str] = {}  # tex -> message, for formulas the typesetter refused
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="cglab-typeset")
        self.generation = 0  # counts texture uploads and releases: a GL name may come back with new pixels

    def _key(self, tex: str, size_px: float, color: str, display: bool) -> str:
        return hashlib.blake2b(f"{tex}|{size_px:.1f}|{color}|{display}".encode(), digest_size=10).hexdigest()

    def image(self, tex: str, size_px: float, color: str, display: bool) -> tuple[int, tuple[float, float]] | None:
        """``(GL texture name, (w, h) in framebuffer px)`` of the typeset formula, or None while it is
        being typeset (or when it was refused: then ``errors[tex]`` says why)."""
        tex = " ".join(tex.split())
        key = self._key(tex, size_px, color, display)
        if key not in self._textures:
            job = self._jobs.get(key)
            if job is None:
                self._specs[key] = (tex, size_px, color, display)
                job = self._jobs[key] = self._pool.submit(typeset, tex, size_px, color, display)
            if not job.done():
                return None
            try:
                formula = job.result()
            except TypesetError as exc:
                self.errors[tex] = str(exc)
                return None
            except Exception as exc:  # a typesetter bug must not take the panel down
                log.warning("typesetting failed: %s", exc)
                self.errors[tex] = f"{type(exc).__name__}: {exc}"
                return None
            self._upload(key, formula)
        texture, size = self._textures[key]
        return texture.glo, size

    def ready(self) -> bool:
        """True when every formula asked for so far is typeset (or refused)."""
        return all(job.done() for job in self._jobs.values())

    def wait(self, timeout: float = 30.0) -> None:
        """Block until the pending formulas are typeset (tests, screenshots)."""
        for job in list(self._jobs.values()):
            try:
                job.result(timeout)
            except Exception:  # recorded by image()
                pass

    def _upload(self, key: str, formula: Formula) -> None:
        if len(self._textures) >= MAX_TEXTURES:  # a long session at many scales: start afresh
            self.release()
        rgba = formula.rgba
        _, size_px, _, display = self._specs[key]
        if not display:  # imgui_md puts an image's top at the line's top: pad so the baselines meet
            pad = round(ASCENT * size_px - formula.baseline)
            if pad > 0:
                rgba = np.concatenate([np.zeros((pad, rgba.shape[1], 4), np.uint8), rgba])
        h, w = rgba.shape[:2]
        tex = self.ctx.texture((w, h), 4, np.ascontiguousarray(rgba).tobytes())  # row 0 = top = imgui's uv 0
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self._textures[key] = (tex, (float(w), float(h)))
        self.generation += 1

    def release(self) -> None:
        for tex, _ in self._textures.values():
            tex.release()
        self._textures.clear()
        self.generation += 1

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
        self.release()
