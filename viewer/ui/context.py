"""What every panel shares: fonts, scale, colours of the current theme, and the item probe."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from imgui_bundle import imgui

from viewer.ui.probe import ItemProbe

NOTICE_SECONDS = 3.5


@dataclass
class UIContext:
    """Passed to every panel; ``scale`` is the UI scale times the monitor's DPI factor."""

    fonts: Any = None  # viewer.ui.theme.Fonts
    scale: float = 1.0
    high_contrast: bool = False
    probe: ItemProbe | None = None
    messages: list[str] = field(default_factory=list)  # the last one-line notices (the Capture panel lists them)
    notices: list[tuple[str, float]] = field(default_factory=list)  # (text, when) shown in the view a moment
    clock: Any = None  # the app's clock (seconds), so tests can move time

    def track(self, key: str) -> None:
        """Remember the last item's rectangle under ``key`` (only when a probe is attached)."""
        if self.probe is not None:
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.probe.record(key, (lo.x, lo.y, hi.x, hi.y))

    def px(self, logical: float) -> float:
        """A size in window units for a size given at scale 1."""
        return logical * self.scale

    @property
    def error_color(self) -> imgui.ImVec4:
        return imgui.ImVec4(1.0, 0.35, 0.3, 1.0) if not self.high_contrast else imgui.ImVec4(1.0, 0.25, 0.25, 1.0)

    @property
    def ok_color(self) -> imgui.ImVec4:
        return imgui.ImVec4(0.45, 0.85, 0.45, 1.0)

    @property
    def dim_color(self) -> imgui.ImVec4:
        return imgui.ImVec4(0.6, 0.62, 0.68, 1.0) if not self.high_contrast else imgui.ImVec4(0.85, 0.85, 0.85, 1.0)

    @property
    def accent_color(self) -> imgui.ImVec4:
        return imgui.ImVec4(1.0, 0.82, 0.25, 1.0)

    def notify(self, text: str) -> None:
        """A short notice: shown in the 3D view's corner for :data:`NOTICE_SECONDS`, kept in ``messages``."""
        self.messages.append(text)
        del self.messages[:-5]
        import time

        self.notices.append((text, self.clock() if self.clock else time.monotonic()))
        del self.notices[:-3]

    def live_notices(self, now: float) -> list[str]:
        """The notices still showing at ``now`` (older ones are dropped)."""
        self.notices[:] = [(t, at) for t, at in self.notices if now - at < NOTICE_SECONDS]
        return [t for t, _ in self.notices]


def text_color_hex() -> str:
    """The style's text colour as ``#rrggbb`` (what typeset formulas are drawn in, to match the text)."""
    col = imgui.get_style().color_(imgui.Col_.text)
    return "#{:02x}{:02x}{:02x}".format(*(round(255 * c) for c in (col.x, col.y, col.z)))


def elided(text: str, width: float) -> str:
    """``text`` cut to fit ``width`` (imgui units, the current font) with an ellipsis: a demo title or a
    story step in a narrow panel ends in "…" instead of under the scroll bar (the caller shows the
    whole text as a tooltip)."""
    if width <= 0 or imgui.calc_text_size(text).x <= width:
        return text
    lo, hi = 0, len(text)
    while lo < hi:  # the longest prefix that fits with the ellipsis
        mid = (lo + hi + 1) // 2
        if imgui.calc_text_size(text[:mid].rstrip() + "…").x <= width:
            lo = mid
        else:
            hi = mid - 1
    return text[:lo].rstrip() + "…"


def tooltip(text: str, disabled: bool = False) -> None:
    """A wrapped tooltip on the last item (``disabled``: also when that item is disabled)."""
    flags = imgui.HoveredFlags_.delay_short | (imgui.HoveredFlags_.allow_when_disabled if disabled else 0)
    if text and imgui.is_item_hovered(flags):
        imgui.begin_tooltip()
        imgui.push_text_wrap_pos(imgui.get_font_size() * 28)
        imgui.text_unformatted(text)
        imgui.pop_text_wrap_pos()
        imgui.end_tooltip()
