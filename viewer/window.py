"""The window: glfw (OpenGL 3.3 core, forward-compatible), a moderngl context on it, and Dear
ImGui's native GLFW + OpenGL3 backends from imgui-bundle (no PyOpenGL, no moderngl-window).

``imgui_bundle`` is imported before ``glfw`` so that the glfw package loads imgui-bundle's own
GLFW library: the backends and this module must talk to the same GLFW.
"""

from __future__ import annotations

import ctypes
import importlib
import os
import time
from typing import Any

import moderngl


class WindowError(RuntimeError):
    """No window could be opened; the message says why and what to try."""


class Window:
    """One glfw window with its moderngl context (``gc_mode="context_gc"``) and imgui context."""

    def __init__(self, size: tuple[int, int] = (1280, 720), title: str = "cglab", fullscreen: bool = False,
                 vsync: bool = True, visible: bool = True, samples: int = 0) -> None:
        from imgui_bundle import imgui, imgui_md  # first: sets PYGLFW_LIBRARY to imgui-bundle's GLFW

        glfw = importlib.import_module("glfw")  # after imgui_bundle, whatever an import sorter thinks
        self.glfw = glfw
        self.imgui = imgui
        self._errors: list[str] = []
        glfw.set_error_callback(lambda code, text: self._errors.append(
            text.decode() if isinstance(text, bytes) else str(text)))
        if not glfw.init():
            raise WindowError(f"glfw could not start ({self._last_error()}); DISPLAY={os.environ.get('DISPLAY')!r}. "
                              "Run under X (or Xvfb: xvfb-run cglab run), or use `cglab shot` headless")
        hints = ((glfw.CONTEXT_VERSION_MAJOR, 3), (glfw.CONTEXT_VERSION_MINOR, 3),
                 (glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE), (glfw.OPENGL_FORWARD_COMPAT, True),
                 (glfw.VISIBLE, bool(visible)), (glfw.SAMPLES, samples), (glfw.SCALE_TO_MONITOR, True))
        for hint, value in hints:
            glfw.window_hint(hint, value)
        self.handle = glfw.create_window(int(size[0]), int(size[1]), title, None, None)
        if not self.handle:
            glfw.terminate()
            raise WindowError(f"no OpenGL 3.3 core window ({self._last_error()}); `cglab doctor` lists what works")
        glfw.make_context_current(self.handle)
        glfw.swap_interval(1 if vsync else 0)
        self.ctx = moderngl.create_context(require=330)
        self.ctx.gc_mode = "context_gc"
        self._windowed = (*glfw.get_window_pos(self.handle), int(size[0]), int(size[1]))
        self.fullscreen = False

        imgui.create_context()
        io = imgui.get_io()
        io.set_ini_filename(None)  # no imgui.ini written into the user's folder
        io.config_error_recovery = True
        io.config_error_recovery_enable_assert = False  # a UI bug is reported, not fatal
        from viewer.ui.theme import assets_dir, symbol_font

        imgui_md.set_assets_folder(assets_dir())
        from viewer.ui.formulas import FormulaImages

        self.formulas = FormulaImages(self.ctx)
        options = imgui_md.MarkdownOptions()
        options.with_latex = False  # formulas are typeset by viewer.typeset (see viewer/ui/notes_view.py)
        fallback = symbol_font()
        if fallback:
            options.font_options.merge_fonts = [fallback]
        imgui_md.initialize_markdown(options)
        address = ctypes.cast(self.handle, ctypes.c_void_p).value
        imgui.backends.glfw_init_for_opengl(address, True)
        imgui.backends.opengl3_init("#version 330 core")
        if fullscreen:
            self.set_fullscreen(True)

    def _last_error(self) -> str:
        return self._errors[-1] if self._errors else "no error text from glfw"

    # --- sizes ---------------------------------------------------------------------------------
    @property
    def size(self) -> tuple[int, int]:
        """Window size in window units (Dear ImGui's coordinates)."""
        return self.glfw.get_window_size(self.handle)

    @property
    def fb_size(self) -> tuple[int, int]:
        """Framebuffer size in pixels (larger than ``size`` on Retina displays)."""
        return self.glfw.get_framebuffer_size(self.handle)

    @property
    def content_scale(self) -> float:
        return float(self.glfw.get_window_content_scale(self.handle)[0])

    @property
    def fb_scale(self) -> float:
        w = max(self.size[0], 1)
        return self.fb_size[0] / w

    # --- frame ---------------------------------------------------------------------------------------
    def poll(self) -> None:
        self.glfw.poll_events()

    def wait(self, timeout: float) -> bool:
        """Sleep until an event (input, resize, expose) or ``timeout`` s; True when an event woke it."""
        t0 = time.perf_counter()
        self.glfw.wait_events_timeout(timeout)
        return time.perf_counter() - t0 < 0.9 * timeout

    def new_frame(self) -> None:
        imgui = self.imgui
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        imgui.new_frame()

    def end_ui(self) -> Any:
        """End the UI frame built since :meth:`new_frame`; returns imgui's draw data (to draw, or to
        compare with the last frame's: :mod:`viewer.ui.reuse`)."""
        self.imgui.render()
        return self.imgui.get_draw_data()

    def draw_ui(self, draw_data: Any, lists: tuple[int, ...] | None = None) -> None:
        """Draw the lists (``lists``: only these of them) over whatever is in the framebuffer. (Caching
        them as a texture and compositing that was tried: on llvmpipe the composite costs as much as
        drawing the lists; keeping the panels' pixels in the back buffer does not: viewer.ui.reuse.)"""
        imgui = self.imgui
        if lists is not None:
            if not lists:
                return
            part = imgui.ImDrawData()
            part.valid = True
            part.display_pos, part.display_size = draw_data.display_pos, draw_data.display_size
            part.framebuffer_scale = draw_data.framebuffer_scale
            for i in lists:
                part.add_draw_list(draw_data.cmd_lists[i])
            draw_data = part
        imgui.backends.opengl3_render_draw_data(draw_data)

    def swap(self) -> None:
        self.glfw.swap_buffers(self.handle)

    @property
    def should_close(self) -> bool:
        return bool(self.glfw.window_should_close(self.handle))

    def request_close(self) -> None:
        self.glfw.set_window_should_close(self.handle, True)

    def set_title(self, title: str) -> None:
        self.glfw.set_window_title(self.handle, title)

    def set_fullscreen(self, on: bool) -> None:
        glfw = self.glfw
        if on == self.fullscreen:
            return
        if on:
            self._windowed = (*glfw.get_window_pos(self.handle), *self.size)
            monitor = glfw.get_window_monitor(self.handle) or glfw.get_primary_monitor()
            mode = glfw.get_video_mode(monitor) if monitor else None
            if monitor is None or mode is None:
                return
            glfw.set_window_monitor(self.handle, monitor, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate)
        else:
            x, y, w, h = self._windowed
            glfw.set_window_monitor(self.handle, None, x, y, w, h, 0)
        self.fullscreen = on

    def toggle_fullscreen(self) -> None:
        self.set_fullscreen(not self.fullscreen)

    def close(self) -> None:
        imgui = self.imgui
        from imgui_bundle import imgui_md

        try:
            imgui_md.de_initialize_markdown()
        except Exception:  # best effort at exit
            pass
        self.formulas.close()
        imgui.backends.opengl3_shutdown()
        imgui.backends.glfw_shutdown()
        imgui.destroy_context()
        self.ctx.release()
        self.glfw.destroy_window(self.handle)
        self.glfw.terminate()

    def __enter__(self) -> Window:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
