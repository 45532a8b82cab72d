"""The informational panels: demo picker, notes (markdown with formulas), live numbers, errors,
the reload log, and the placeholder drawn where a paused demo's frame would be."""

from __future__ import annotations

import textwrap
from typing import Any

import numpy as np
from imgui_bundle import imgui

from viewer.demo import Demo
from viewer.registry import Registry
from viewer.reloading import ReloadRecord
from viewer.session import LiveDemo
from viewer.ui.context import UIContext, elided, text_color_hex, tooltip
from viewer.ui.layout import Layout

# --- demo picker ---------------------------------------------------------------------------------


class Catalog:
    """The demos grouped by lecture section. Reading titles imports every demo, so the first
    frames show bare ids and the full catalogue is read once the window is up."""

    def __init__(self, registry: Registry) -> None:
        self.registry = registry
        self.sections: dict[str, list[tuple[str, str]]] = {}
        self.errors: dict[str, str] = {}
        self.complete = False
        try:
            ids = registry.ids()
        except Exception as exc:  # the demo package itself does not import
            ids, self.errors = [], {"(demos)": f"{type(exc).__name__}: {exc}"}
        self.sections = {"": [(i, i) for i in ids]}

    def refresh(self) -> None:
        """Import every demo for its title and section (a broken one is listed with its error)."""
        groups: dict[str, list[type[Demo]]] = self.registry.by_section()
        self.sections = {sec: [(c.id, c.title or c.id) for c in classes] for sec, classes in groups.items()}
        self.errors = dict(self.registry.errors)
        for demo_id in self.errors:
            self.sections.setdefault("(failed to load)", []).append((demo_id, demo_id))
        self.complete = True

    def ordered_ids(self) -> list[str]:
        return [demo_id for entries in self.sections.values() for demo_id, _ in entries]

    def neighbour(self, current: str, step: int) -> str | None:
        ids = self.ordered_ids()
        if not ids:
            return None
        if current not in ids:
            return ids[0]
        return ids[(ids.index(current) + step) % len(ids)]

    def draw(self, ui: UIContext, current: str) -> str | None:
        """The picker; returns the id the user chose (or None)."""
        chosen = None
        for section, entries in self.sections.items():
            if section:
                imgui.separator_text(section)
            for demo_id, title in entries:
                failed = demo_id in self.errors
                if failed:
                    imgui.push_style_color(imgui.Col_.text, ui.error_color)
                shown = elided(title, imgui.get_content_region_avail().x)
                clicked, _ = imgui.selectable(f"{shown}##{demo_id}", demo_id == current)
                if failed:
                    imgui.pop_style_color()
                ui.track(f"demo:{demo_id}")
                whole = f"{title}\n" if shown != title else ""
                tooltip(self.errors.get(demo_id, f"{whole}cglab run {demo_id}"))
                if clicked and demo_id != current:
                    chosen = demo_id
        if not self.complete:
            imgui.text_disabled("reading the demos...")
        return chosen


# --- notes ---------------------------------------------------------------------------------------

class NotesPanel:
    """The demo's notes with their formulas typeset (:mod:`viewer.typeset`, drawn by
    :class:`viewer.ui.notes_view.NotesView`) at the panel's font size and text colour, so they
    follow the UI scale and F2's large theme."""

    def __init__(self) -> None:
        from viewer.ui.notes_view import NotesView

        self.view = NotesView()

    def draw(self, ui: UIContext, cls: type[Demo] | None, formulas: Any = None) -> None:
        if cls is None:
            imgui.text_disabled("(no demo loaded)")
            return
        imgui.push_text_wrap_pos(0.0)
        imgui.text(cls.title or cls.id)
        imgui.text_colored(ui.dim_color, cls.section)
        if cls.topics:
            imgui.text_colored(ui.dim_color, "topics: " + ", ".join(cls.topics))
        imgui.pop_text_wrap_pos()
        imgui.separator()
        text = textwrap.dedent(cls.notes or "*This demo has no notes.*")
        if formulas is None:
            from imgui_bundle import imgui_md

            imgui_md.render(text)
            return
        color = text_color_hex()
        self.view.draw(text, formulas, color)


# --- live numbers ----------------------------------------------------------------------------------

def draw_info(ui: UIContext, live: LiveDemo, size: tuple[int, int]) -> None:
    """The demo's ``info(size)``: matrices as tables, vectors and scalars as monospace numbers."""
    info = live.call("info", size, default=None, pause=False)
    if not info:
        imgui.text_disabled("this demo reports no live numbers" if info is not None else "(no demo)")
        return
    imgui.push_font(ui.fonts.mono if ui.fonts else None, 0.0)
    try:
        for key, value in info.items():
            _value(ui, str(key), value, 0)
    finally:
        imgui.pop_font()


def _value(ui: UIContext, name: str, v: Any, depth: int) -> None:
    if isinstance(v, dict):
        if imgui.tree_node_ex(name, imgui.TreeNodeFlags_.default_open if depth < 1 else 0):
            for k, sub in v.items():
                _value(ui, str(k), sub, depth + 1)
            imgui.tree_pop()
        return
    if isinstance(v, str):
        imgui.push_text_wrap_pos(0.0)
        color = ui.error_color if name == "error" else None
        if color is not None:
            imgui.text_colored(color, f"{name}: {v}")
        else:
            imgui.text(f"{name}: {v}")
        imgui.pop_text_wrap_pos()
        return
    try:
        arr = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        imgui.text(f"{name}: {v!r}")
        return
    if arr.ndim == 0:
        imgui.text(f"{name} = {float(arr):.6g}")
    elif arr.ndim == 1 and arr.size <= 8:
        imgui.text(f"{name} = (" + ", ".join(f"{x:.4g}" for x in arr) + ")")
    elif arr.ndim == 2 and arr.shape[0] <= 8 and arr.shape[1] <= 8:
        imgui.text(name)
        flags = imgui.TableFlags_.borders_outer | imgui.TableFlags_.sizing_fixed_fit
        if imgui.begin_table(f"##{name}{depth}", arr.shape[1], flags):
            for row in arr:
                imgui.table_next_row()
                for x in row:
                    imgui.table_next_column()
                    imgui.text(f"{x:8.4f}")
            imgui.end_table()
    else:
        imgui.text(f"{name}: array {arr.shape}, min {np.nanmin(arr):.4g}, max {np.nanmax(arr):.4g}")


# --- errors ------------------------------------------------------------------------------------------

_STAGE_TEXT = {
    "import": "the module does not import; the last good version keeps running",
    "setup": "setup() failed; the last good version keeps running",
    "shader": "a shader does not compile; the last good program keeps drawing",
    "render": "render() raised; the demo is paused",
    "callback": "a demo callback raised; the demo is paused",
}


def draw_errors(ui: UIContext, layout: Layout, live: LiveDemo) -> str | None:
    """The error panel along the bottom of the 3D view; returns ``"retry"`` or ``"reload"`` if asked."""
    if not live.faults:
        return None
    view = layout.view
    width = max(view.w - ui.px(24), ui.px(200))
    imgui.set_next_window_pos((view.x + ui.px(12), view.y + view.h - ui.px(12)), imgui.Cond_.always, (0.0, 1.0))
    imgui.set_next_window_size_constraints((width, 0), (width, max(view.h * 0.6, ui.px(120))))
    imgui.set_next_window_bg_alpha(0.93)
    imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(0.22, 0.05, 0.05, 0.95))
    imgui.push_style_color(imgui.Col_.border, ui.error_color)
    wf = imgui.WindowFlags_
    flags = wf.no_collapse | wf.no_saved_settings | wf.always_auto_resize | wf.no_move | wf.no_title_bar
    action = None
    imgui.begin("Errors", None, flags)
    for stage, fault in list(live.faults.items()):
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(ui.error_color, fault.headline())
        ui.track(f"error:{stage}")
        imgui.text_colored(ui.dim_color, f"[{stage}] {_STAGE_TEXT.get(stage, '')}. {fault.hint}")
        imgui.pop_text_wrap_pos()
        if fault.detail and imgui.tree_node(f"details##{stage}"):
            imgui.push_font(ui.fonts.mono if ui.fonts else None, 0.0)
            lines = fault.detail.count("\n") + 1
            h = min(lines, 14) * imgui.get_text_line_height_with_spacing() + ui.px(8)
            imgui.begin_child(f"detail{stage}", (0, h), imgui.ChildFlags_.borders)
            imgui.text_unformatted(fault.detail)
            imgui.end_child()
            imgui.pop_font()
            imgui.tree_pop()
    if live.paused and imgui.button("Retry"):
        action = "retry"
    if live.paused:
        ui.track("error:retry")
        imgui.same_line()
    if imgui.button("Reload now (F5)"):
        action = "reload"
    imgui.end()
    imgui.pop_style_color(2)
    return action


def draw_placeholder(ui: UIContext, layout: Layout, live: LiveDemo) -> None:
    """Text in the middle of a view whose demo cannot draw (the view is cleared by the app)."""
    dl = imgui.get_background_draw_list()
    fault = live.fault
    lines = ["the demo is paused" if live.paused else "the demo did not start"]
    if fault is not None:
        lines.append(fault.headline())
    lines.append(fault.hint if fault is not None else "fix the file and save; the viewer picks it up")
    view = layout.view
    y = view.y + view.h * 0.38
    for i, text in enumerate(lines):
        size = imgui.calc_text_size(text)
        col = imgui.get_color_u32(ui.error_color if i == 1 else ui.dim_color)
        dl.add_text((view.x + max((view.w - size.x) / 2, ui.px(8)), y), col, text)
        y += size.y * 1.6


# --- reload log -----------------------------------------------------------------------------------------

def draw_reload_log(ui: UIContext, records: list[ReloadRecord], backend: str) -> bool:
    """Every reload with what changed and how long it took; returns True if "reload now" was pressed."""
    imgui.text_colored(ui.dim_color, f"watching demos/, shaders/ and viewer/ ({backend})")
    pressed = imgui.small_button("Reload now (F5)")
    ui.track("log:reload")
    imgui.separator()
    imgui.push_font(ui.fonts.mono if ui.fonts else None, 0.0)
    imgui.push_text_wrap_pos(0.0)
    for rec in reversed(records[-100:]):
        imgui.text_colored(ui.ok_color if rec.ok else ui.error_color, rec.line())
    if not records:
        imgui.text_disabled("no reloads yet: edit a file under demos/ or shaders/")
    imgui.pop_text_wrap_pos()
    imgui.pop_font()
    return pressed
