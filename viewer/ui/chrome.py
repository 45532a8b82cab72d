"""The window's chrome: the menu bar with its status text, and the two sidebars (controls, inspector).

:class:`Chrome` is mixed into :class:`viewer.app.App` and draws with the app's state (its live
demo, panels, catalogue, recorder); the app decides the layout and calls these once per frame.
"""

from __future__ import annotations

from typing import Any


class Chrome:
    """Menu bar and sidebars of :class:`viewer.app.App`."""

    def _menu(self) -> float:
        imgui = self.imgui
        if not imgui.begin_main_menu_bar():
            return 0.0
        height = imgui.get_window_height()
        if imgui.begin_menu("Demo"):
            for section, entries in self.catalog.sections.items():
                if section:
                    imgui.separator_text(section)
                for demo_id, title in entries:
                    if imgui.menu_item_simple(f"{title}##{demo_id}", selected=demo_id == self.live.demo_id):
                        self.switch(demo_id)
            imgui.separator()
            if imgui.menu_item_simple("Edit this demo's Python and GLSL"):
                from viewer.ui.editor import demo_files, open_in_editor

                files = demo_files(self.live.package_dir, self.live.shaders.root, self.live.demo_id)
                self.ui.notify(open_in_editor(files))
            imgui.end_menu()
        if imgui.begin_menu("View"):
            for label, keys, action, on in (
                ("Hide panels", "Tab", "toggle_ui", self.hide_ui),
                ("Fullscreen", "F11", "fullscreen", self.window.fullscreen),
                ("Lecture theme (large, high contrast)", "F2", "theme", self.ui.high_contrast),
                ("Reference view", "F3", "reference", self.reference.open),
                ("Keys and mouse", "F1", "help", self.show_help),
            ):
                if imgui.menu_item(label, keys, on)[0]:
                    self.do(action)
            imgui.end_menu()
        if imgui.begin_menu("Capture"):
            if imgui.menu_item_simple("Screenshot of the view", "F12"):
                self._shot = "view"
            if imgui.menu_item_simple("Screenshot with panels", "Shift+F12"):
                self._shot = "ui"
            if imgui.menu_item_simple(f"Record {self.recorder.seconds:g} s ({self.recorder.kind})"):
                self.recorder.start(self.live.demo_id, self.recorder.seconds)
            imgui.end_menu()
        if imgui.menu_item_simple("Reload (F5)"):
            self.do("reload")
        self._status_text()
        imgui.end_main_menu_bar()
        return height

    def _status_text(self) -> None:
        imgui, ui, live = self.imgui, self.ui, self.live
        ms = self.shown_frame_ms
        parts = [f"{ms:5.1f} ms ({1000.0 / max(ms, 1e-3):.0f} fps)"]
        if self.shown_scale < 1.0:
            parts.insert(0, f"render scale {self.shown_scale:.2f}")
        if self.recorder.active:
            parts.insert(0, "REC")
        elif self.recorder.status:
            parts.insert(0, self.recorder.status)
        rec = live.records[-1] if live.records else None
        text = "   ".join(parts)
        status = ""
        if self.ui_fault:
            status = f"UI: {self.ui_fault}"
        elif live.fault is not None:
            status = f"error: {live.fault.headline()}"
        elif rec is not None and rec.kind == "switch":
            status = f"loaded {rec.what} in {rec.seconds * 1000:.0f} ms"
        elif rec is not None and rec.kind == "framework":
            status = f"{rec.what} changed: restart cglab to use it"
        elif rec is not None:
            status = f"{rec.kind} reload {'ok' if rec.ok else 'FAILED'} in {rec.seconds * 1000:.0f} ms"
        full = f"{status}   {text}" if status else text
        width = imgui.calc_text_size(full).x
        imgui.same_line(max(imgui.get_window_width() - width - ui.px(12), imgui.get_cursor_pos_x() + ui.px(12)))
        if status:
            bad = bool(self.ui_fault) or live.fault is not None or (rec is not None and not rec.ok
                                                                    and rec.kind != "framework")
            color = ui.dim_color if rec is not None and rec.kind == "framework" and not bad else \
                ui.error_color if bad else ui.ok_color
            imgui.text_colored(color, status)
            imgui.same_line()
        imgui.text(text)

    def _sidebar(self, name: str, rect: Any, flags_extra: int = 0) -> float:
        imgui = self.imgui
        imgui.set_next_window_pos((rect.x, rect.y), imgui.Cond_.always)
        imgui.set_next_window_size((rect.w, rect.h), imgui.Cond_.always)
        wf = imgui.WindowFlags_
        # no_background: the app clears the sidebar with one scissored glClear (_clear_panels);
        # imgui's own background is a textured, blended quad, which costs llvmpipe ~2 ms per panel
        flags = (wf.no_move | wf.no_collapse | wf.no_title_bar | wf.no_saved_settings | wf.no_bring_to_front_on_focus
                 | wf.no_background)
        imgui.begin(name, None, flags | flags_extra)
        return imgui.get_window_width()

    def _left(self, layout: Any) -> None:
        imgui, ui, live = self.imgui, self.ui, self.live
        width = self._sidebar("Controls", layout.left)
        try:
            self._resized("left", width, layout.left.w)
            cls = live.demo_cls
            imgui.push_text_wrap_pos(0.0)
            imgui.text(cls.title if cls is not None else live.demo_id)
            imgui.pop_text_wrap_pos()
            flags = self.imgui.TreeNodeFlags_.default_open
            if imgui.collapsing_header("Demos", flags):
                chosen = self.catalog.draw(ui, live.demo_id)
                if chosen:
                    self.switch(chosen)
            if cls is not None and cls.stories and imgui.collapsing_header("Story", flags):
                self.lecture.draw_panel(ui, live)
            if imgui.collapsing_header("Parameters", flags):
                self.params.draw(ui, live)
            opened = imgui.collapsing_header("Presets and camera")
            ui.track("header:Presets and camera")
            if opened:
                self.presets.draw(ui, live)
            opened = imgui.collapsing_header("Capture")
            ui.track("header:Capture")
            if opened:
                self._capture_panel()
            if ui.messages:
                imgui.separator()
                imgui.push_text_wrap_pos(0.0)
                for m in ui.messages[-3:]:
                    imgui.text_colored(ui.dim_color, m)
                imgui.pop_text_wrap_pos()
        finally:
            imgui.end()

    def _capture_panel(self) -> None:
        imgui, ui, rec = self.imgui, self.ui, self.recorder
        if imgui.button("Screenshot (F12)"):
            self._shot = "view"
        ui.track("capture:shot")
        imgui.same_line()
        if imgui.button("with panels"):
            self._shot = "ui"
        kinds = ["gif", "png"]
        _, i = imgui.combo("format", kinds.index(rec.kind), ["GIF", "PNG sequence"])
        rec.kind = kinds[i]
        _, rec.seconds = imgui.slider_float("seconds", rec.seconds, 1.0, 30.0, "%.0f s")
        if not rec.active and imgui.button(f"Record {rec.seconds:.0f} s"):
            rec.start(self.live.demo_id, rec.seconds)
        elif rec.active and imgui.button("Stop recording"):
            rec.stop()
        ui.track("capture:record")
        imgui.text_colored(ui.dim_color, f"or hold R; files go to {self.shots_dir}")
        if rec.status:
            imgui.text_wrapped(rec.status)

    def _right(self, layout: Any) -> None:
        from viewer.ui.panels import draw_info, draw_reload_log

        imgui, ui, live = self.imgui, self.ui, self.live
        width = self._sidebar("Inspector", layout.right)
        try:
            self._resized("right", width, layout.right.w)
            _, self.reference.open = imgui.checkbox("Reference view: GPU vs CPU (F3)", self.reference.open)
            ui.track("reference:toggle")
            if imgui.begin_tab_bar("inspector"):
                want, self.tab_request = self.tab_request, None

                def tab(label: str) -> bool:
                    flags = imgui.TabItemFlags_.set_selected if want == label else 0
                    selected = imgui.begin_tab_item(label, None, flags)[0]
                    ui.track(f"tab:{label}")
                    return selected

                if tab("Notes"):
                    imgui.begin_child("notes")
                    self.notes.draw(ui, live.demo_cls, self.window.formulas)
                    imgui.end_child()
                    imgui.end_tab_item()
                if tab("Numbers"):
                    draw_info(ui, live, layout.view_size())
                    imgui.end_tab_item()
                if tab("Explain"):
                    imgui.begin_child("explain")
                    self.inspector.draw_panel(ui, self.window.formulas)
                    imgui.end_child()
                    imgui.end_tab_item()
                if tab("Reloads"):
                    backend = self.hot.watcher.backend if self.hot is not None else "off"
                    if draw_reload_log(ui, list(live.records), backend):
                        self.do("reload")
                    imgui.end_tab_item()
                imgui.end_tab_bar()
        finally:
            imgui.end()

    def _resized(self, side: str, width: float, expected: float) -> None:
        """Keep a sidebar's width when the user drags its edge."""
        if abs(width - expected) > 1.0:
            k = self.ui.scale * (1.25 if self.ui.high_contrast else 1.0)
            if side == "left":
                self.left_w = max(width / k, 160.0)
            else:
                self.right_w = max(width / k, 160.0)

    def _background(self) -> tuple[float, float, float]:
        """The window's colour behind the view and the bands (F2's theme: black)."""
        return (0.0, 0.0, 0.0) if self.ui.high_contrast else (0.07, 0.075, 0.09)

    def _clear_panels(self, layout: Any, only: tuple[int, ...] | None = None) -> None:
        """Paint the background of the UI's regions beside the view (``only``: these indices of
        ``layout.regions()``; None: the sidebars, which draw no imgui background of their own)."""
        if self.hide_ui and only is None:
            return
        ctx = self.ctx
        panel = self.imgui.get_style().color_(self.imgui.Col_.window_bg)
        bg = self._background()
        for i, (rect, sidebar) in enumerate(layout.regions()):
            if (only is None and not sidebar) or (only is not None and i not in only):
                continue
            vp = layout.gl_rect(rect)
            ctx.scissor = vp
            ctx.screen.clear(*((panel.x, panel.y, panel.z) if sidebar else bg), 1.0, viewport=vp)
        ctx.scissor = None

    def _draw_notices(self, layout: Any) -> None:
        """Recent notices (screenshot saved, reload, preset errors) in the view's top-right corner."""
        imgui, ui = self.imgui, self.ui
        texts = ui.live_notices(self.clock())
        if not texts:
            return
        view = layout.view
        imgui.set_next_window_pos((view.x + view.w - ui.px(10), view.y + ui.px(10)), imgui.Cond_.always, (1.0, 0.0))
        imgui.set_next_window_bg_alpha(0.85)
        wf = imgui.WindowFlags_
        imgui.begin("##notices", None, wf.no_decoration | wf.no_inputs | wf.no_saved_settings | wf.always_auto_resize
                    | wf.no_focus_on_appearing | wf.no_nav)
        imgui.push_text_wrap_pos(min(view.w * 0.6, ui.px(520)))
        for text in texts:
            bad = "FAILED" in text or "error" in text.lower() or "not " in text
            imgui.text_colored(ui.error_color if bad else ui.ok_color, text)
        imgui.pop_text_wrap_pos()
        ui.track("notices")
        imgui.end()

    def _inspect_click(self, layout: Any) -> bool:
        """With the inspector on, a left click in the view pins that pixel (and is nobody else's)."""
        imgui = self.imgui
        io = imgui.get_io()
        if not self.inspector.active or io.want_capture_mouse or not imgui.is_mouse_clicked(0):
            return False
        if not layout.view.contains(io.mouse_pos.x, io.mouse_pos.y):
            return False
        x, y = layout.to_view(io.mouse_pos.x, io.mouse_pos.y)
        if self.inspector.click(x, y, layout.view_size()):
            self.tab_request = "Explain"
            return True
        return False
