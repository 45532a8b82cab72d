"""GL objects owned by one demo instance, and programs that recompile in place.

A demo creates every GL object through its :class:`GLResources`; releasing the resources
releases them all (a hot reload, switching demo, a test counting ``len(resources)``).
:class:`Program` remembers the files it was built from and recompiles when one of them changes;
:class:`VertexArray` rebuilds its VAO when its program was recompiled, so demos keep their
handles across a shader edit.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from viewer.gl_cleanup import collect_gl_garbage, release_failed_programs  # noqa: F401  (re-exported)
from viewer.shaders import ShaderLibrary, stages_for
from viewer.transforms import gl_matrix

log = logging.getLogger("cglab.gl")

class UniformError(KeyError):
    """``Program.set`` was given a name the program's sources never declare (a typo such as ``u_angel``)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


# The pipeline state every demo render and every check starts from (moderngl's test conftest does the same).
DEFAULT_BLEND_FUNC = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA)


def reset_state(ctx: moderngl.Context) -> None:
    """Put the pipeline state back to a known default: no blending, culling, depth test or scissor.

    The framework calls this before every ``demo.render`` and every check, so a demo that leaves
    BLEND or CULL_FACE on cannot change what the next one (or the next check) draws.
    """
    ctx.enable_only(moderngl.NOTHING)
    ctx.blend_func = DEFAULT_BLEND_FUNC
    ctx.blend_equation = moderngl.FUNC_ADD
    ctx.depth_func = "<"
    ctx.cull_face = "back"
    ctx.front_face = "ccw"
    ctx.wireframe = False
    ctx.polygon_offset = (0.0, 0.0)
    ctx.point_size = 1.0
    ctx.line_width = 1.0
    ctx.scissor = None


def clip(ctx: moderngl.Context, rect: Sequence[int]) -> tuple[int, int, int, int]:
    """Scissor the bound framebuffer to ``rect`` ∩ its current scissor and return the scissor it had.

    Put it back with ``ctx.scissor = previous`` (not ``None``): :meth:`viewer.demo.Frame.use`
    scissors the target to the demo's view, and nothing a demo draws (a wide point near the edge,
    a clear) may land outside it: the window keeps the panels' pixels between frames.
    """
    previous = tuple(ctx.scissor)
    px, py, pw, ph = previous
    x, y, w, h = (int(c) for c in rect)
    x0, y0 = max(x, px), max(y, py)
    x1, y1 = min(x + w, px + pw), min(y + h, py + ph)
    ctx.scissor = (x0, y0, max(x1 - x0, 0), max(y1 - y0, 0))
    return previous  # type: ignore[return-value]


def home_framebuffer(ctx: moderngl.Context) -> moderngl.Framebuffer:
    """The framebuffer to fall back to when a bound one is released.

    moderngl re-binds "the current framebuffer" after creating a new one; if that was released,
    core profile raises GL_INVALID_OPERATION. The window's screen, or a 1×1 offscreen target for
    standalone contexts (kept in ``ctx.extra``), is always safe to bind.
    """
    if ctx.screen is not None:
        return ctx.screen
    extra = ctx.extra if isinstance(ctx.extra, dict) else {}
    ctx.extra = extra
    home = extra.get("home_fbo")
    if home is None:
        home = ctx.framebuffer([ctx.renderbuffer((1, 1), 4)])
        extra["home_fbo"] = home
    return home


def release_framebuffer(ctx: moderngl.Context, fbo: moderngl.Framebuffer) -> None:
    """Release ``fbo``, first binding the home framebuffer if ``fbo`` is the bound one."""
    if ctx.fbo is fbo:
        home_framebuffer(ctx).use()
    fbo.release()


_NUMPY_OF = {"f1": np.uint8, "f2": np.float16, "f4": np.float32, "i4": np.int32, "u4": np.uint32}


def read_framebuffer(fbo: moderngl.Framebuffer, viewport: tuple[int, int, int, int], components: int = 3,
                     dtype: str = "f1") -> np.ndarray:
    """``viewport`` (GL's bottom-left coordinates) of ``fbo`` as ``(h, w, components)``, top row first.

    The one place pixels come back from GL: offscreen targets, the window's screenshots and
    recordings all read through it, so none flips rows by hand.
    """
    x, y, w, h = viewport
    data = fbo.read(viewport=(x, y, w, h), components=components, dtype=dtype, alignment=1)
    if fbo.glo == 0:  # moderngl selects GL_COLOR_ATTACHMENT0 as the window's read buffer: INVALID_OPERATION,
        err = fbo.ctx.error  # and GL reads GL_BACK as before; drop that flag, report any other
        if err not in ("GL_NO_ERROR", "GL_INVALID_OPERATION"):
            log.warning("reading the window's pixels: %s", err)
    return np.frombuffer(data, dtype=_NUMPY_OF[dtype]).reshape(h, w, components)[::-1].copy()


class Target:
    """An offscreen framebuffer: one colour attachment (and a readable depth texture).

    ``read()`` and ``read_depth()`` return numpy arrays **top row first** (image order), so no
    caller flips rows by hand. ``dtype``: ``"f1"`` (uint8), ``"f4"`` (float32), ``"i4"``
    (int32 labels). Made by :meth:`GLResources.offscreen` (released when the ``with`` ends) or
    directly (``Target(ctx, size)``; call :meth:`release`).
    """

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], components: int = 4, dtype: str = "f1",
                 depth: bool = True) -> None:
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        self.components = components
        self.dtype = dtype
        self.color = ctx.renderbuffer(self.size, components, dtype=dtype)
        self.depth = ctx.depth_texture(self.size) if depth else None
        try:
            self.fbo = ctx.framebuffer([self.color], self.depth)
        except BaseException:
            self.color.release()
            if self.depth is not None:
                self.depth.release()
            raise

    @property
    def rect(self) -> tuple[int, int, int, int]:
        return (0, 0, *self.size)

    def use(self) -> Target:
        """Bind it and set the viewport to all of it."""
        self.fbo.use()
        self.ctx.viewport = self.rect
        return self

    def clear(self, color: Sequence[float] = (0.0, 0.0, 0.0, 0.0), depth: float = 1.0) -> Target:
        rgba = tuple(color) + (1.0,) * (4 - len(tuple(color)))
        self.fbo.clear(*rgba[:4], depth=depth)
        return self

    def read(self, components: int | None = None) -> np.ndarray:
        """The colour attachment, ``(h, w, components)``, top row first, in the target's dtype.

        ``components`` defaults to RGB for an RGBA target (an image) and to every component otherwise.
        """
        c = components or (3 if self.components == 4 else self.components)
        return read_framebuffer(self.fbo, self.rect, c, self.dtype)

    def read_depth(self) -> np.ndarray:
        """The depth buffer in window depth ``[0, 1]``, ``(h, w)`` float32, top row first."""
        if self.depth is None:
            raise ValueError("this target was made without a depth attachment")
        w, h = self.size
        data = self.depth.read(alignment=1)
        return np.frombuffer(data, dtype=np.float32).reshape(h, w)[::-1].copy()

    def release(self) -> None:
        release_framebuffer(self.ctx, self.fbo)
        self.color.release()
        if self.depth is not None:
            self.depth.release()


def capture(vao: VertexArray, vertices: int, components: int, rows: int | None = None,
            mode: int = moderngl.POINTS, first: int = 0) -> np.ndarray:
    """Run ``vao``'s program with transform feedback and return what it wrote, ``(rows, components)`` float64.

    ``rows`` defaults to ``vertices`` (a vertex shader writes one record per vertex); give it for
    geometry shaders that emit a different count. The buffer is released before returning.
    """
    rows = vertices if rows is None else rows
    ctx = vao.program.ctx
    out = ctx.buffer(reserve=max(rows * components * 4, 4))
    try:
        vao.transform(out, mode, vertices=vertices, first=first)
        data = np.frombuffer(out.read(rows * components * 4), dtype="f4") if rows else np.zeros(0, "f4")
        return data.reshape(rows, components).astype(np.float64)
    finally:
        out.release()


class Program:
    """A linked program built from files; ``set(name=value)`` writes uniforms."""

    def __init__(self, library: ShaderLibrary, ctx: moderngl.Context, files: Sequence[str],
                 varyings: Iterable[str] = (), defines: Mapping[str, object] | None = None) -> None:
        self.library = library
        self.siblings: Sequence[Program] = ()  # the other programs of the same demo (set_shared)
        self.declared: set[str] = set()
        self._warned: set[str] = set()
        self.ctx = ctx
        self.names = tuple(files)
        self.varyings = tuple(varyings)
        self.defines = dict(defines or {})
        self.generation = 0
        self.mgl: moderngl.Program | None = None
        self.files: set[Path] = set()
        self.recompile()

    def recompile(self) -> None:
        """Build again from the files; on error the old program stays and ``ShaderError`` is raised."""
        prog, files = self.library.compile(self.ctx, stages_for(*self.names), self.varyings, self.defines)
        if self.mgl is not None:
            self.mgl.release()
        self.mgl, self.files = prog, files
        self.declared = set(prog.extra["declared_uniforms"]) if isinstance(prog.extra, dict) else set()
        self.generation += 1

    def uses(self, paths: Iterable[Path]) -> bool:
        return any(Path(p).resolve() in self.files for p in paths)

    def __contains__(self, name: str) -> bool:
        return self.mgl is not None and name in self.mgl

    def set(self, **uniforms: Any) -> Program:
        """Write uniforms; names the driver optimised out are skipped (they have no effect).

        A name no source file declares is a typo (``u_angel``): :class:`UniformError` when the
        shader library is strict (headless commands, checks, tests), a warning logged once in the
        window (``ShaderLibrary(strict=False)``), where a student's edit must not stop the demo.
        """
        prog = self.mgl
        for name, value in uniforms.items():
            if name not in prog:
                if name not in self.declared:
                    self._undeclared(name)
                continue
            u = prog[name]
            if isinstance(value, np.ndarray) and value.ndim == 2:
                u.write(gl_matrix(value))
            elif isinstance(value, np.ndarray):
                u.value = tuple(float(x) for x in value.reshape(-1)) if value.size > 1 else float(value)
            elif isinstance(value, bool):
                u.value = int(value)
            else:
                u.value = value
        return self

    def set_shared(self, **uniforms: Any) -> Program:
        """Write uniforms that a demo sets on several of its programs (a shared light, a camera).

        A name this program does not declare is skipped; a name that *no* program of the demo
        declares is still a typo and fails as in :meth:`set`.
        """
        known = self.declared.union(*(p.declared for p in self.siblings))
        mine = {}
        for name, value in uniforms.items():
            if name in self.declared:
                mine[name] = value
            elif name not in known:
                self._undeclared(name)
        return self.set(**mine)

    def _undeclared(self, name: str) -> None:
        text = (f"uniform '{name}' is not declared in {', '.join(self.names)}"
                f" (declared: {', '.join(sorted(self.declared)) or 'none'})")
        if getattr(self.library, "strict", True):
            raise UniformError(text)
        if name not in self._warned:
            self._warned.add(name)
            log.warning("%s", text)

    def write_array(self, name: str, data: np.ndarray, dtype: str = "f4") -> None:
        """Write a uniform array (``vec2 pts[32]``) from a numpy array, padding with zeros."""
        if name not in self.mgl:
            if name not in self.declared:
                self._undeclared(name)
            return
        u = self.mgl[name]
        buf = np.zeros(u.array_length * u.dimension, dtype=dtype)
        flat = np.asarray(data, dtype=dtype).reshape(-1)[: buf.size]
        buf[: flat.size] = flat
        u.write(buf.tobytes())

    def release(self) -> None:
        if self.mgl is not None:
            self.mgl.release()
            self.mgl = None


class VertexArray:
    """A VAO over buffers for one :class:`Program`, rebuilt after that program recompiles."""

    def __init__(self, program: Program, content: Sequence[tuple], index_buffer: moderngl.Buffer | None = None,
                 index_element_size: int = 4) -> None:
        self.program = program
        self.content = list(content)
        self.index_buffer = index_buffer
        self.index_element_size = index_element_size
        self._vao: moderngl.VertexArray | None = None
        self._generation = -1

    @property
    def vao(self) -> moderngl.VertexArray:
        if self._vao is None or self._generation != self.program.generation:
            if self._vao is not None:
                self._vao.release()
            ctx = self.program.ctx
            # skip_errors: attributes the driver optimised out are skipped, so a shader edit
            # that stops using one does not break the VAO.
            self._vao = ctx.vertex_array(self.program.mgl, self.content, self.index_buffer,
                                         self.index_element_size, skip_errors=True)
            self._generation = self.program.generation
        return self._vao

    def render(self, mode: int = moderngl.TRIANGLES, vertices: int = -1, first: int = 0,
               instances: int = -1) -> None:
        self.vao.render(mode, vertices=vertices, first=first, instances=instances)

    def transform(self, buffer: moderngl.Buffer, mode: int = moderngl.POINTS, vertices: int = -1,
                  first: int = 0) -> None:
        self.vao.transform(buffer, mode, vertices=vertices, first=first)

    def release(self) -> None:
        if self._vao is not None:
            self._vao.release()
            self._vao = None


class GLResources:
    """Creates and owns GL objects for one demo instance; ``release()`` frees every one."""

    def __init__(self, ctx: moderngl.Context, shaders: ShaderLibrary) -> None:
        self.ctx = ctx
        self.shaders = shaders
        self._objects: list[Any] = []
        self.programs: list[Program] = []

    def __len__(self) -> int:
        return len(self._objects) + len(self.programs)

    def _own(self, obj: Any) -> Any:
        self._objects.append(obj)
        return obj

    def program(self, *files: str, varyings: Iterable[str] = (),
                defines: Mapping[str, object] | None = None) -> Program:
        """``program("projection/scene.vert", "projection/scene.frag")``; raises ShaderError."""
        prog = Program(self.shaders, self.ctx, files, varyings, defines)
        self.programs.append(prog)
        prog.siblings = self.programs
        return prog

    def buffer(self, data: Any = None, reserve: int = 0, dynamic: bool = False) -> moderngl.Buffer:
        if isinstance(data, np.ndarray):
            data = np.ascontiguousarray(data).tobytes()
        return self._own(self.ctx.buffer(data, reserve=reserve, dynamic=dynamic))

    def vertex_array(self, program: Program, content: Sequence[tuple],
                     index_buffer: moderngl.Buffer | None = None, index_element_size: int = 4) -> VertexArray:
        return self._own(VertexArray(program, content, index_buffer, index_element_size))

    def texture(self, size: tuple[int, int], components: int, data: Any = None, dtype: str = "f1",
                **kw: Any) -> moderngl.Texture:
        return self._own(self.ctx.texture(size, components, data, dtype=dtype, **kw))

    def texture3d(self, size: tuple[int, int, int], components: int, data: Any = None,
                  dtype: str = "f1", **kw: Any) -> moderngl.Texture3D:
        return self._own(self.ctx.texture3d(size, components, data, dtype=dtype, **kw))

    def depth_texture(self, size: tuple[int, int], data: Any = None) -> moderngl.Texture:
        return self._own(self.ctx.depth_texture(size, data))

    def renderbuffer(self, size: tuple[int, int], components: int = 4, dtype: str = "f1") -> moderngl.Renderbuffer:
        return self._own(self.ctx.renderbuffer(size, components, dtype=dtype))

    def depth_renderbuffer(self, size: tuple[int, int]) -> moderngl.Renderbuffer:
        return self._own(self.ctx.depth_renderbuffer(size))

    def framebuffer(self, color_attachments: Any = (), depth_attachment: Any = None) -> moderngl.Framebuffer:
        return self._own(self.ctx.framebuffer(color_attachments, depth_attachment))

    def sampler(self, **kw: Any) -> moderngl.Sampler:
        return self._own(self.ctx.sampler(**kw))

    @contextmanager
    def offscreen(self, size: tuple[int, int], components: int = 4, dtype: str = "f1",
                  depth: bool = True) -> Iterator[Target]:
        """``with gl.offscreen(size, dtype="f4") as t: t.use().clear(); draw; img = t.read()``.

        The target is bound and cleared on entry and always released on exit (also when the
        drawing raises), so a check never leaks a framebuffer.
        """
        target = Target(self.ctx, size, components, dtype, depth)
        try:
            target.use().clear()
            yield target
        finally:
            target.release()

    def release(self, obj: Any) -> None:
        """Release one object early (e.g. a buffer replaced when a slider changes the mesh)."""
        if obj in self._objects:
            self._objects.remove(obj)
            self._release(obj)

    def _release(self, obj: Any) -> None:
        if isinstance(obj, moderngl.Framebuffer):
            release_framebuffer(self.ctx, obj)
        else:
            obj.release()

    def release_all(self) -> None:
        for obj in reversed(self._objects):
            self._release(obj)
        for prog in self.programs:
            prog.release()
        self._objects.clear()
        self.programs.clear()

    def reload_shaders(self, changed: Iterable[Path]) -> list[Program]:
        """Recompile the programs that read any of ``changed``; raise the first ShaderError.

        Programs that compiled are swapped in; a failing one keeps its last good version.
        """
        changed = [Path(p).resolve() for p in changed]
        done, first_error = [], None
        for prog in self.programs:
            if prog.uses(changed):
                try:
                    prog.recompile()
                    done.append(prog)
                except Exception as exc:  # ShaderError; kept for the caller after trying all
                    first_error = first_error or exc
        if first_error is not None:
            raise first_error
        return done
