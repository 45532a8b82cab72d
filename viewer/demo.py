"""The demo protocol: metadata, parameters, stories, checks, and the :class:`Frame` it draws into.

One code path: the window, the headless ``shot`` command, the checks and the tests all hand a
demo a :class:`Frame`; a demo never creates a window or a context.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import moderngl
import numpy as np

from viewer.camera import OrbitCamera
from viewer.gl import GLResources, clip
from viewer.params import Schema, Values

if TYPE_CHECKING:
    from viewer.checks import Check


Updates = dict[str, Any]  # what an input hook returns: parameter name -> new value


@dataclass
class Frame:
    """Everything a demo needs to draw one frame.

    ``target`` is the framebuffer to draw into (the window's or an offscreen FBO), ``size`` its
    pixel size ``(w, h)`` and ``viewport`` the demo's area in it (``rect``); ``time`` is in
    seconds and fixed by the harness for screenshots; ``camera`` is the session's orbit camera;
    ``scale`` and ``labels`` drive :class:`viewer.labels.Labels` (the words drawn into the picture).
    Input reaches a demo through its hooks (``mouse_press``...), never through the frame;
    randomness comes from a seed parameter, so a frame is a pure function of the values.
    """

    ctx: moderngl.Context
    target: moderngl.Framebuffer
    size: tuple[int, int]
    time: float = 0.0
    camera: OrbitCamera = field(default_factory=OrbitCamera)
    scale: float = 1.0  # text and line sizes for labels (cglab shot --scale 2, --ui-scale)
    labels: bool = True  # titles, axes, legends and colour bars (off: --no-labels, bare pixels)
    budget: float = 1.0  # the largest render scale the window allows now (< 1 while the user drags; 1 headless)
    viewport: tuple[int, int, int, int] | None = None  # x, y, w, h inside target; None = all

    @property
    def aspect(self) -> float:
        w, h = self.view_size
        return w / max(h, 1)

    @property
    def rect(self) -> tuple[int, int, int, int]:
        """The demo's area in ``target`` as ``(x, y, w, h)``, GL's bottom-left origin."""
        return tuple(self.viewport) if self.viewport else (0, 0, *self.size)

    @property
    def view_size(self) -> tuple[int, int]:
        return (self.viewport[2], self.viewport[3]) if self.viewport else self.size

    def use(self) -> None:
        """Bind the target and set the viewport and the scissor to this frame's area: a demo draws
        inside its view only (it narrows the scissor with :func:`viewer.gl.clip`, never widens it)."""
        self.target.use()
        self.ctx.viewport = self.ctx.scissor = self.rect

    def clear(self, rect: tuple[int, int, int, int], color: tuple[float, float, float]) -> None:
        """Clear ``rect`` (x, y, w, h; GL's bottom-left origin) of the target to ``color`` and depth 1,
        and leave the viewport there (panels, insets, side-by-side views)."""
        self.ctx.viewport = rect
        previous = clip(self.ctx, rect)
        self.target.clear(*color, 1.0, depth=1.0, viewport=self.ctx.scissor)
        self.ctx.scissor = previous


@dataclass(frozen=True)
class Step:
    """One step of a story: a caption and the parameter values it sets on top of the defaults.

    Steps are self-contained: step k shows defaults + ``params`` of step k, whatever came before.
    """

    caption: str
    params: dict[str, Any] = field(default_factory=dict)
    camera: dict[str, Any] | None = None


@dataclass(frozen=True)
class Story:
    """A lecture story: an ordered list of steps a lecturer pages through."""

    title: str
    steps: tuple[Step, ...]


class Demo:
    """Base class of every demo. Subclasses set the class attributes and implement ``render``.

    Lifecycle: ``__init__(gl, values)`` (cheap), ``setup()`` (create GL objects through
    ``self.gl``), ``render(frame)`` every frame, ``release()`` when swapped out. Parameter values
    live in ``self.values``; the framework changes them between frames and calls
    ``changed(names)`` so a demo can rebuild what depends on them.
    """

    id: ClassVar[str] = ""
    title: ClassVar[str] = ""
    section: ClassVar[str] = ""  # the lecture section, e.g. "4. Projection-based graphics"
    topics: ClassVar[tuple[str, ...]] = ()
    notes: ClassVar[str] = ""  # markdown with the lecture's formulas
    schema: ClassVar[Schema] = Schema(())
    stories: ClassVar[dict[str, Story]] = {}
    checks: ClassVar[tuple[Check, ...]] = ()
    uses_camera: ClassVar[bool] = False
    camera_defaults: ClassVar[dict[str, Any]] = {}
    default_size: ClassVar[tuple[int, int]] = (960, 540)

    def __init__(self, gl: GLResources, values: Values | None = None) -> None:
        self.gl = gl
        self.ctx = gl.ctx
        self.values = values if values is not None else self.schema.defaults()

    @classmethod
    def validate(cls, values: Values) -> None:
        """Raise ``ParamError`` for combinations the ranges alone cannot rule out (near ≥ far)."""

    # --- lifecycle -------------------------------------------------------------------------
    def setup(self) -> None:
        """Create GL objects (programs from ``shaders/<id>/``, buffers, textures)."""

    def render(self, frame: Frame) -> None:
        raise NotImplementedError

    def changed(self, names: set[str]) -> None:
        """Called after parameters in ``names`` changed (from the UI, a preset or a story)."""

    def pending(self) -> bool:
        """True while the demo has more to draw with no input (progressive refinement, an animation):
        the window keeps drawing frames; otherwise it sleeps until something happens."""
        return False

    def release(self) -> None:
        self.gl.release_all()

    # --- input (coordinates in pixels of the demo's view, origin top-left) -----------------
    # Hooks never write ``self.values`` (they are locked while a hook runs): they *return* the
    # parameter updates, ``{"sites": pts}``, and the session applies them (validation, ``changed``,
    # the reference view, the panel). ``None`` means "not mine" (the camera may take the event);
    # ``{}`` means "mine, nothing changed" (e.g. a press that starts a drag).
    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """A button went down at ``(x, y)`` in a view of ``size`` pixels; return updates or ``None``."""
        return None

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        return None

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        return None

    def linear_image(self, size: tuple[int, int], camera: OrbitCamera) -> np.ndarray | None:
        """The demo's linear float image before tone mapping, ``(h, w, 3)`` float32, top row first
        (``cglab shot --out F.npy``); ``None`` for demos whose picture is not a radiance estimate."""
        return None

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera: OrbitCamera) -> Any:
        """The lecture's computation for one pixel of a view of ``size``, worked by the CPU reference:
        a :class:`viewer.explain.Explanation` (``pixel`` from the view's top-left), or ``None`` for
        demos that do not explain their pixels yet."""
        return None

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """Live numbers for the UI (the current matrix, a point's coordinates, ...) for a view of ``size`` px."""
        return {}

    # --- helpers ---------------------------------------------------------------------------
    @classmethod
    def new_camera(cls) -> OrbitCamera:
        return OrbitCamera(**cls.camera_defaults)

    @classmethod
    def describe(cls) -> dict[str, Any]:
        return {"id": cls.id, "title": cls.title, "section": cls.section, "topics": list(cls.topics)}
