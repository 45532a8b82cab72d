"""When the window draws: sleeping while nothing changes, the frame budget, frame statistics.

:class:`Pacing` is mixed into :class:`viewer.app.App`. With no input, no changed value, no saved
file, no recording, no notice and no pending refinement the window sleeps in glfw's wait (so an
idle viewer costs about 1 % of a core) and wakes every :data:`IDLE_WAIT` seconds for the file
watcher; ``--frames N --orbit --frame-stats`` measures frame times while orbiting and the idle
CPU afterwards.
"""

from __future__ import annotations

import time
from typing import Any

CALM_FRAMES = 4  # frames drawn after the last activity before the window may sleep (imgui settles)
IDLE_WAIT = 0.25  # s: how often a sleeping window wakes to look at the file watcher
UI_REFRESH = 0.1  # s: a still UI is built again at least this often (the top bar, counters, notices' age)


class Pacing:
    """Sleeping, activity and frame statistics of :class:`viewer.app.App`."""

    def busy(self) -> bool:
        """Something will change the picture without input: a recording, a progressive demo, a
        reference-view evaluation waiting to run, or a frame too recent for imgui to have settled."""
        if self._calm < CALM_FRAMES or self.recorder.active or self._shot is not None:
            return True
        if self.ui.notices and self.ui.live_notices(self.clock()):  # a notice shows: draw until it has gone
            return True
        if self.budget.owed(self.clock()):  # still interacting, or the full-resolution frame is owed
            return True
        demo = self.live.demo
        if demo is not None and not self.live.paused and self.live.call("pending", default=False, pause=False):
            return True
        ref = self.reference
        return bool(ref.open and ref._pending_key is not None and ref._pending_key != ref._key)

    def idle_step(self) -> bool:
        """Sleep until input, a saved file or :data:`IDLE_WAIT`; True when something happened (draw a frame).

        This is what keeps an idle window near 0 % CPU: no frame is drawn while nothing changes.
        """
        if self.window.wait(IDLE_WAIT):
            self._calm = 0
            return True
        if self.hot is not None:
            records = self.hot.pump()
            for rec in records:
                self.ui.notify(rec.line())
            if records:
                self._calm = 0
                return True
        return False

    def _ui_still(self) -> bool:
        """Whether this frame may skip building the UI (imgui's frame, the panels' Python): the last
        build changed nothing (``PanelReuse.settled``: imgui has settled), nothing waits in imgui's
        input queue (no key, click or pointer move), no button is held, no text field is active,
        nothing the panels show has changed (``_still_key``) and the last build is under
        :data:`UI_REFRESH` old."""
        from imgui_bundle import imgui

        key = self._still_key()
        still = (self.panels.enabled and self.panels.settled and self._calm >= CALM_FRAMES and key == self._built_key
                 and time.perf_counter() - self._built_at < UI_REFRESH
                 and imgui.get_current_context().input_events_queue.size() == 0)
        if still:
            io = imgui.get_io()
            still = not io.want_text_input and not any(io.mouse_down[:3])
        if not still:
            self._built_key, self._built_at = key, time.perf_counter()
        return still

    def _state(self) -> tuple:
        """What the user changed without moving the pointer: the demo, its values, a reload, the story."""
        return (self.live.demo_id, self.live.generation, self.live.reload_generation, len(self.live.records),
                self.hide_ui, self.ui.high_contrast, self.lecture.story, self.lecture.step)

    def _ui_generations(self) -> tuple[int, int]:
        """Counters of the textures the UI shows whose pixels change in place (formulas, F3's pictures)."""
        return self.window.formulas.generation, self.reference.generation

    def _still_key(self) -> tuple:
        """What the panels show that may change without input to imgui."""
        ui = self.ui
        return (self._state(), len(ui.messages), len(ui.notices), self.ui_fault, self.live.fault, self.live.paused,
                self._ui_generations(), self.window.fb_size, self.reference.open, self.reference.evaluations,
                self.show_help, self.tab_request, self._shot, self.inspector.active, self.inspector.pin,
                self.shown_frame_ms, self.recorder.active)

    def orbit_step(self) -> None:
        """What a drag does each frame (``--orbit``, the benchmarks): turn the camera, say the user is
        interacting, and move imgui's pointer over the view as a real drag's events do (so the UI is
        built every frame, as it is while a student drags)."""
        self.live.camera.orbit(1.5, 0.0)
        self.budget.input(self.clock())
        layout = getattr(self, "layout", None)
        if layout is not None:
            v = layout.view
            self.imgui.get_io().add_mouse_pos_event(v.x + v.w / 2 + self.frame_index % 2, v.y + v.h / 2)

    def _note_activity(self, io: Any) -> None:
        """Count calm frames: none while the mouse moves or a button is down, or the state changed."""
        state = self._state()
        moving = io.mouse_delta.x != 0 or io.mouse_delta.y != 0 or any(io.mouse_down[:3])
        if moving or state[1:3] != self._last_state[1:3]:
            self.budget.input(self.clock())  # a drag or a changed value: coarse frames may follow
        if moving or state != self._last_state:
            self._calm = 0
        else:
            self._calm += 1
        self._last_state = state

    def _print_frame_stats(self, times: list[float], scales: list[float], idle_s: float = 5.0) -> None:
        """One JSON line: frame times while orbiting, the mean render scale, and the share of one
        core used over ``idle_s`` seconds of doing nothing afterwards (the window sleeping)."""
        import json

        import numpy as np

        t = np.asarray(times[1:] or times or [0.0])  # the first frame pays for compiling shaders
        self.budget = type(self.budget)(self.budget.target_ms)  # input has stopped
        cpu0, wall0 = time.process_time(), time.perf_counter()
        while time.perf_counter() - wall0 < idle_s:
            if self.busy():
                self.step()
            else:
                self.idle_step()
        idle = (time.process_time() - cpu0) / max(time.perf_counter() - wall0, 1e-9)
        print(json.dumps({"demo": self.live.demo_id, "frames": len(times), "median_ms": round(float(np.median(t)), 2),
                          "p95_ms": round(float(np.percentile(t, 95)), 2),
                          "mean_render_scale": round(float(np.mean(scales or [1.0])), 3),
                          "idle_cpu": round(float(idle), 4)}), flush=True)
