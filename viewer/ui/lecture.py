"""Lecture mode: stepping through a demo's stories, and the large caption over the 3D view.

A story step's values come from ``viewer.gallery.story_values`` (the demo's defaults plus that
step's parameters), the same function ``cglab shot --story --step`` and the gallery use, so the
window and the headless shot show the same picture for the same step.
"""

from __future__ import annotations

from imgui_bundle import imgui

from viewer.session import LiveDemo
from viewer.start import story_values
from viewer.ui.context import UIContext, elided, tooltip
from viewer.ui.layout import Layout

CAPTION_PX = 30.0


class Lecture:
    """Which story runs and which step shows."""

    def __init__(self) -> None:
        self.story: str | None = None
        self.step = 0
        self.error = ""
        self._measure_text = ""  # the caption text of this frame, set by the app before the layout

    def start(self, live: LiveDemo, name: str | None, step: int = 0) -> str | None:
        """Start ``name`` (None stops the story); returns an error text or None."""
        cls = live.demo_cls
        if name is None:
            self.story = None
            return None
        if cls is None or name not in cls.stories:
            have = ", ".join(cls.stories) if cls is not None and cls.stories else "(none)"
            return f"demo '{live.demo_id}' has no story '{name}'; stories: {have}"
        self.story = name
        return self.go_to(live, step)

    def resume_at(self, story: str, step: int) -> None:
        """Mark ``story`` step ``step`` as showing (its values were applied by the start state)."""
        self.story, self.step, self.error = story, step, ""

    def steps(self, live: LiveDemo) -> int:
        cls = live.demo_cls
        if cls is None or self.story not in cls.stories:
            return 0
        return len(cls.stories[self.story].steps)

    def go(self, live: LiveDemo, delta: int) -> str | None:
        """Next (+1) or previous (-1) step; starts the demo's first story when none runs."""
        cls = live.demo_cls
        if self.story is None:
            if cls is None or not cls.stories:
                return None
            return self.start(live, next(iter(cls.stories)), 0)
        n = self.steps(live)
        if n == 0:
            return None
        title = cls.stories[self.story].title
        if delta > 0 and self.step >= n - 1:
            return f"that was the last step of '{title}' (Left goes back, Esc ends the story)"
        if delta < 0 and self.step <= 0:
            return f"this is the first step of '{title}'"
        return self.go_to(live, min(max(self.step + delta, 0), n - 1))

    def go_to(self, live: LiveDemo, index: int) -> str | None:
        cls = live.demo_cls
        if cls is None or self.story is None or self.story not in cls.stories:
            return None
        steps = cls.stories[self.story].steps
        index = min(max(index, 0), len(steps) - 1)
        try:
            values = story_values(cls, self.story, index)
        except Exception as exc:  # a story with a bad value is a demo bug; show it
            self.error = f"story '{self.story}' step {index + 1}: {exc}"
            return self.error
        err = live.replace_values(values)
        if err:
            self.error = f"story '{self.story}' step {index + 1}: {err}"
            return self.error
        self.step = index
        self.error = ""
        cam = steps[index].camera
        if cam:
            try:
                live.camera.load(cam)
            except (TypeError, ValueError) as exc:
                self.error = f"story step {index + 1}: camera: {exc}"
        return None

    def caption(self, live: LiveDemo) -> str:
        cls = live.demo_cls
        if cls is None or self.story is None or self.story not in cls.stories:
            return ""
        steps = cls.stories[self.story].steps
        return steps[min(self.step, len(steps) - 1)].caption if steps else ""

    # --- drawing -------------------------------------------------------------------------------------
    def draw_panel(self, ui: UIContext, live: LiveDemo) -> None:
        cls = live.demo_cls
        if cls is None or not cls.stories:
            imgui.text_disabled("this demo has no stories")
            return
        names = list(cls.stories)
        for name in names:
            title = cls.stories[name].title
            shown = elided(title, imgui.get_content_region_avail().x - imgui.get_frame_height()
                           - imgui.get_style().item_inner_spacing.x)
            if imgui.radio_button(f"{shown}##{name}", self.story == name):
                self.start(live, name)
            ui.track(f"story:{name}")
            tooltip(f"{title}  (--story {name})")
        if self.story is None:
            imgui.text_disabled("pick a story, or press Right / Page Down")
            return
        n = self.steps(live)
        if imgui.button("< Prev"):
            self.go(live, -1)
        ui.track("story:prev")
        imgui.same_line()
        imgui.text(f"step {self.step + 1} / {n}")
        imgui.same_line()
        if imgui.button("Next >"):
            self.go(live, +1)
        ui.track("story:next")
        tooltip("Right / Page Down (presentation remotes)")
        imgui.same_line()
        if imgui.small_button("stop"):
            self.start(live, None)
        steps = cls.stories[self.story].steps
        for i, step in enumerate(steps):
            line = f"{i + 1}. {step.caption}"
            shown = elided(line, imgui.get_content_region_avail().x)
            clicked, _ = imgui.selectable(f"{shown}##step{i}", i == self.step)
            if shown != line:
                tooltip(line)
            if clicked:
                self.go_to(live, i)
        if self.error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ui.error_color, self.error)
            imgui.pop_text_wrap_pos()

    def caption_text(self, live: LiveDemo) -> str:
        """What the caption band shows: ``k/n`` (and "last" on the last step), then the caption."""
        text = self.caption(live)
        if not text:
            return ""
        n = self.steps(live)
        return f"{self.step + 1}/{n}{' (last)' if self.step + 1 == n else ''}  {text}"

    def caption_height(self, ui: UIContext, width: float, max_height: float) -> tuple[float, float]:
        """``(height, font px)`` of the caption band at ``width``: the largest caption font (from
        :data:`CAPTION_PX` down to 45 % of it) whose wrapped text fits in ``max_height``."""
        text = self._measure_text
        if not text:
            return 0.0, CAPTION_PX
        pad = ui.px(10)
        px = CAPTION_PX
        head, _, rest = text.partition("  ")
        while True:
            imgui.push_font(None, px)  # the step counter, then the caption wrapped beside it
            indent = imgui.calc_text_size(head).x + imgui.get_style().item_spacing.x
            size = imgui.calc_text_size(rest, False, max(width - 2 * pad - indent, 10.0))
            imgui.pop_font()
            if size.y + 2 * pad <= max_height or px <= CAPTION_PX * 0.45:
                return min(size.y + 2 * pad, max_height), px
            px *= 0.9

    def draw_caption(self, ui: UIContext, layout: Layout, live: LiveDemo) -> None:
        """The step's caption, large, in the band under the 3D view that the layout reserved for it."""
        text = self.caption_text(live)
        band = layout.caption
        if not text or band is None:
            return
        _, px = self.caption_height(ui, band.w, band.h)
        imgui.set_next_window_pos((band.x, band.y), imgui.Cond_.always)
        imgui.set_next_window_size((band.w, band.h))
        imgui.set_next_window_bg_alpha(1.0)
        wf = imgui.WindowFlags_
        flags = (wf.no_decoration | wf.no_inputs | wf.no_saved_settings | wf.no_focus_on_appearing | wf.no_nav
                 | wf.no_bring_to_front_on_focus)
        imgui.push_style_var(imgui.StyleVar_.window_padding, (ui.px(10), ui.px(10)))
        imgui.begin("##caption", None, flags)
        imgui.push_font(None, px)  # times the style's scale: UI scale, DPI, lecture theme
        imgui.push_text_wrap_pos(0.0)
        head, _, rest = text.partition("  ")
        imgui.text_colored(ui.accent_color, head)
        imgui.same_line()
        imgui.text_wrapped(rest)
        imgui.pop_text_wrap_pos()
        imgui.pop_font()
        ui.track("caption")
        imgui.end()
        imgui.pop_style_var()
