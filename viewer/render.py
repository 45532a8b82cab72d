"""Offscreen rendering through the one render path: build a :class:`Frame`, call ``demo.render``.

Used by ``cglab shot``, the gallery, the checks and the tests. Time is fixed and the random
randomness comes from the demo's seed parameter, so the same call gives the same pixels.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from viewer.camera import OrbitCamera
from viewer.demo import Demo, Frame
from viewer.gl import GLResources, Target, read_framebuffer, reset_state
from viewer.params import Values
from viewer.shaders import ShaderLibrary


@dataclass
class Instance:
    """A set-up demo with its own GL resources."""

    demo: Demo
    gl: GLResources

    def release(self) -> None:
        self.demo.release()
        self.gl.release_all()


def instantiate(ctx: moderngl.Context, demo_cls: type[Demo], shaders: ShaderLibrary,
                values: Values | None = None) -> Instance:
    """Create and set up a demo; if ``setup`` raises, its partial GL objects are released."""
    gl = GLResources(ctx, shaders)
    demo = demo_cls(gl, values if values is not None else demo_cls.schema.defaults())
    try:
        demo.setup()
    except BaseException:
        gl.release_all()
        raise
    return Instance(demo, gl)


def render_frame(ctx: moderngl.Context, demo: Demo, target: Target, time: float = 0.0,
                 camera: OrbitCamera | None = None, scale: float = 1.0, labels: bool = True) -> np.ndarray:
    """Render one deterministic frame of ``demo`` into ``target`` and read it back (RGB, top-down).

    The pipeline state is reset first (:func:`viewer.gl.reset_state`), as the window does.
    """
    frame = Frame(ctx=ctx, target=target.fbo, size=target.size, time=time,
                  camera=camera if camera is not None else demo.new_camera(), scale=scale, labels=labels)
    reset_state(ctx)
    frame.use()
    target.fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
    demo.render(frame)
    return target.read()


def render_image(ctx: moderngl.Context, demo: Demo, size: tuple[int, int], time: float = 0.0,
                 camera: OrbitCamera | None = None, scale: float = 1.0, labels: bool = True) -> np.ndarray:
    """Render ``demo`` once at ``size`` into a fresh offscreen target; ``(h, w, 3)`` uint8."""
    target = Target(ctx, size)
    try:
        return render_frame(ctx, demo, target, time, camera, scale, labels)
    finally:
        target.release()


def render_in_view(ctx: moderngl.Context, demo: Demo, size: tuple[int, int], offset: tuple[int, int] = (37, 23),
                   camera: OrbitCamera | None = None, labels: bool = False) -> np.ndarray:
    """``demo.render`` exactly as the window calls it: into a ``size`` view at ``offset`` pixels inside a
    larger framebuffer (the window's view never sits at the origin, so a shader that mishandles
    ``gl_FragCoord`` against its view's origin shows here and not in a frame at (0, 0)); returns
    the view, ``(h, w, 3)`` uint8, top row first. ``camera`` defaults to the demo's own. An odd
    offset also moves the 2×2 quads that ``dFdx``/``dFdy`` pair pixels into. The checks of the
    displayed path (issue 11) all draw through here."""
    (ox, oy), (w, h) = offset, size
    whole = render_around_view(ctx, demo, size, offset, camera, labels)
    return np.ascontiguousarray(whole[oy:oy + h, ox:ox + w])


def render_around_view(ctx: moderngl.Context, demo: Demo, size: tuple[int, int], offset: tuple[int, int],
                       camera: OrbitCamera | None = None, labels: bool = False,
                       background: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """:func:`render_in_view`'s whole framebuffer, ``offset`` pixels of ``background`` around the view
    (``(h + 2 oy, w + 2 ox, 3)`` uint8, top row first): what a demo drew outside its view shows there."""
    (ox, oy), (w, h) = offset, size
    target = Target(ctx, (w + 2 * ox, h + 2 * oy))
    try:
        frame = Frame(ctx=ctx, target=target.fbo, size=target.size, labels=labels, viewport=(ox, oy, w, h),
                      camera=camera if camera is not None else demo.new_camera())
        target.fbo.use()
        ctx.scissor = None
        target.fbo.clear(*background, 1.0, depth=1.0)
        reset_state(ctx)
        frame.use()
        demo.render(frame)
        return read_framebuffer(target.fbo, (0, 0, *target.size))
    finally:
        target.release()
