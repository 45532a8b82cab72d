"""What a saved file does to the running demo: recompile shaders, re-import the demo, or say "restart".

:class:`CodeReloads` is the half of :class:`viewer.session.LiveDemo` that applies changed paths
(from :class:`viewer.watch.FileWatcher`): a shader edit recompiles the programs that read the
file (includes too); a demo module edit re-imports the demo and builds a *new* instance (old
classes stay alive after a re-import, so old instances are never reused), carrying over every
value whose name and type still fit; a shared framework module (:data:`SHARED_MODULES`) is
re-imported and the running demo rebuilt on it; any other framework file is logged as needing a
restart. Broken code never replaces working code. :class:`HotReload` glues watcher and live demo.
"""

from __future__ import annotations

import importlib
import importlib.util
import linecache
import logging
import os
import sys
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from viewer.errors import _display, python_fault, shader_fault
from viewer.gl_cleanup import release_failed_programs
from viewer.params import ParamError
from viewer.registry import DemoError
from viewer.shaders import ShaderError
from viewer.watch import SHADER_SUFFIXES, FileWatcher

if TYPE_CHECKING:
    from viewer.session import LiveDemo

log = logging.getLogger("cglab.session")

VIEWER_DIR = Path(os.path.realpath(Path(__file__).parent))
# Framework modules that demos use as libraries (references, loaders, drawing helpers): no state of
# the session lives in them, so a save re-imports the module and then the running demo, which binds
# the new functions. Every other file under viewer/ is the framework itself and needs a restart.
SHARED_MODULES = frozenset({"viewer.textures", "viewer.raster", "viewer.rays", "viewer.meshes", "viewer.transforms",
                            "viewer.draw", "viewer.compare", "viewer.stats", "viewer.shapes", "viewer.text",
                            "viewer.colormaps"})


@dataclass(frozen=True)
class ReloadRecord:
    """One reload (or failed reload): what changed, how long it took, and what came of it."""

    when: float  # time.time()
    kind: str  # module | shader | switch
    what: str
    seconds: float
    ok: bool
    message: str = ""

    def line(self) -> str:
        stamp = time.strftime("%H:%M:%S", time.localtime(self.when))
        status = "ok" if self.ok else "FAILED"
        extra = f" - {self.message}" if self.message else ""
        return f"{stamp} {self.kind} {self.what}: {status} in {self.seconds * 1000:.0f} ms{extra}"


def _forget_bytecode(path: Path) -> None:
    """Delete the cached bytecode of a source file.

    The import system trusts a ``.pyc`` whose recorded source mtime (whole seconds) and size
    match; two edits within one second that keep the size (``0.5`` -> ``0.7``) would otherwise
    re-import the *previous* edit.
    """
    try:
        os.unlink(importlib.util.cache_from_source(str(path)))
    except (OSError, NotImplementedError, ValueError):
        pass


class CodeReloads:
    """Applying file changes; mixed into :class:`viewer.session.LiveDemo`, whose state it uses."""

    def demo_of(self, path: Path) -> str | None:
        """The demo id a file under the demo package belongs to (``None`` for shared helpers)."""
        try:
            rel = Path(os.path.realpath(path)).relative_to(self.package_dir)
        except ValueError:
            return None
        head = rel.parts[0]
        name = head[:-3] if head.endswith(".py") and len(rel.parts) == 1 else head
        return None if name.startswith("_") else name

    def _module_name(self, path: Path) -> str | None:
        try:
            rel = Path(os.path.realpath(path)).relative_to(self.package_dir).with_suffix("")
        except ValueError:
            return None
        parts = [p for p in rel.parts if p != "__init__"]
        return ".".join([self.registry.package, *parts])

    def _framework_change(self, path: Path) -> bool:
        """A saved file under ``viewer/``: re-import a shared module (True: reload the demo) or say restart."""
        rel = path.relative_to(self.framework_dir).with_suffix("")
        name = ".".join([self.framework_dir.name, *[p for p in rel.parts if p != "__init__"]])
        t0 = time.perf_counter()
        shown = _display(path, self.roots)
        if name not in self.shared_modules:
            self._record("framework", shown, t0, False,
                         "part of the framework, which does not hot-reload: restart cglab to use this change")
            return False
        _forget_bytecode(path)
        try:
            if name in sys.modules:
                importlib.reload(sys.modules[name])
            else:
                importlib.import_module(name)
        except Exception as exc:  # a broken shared module: the demo keeps the version it imported
            self.faults["import"] = python_fault("import", exc, self.roots)
            self._module_stale = True
            self._record("module", shown, t0, False, self.faults["import"].headline())
            return False
        for other in self.registry.ids():  # every demo may use it: re-import them when next shown
            if other != self.demo_id:
                self.stale_ids.add(other)
        return True

    def apply(self, paths: Iterable[Path]) -> list[ReloadRecord]:
        """Apply changed files: recompile shaders, re-import the demo, or both. Returns the records.

        A shared module under ``viewer/`` (:data:`SHARED_MODULES`) is re-imported and the running
        demo rebuilt on it; any other framework file is logged as needing a restart.
        """
        self._batch = []
        paths = [Path(os.path.realpath(p)) for p in paths]
        framework = [p for p in paths if p.suffix == ".py" and p.is_relative_to(self.framework_dir)]
        shared_changed = False
        for p in framework:
            shared_changed |= self._framework_change(p)
        linecache.checkcache()
        modules = [p for p in paths if p.suffix == ".py" and self._module_name(p) is not None]
        shader_paths = [p for p in paths if p.suffix in SHADER_SUFFIXES and p.is_relative_to(self.shaders.root)]
        reload_current = False
        for p in modules:
            _forget_bytecode(p)
            name = self._module_name(p)
            owner = self.demo_of(p)
            if owner is None or owner == self.demo_id:
                reload_current = True
                if owner is None:  # a shared helper: re-read it, and every other demo that may use it
                    sys.modules.pop(name, None)
                    prefix = self.registry.package + "."
                    for mod in [m for m in sys.modules if m.startswith(prefix)]:
                        other = mod[len(prefix):].split(".")[0]
                        if other != self.demo_id and not other.startswith("_"):
                            self.stale_ids.add(other)
                            del sys.modules[mod]
            elif owner:
                self.stale_ids.add(owner)
                prefix = f"{self.registry.package}.{owner}"
                for mod in [m for m in sys.modules if m == prefix or m.startswith(prefix + ".")]:
                    del sys.modules[mod]
        linecache.checkcache()
        if shared_changed and self.demo_id:
            reload_current = True
            modules = modules + [p for p in framework if p not in modules]
        if reload_current or (self._module_stale and (modules or shader_paths)):
            what = ", ".join(_display(p, self.roots) for p in (modules or shader_paths))
            if not self.reload_module(what) and shader_paths:
                self.reload_shaders(shader_paths)  # the old instance still gets the shader edit
        elif shader_paths:
            self.reload_shaders(shader_paths)
        return list(self._batch)

    def reload_module(self, what: str = "") -> bool:
        """Re-import the current demo and swap in a new instance; the old one runs on if this fails."""
        t0 = time.perf_counter()
        what = what or f"{self.registry.package}/{self.demo_id}"
        try:
            cls = self.registry.reload(self.demo_id)
        except DemoError as exc:
            self._module_stale = True
            self.faults["import"] = python_fault("import", exc, self.roots)
            self._record("module", what, t0, False, self.faults["import"].headline())
            return False
        self.faults.pop("import", None)
        notes = []
        if self.values is not None:
            values, dropped = self.values.carried_to(cls.schema)
            if dropped:
                notes.append(f"reset {', '.join(dropped)} (type changed)")
        else:
            values = cls.schema.defaults()
        try:
            cls.validate(values)
        except ParamError as exc:
            notes.append(f"kept values are invalid for the new code ({exc}); using defaults")
            values = cls.schema.defaults()
        old = self.instance
        self.instance = None
        if not self._build(cls, values):
            self.instance = old  # the last good version keeps running
            self._module_stale = True
            self._record("module", what, t0, False, self.faults["setup"].headline())
            return False
        new, self.instance = self.instance, old
        if old is not None and self.demo_cls is not None and self.values is not None:
            if self._previous is not None:  # two reloads before a frame: the older good one stays
                self._release(old)
            else:
                self._previous = (old, self.demo_cls, self.values)
        self.instance = new
        first_load = self.demo_cls is None
        self.demo_cls, self.values = cls, values
        if first_load:
            self.camera = cls.new_camera()
        for stage in ("import", "setup", "shader", "render", "callback"):
            self.faults.pop(stage, None)
        self.paused = False
        self._module_stale = False
        self._failed_shaders.clear()
        self.generation += 1
        self.reload_generation += 1
        self._record("module", what, t0, True, "; ".join(notes))
        return True

    def reload_shaders(self, paths: Iterable[Path]) -> bool:
        """Recompile the current instance's programs that read any of ``paths`` (includes too)."""
        paths = set(paths) | self._failed_shaders
        if self.instance is None:
            return False
        users = [p for p in self.instance.gl.programs if p.uses(paths)]
        if not users:
            log.debug("no program of %s reads %s", self.demo_id, sorted(map(str, paths)))
            return True
        t0 = time.perf_counter()
        what = ", ".join(sorted(_display(p, self.roots) for p in paths))
        try:
            done = self.instance.gl.reload_shaders(paths)
        except ShaderError as exc:
            self._failed_shaders |= paths
            self.faults["shader"] = shader_fault("shader", exc)
            release_failed_programs(self.ctx)
            self._reset_gl_state()
            self._record("shader", what, t0, False, self.faults["shader"].headline())
            return False
        except Exception as exc:  # moderngl errors outside compile/link
            self._failed_shaders |= paths
            self.faults["shader"] = python_fault("shader", exc, self.roots)
            self._record("shader", what, t0, False, self.faults["shader"].headline())
            return False
        self._failed_shaders.clear()
        self.faults.pop("shader", None)
        self.resume()
        self.generation += 1
        self.reload_generation += 1
        self._record("shader", what, t0, True, f"recompiled {len(done)} program{'s' * (len(done) != 1)}")
        return True

    def reload_now(self) -> bool:
        """F5: re-import the current demo from disk whatever changed (also rebuilds every program)."""
        importlib.invalidate_caches()
        for p in self.package_dir.rglob("*.py"):
            if self.demo_of(p) == self.demo_id:
                _forget_bytecode(p)
        linecache.checkcache()
        return self.reload_module(f"{self.demo_id} (reload now)")


@dataclass
class HotReload:
    """A :class:`FileWatcher` feeding a :class:`LiveDemo`; call :meth:`pump` once per frame."""

    live: LiveDemo
    watcher: FileWatcher
    applied: int = 0
    last: list[ReloadRecord] = field(default_factory=list)

    _starting: threading.Thread | None = None

    @classmethod
    def create(cls, live: LiveDemo, debounce: float = 0.05, polling: bool = False,
               background: bool = False) -> HotReload:
        """Watch the demo's roots. ``background``: hash the files and start the observer on a thread
        (about 0.2–0.5 s the first frame does not need); :meth:`wait_started` joins it."""
        watcher = FileWatcher(live.roots, debounce=debounce, polling=polling)
        hot = cls(live, watcher)
        if background:
            hot._starting = threading.Thread(target=watcher.start, name="cglab-watch-start", daemon=True)
            hot._starting.start()
        else:
            watcher.start()
        return hot

    def wait_started(self) -> None:
        """Block until a background start is done (the window calls it after its first frame)."""
        if self._starting is not None:
            self._starting.join()
            self._starting = None

    def pump(self) -> list[ReloadRecord]:
        """Apply whatever settled since the last call (on the GL thread, between frames)."""
        paths = self.watcher.poll()
        if not paths:
            return []
        self.last = self.live.apply(paths)
        self.applied += 1
        return self.last

    def close(self) -> None:
        self.wait_started()
        self.watcher.stop()
