"""The real window under Xvfb: glfw, moderngl, imgui-bundle's native backends, the real panels.

Why not Dear ImGui's test engine: from Python it only runs inside Hello ImGui / ImmApp's runner,
which hands the GIL between the GUI thread and the engine's test coroutine thread; with an
app's own glfw loop ``test_engine.start`` freezes (imgui-bundle issue #149 and the
``test_engine.create_context`` docstring). The viewer runs its own loop, so these tests do
what the engine does underneath: they find each widget's rectangle (the panels record it
through :class:`viewer.ui.probe.ItemProbe`), move the real pointer there (``glfw.set_cursor_pos``,
so the X server and GLFW's callbacks see it) and feed buttons and keys into Dear ImGui's input
queue (``io.add_mouse_button_event``, ``io.add_key_event``). The real widgets then react as to
a user, and the assertions are on the app's state and on the pixels of the 3D view.

The demos are two tiny ones from tests/data/reload_demo, copied to a temporary package, so the
tests neither depend on nor touch the lecture demos; one smoke test opens the real default
demo through ``cglab run`` in a subprocess.
"""
from __future__ import annotations

import itertools
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.timeout(90)


def test_window_draws_the_demo_through_its_frame(drv):
    app = drv.app
    assert app.live.demo_id == "tiny" and app.live.fault is None
    img = drv.view_pixels()
    vp = app.layout.view_viewport()
    assert img.shape == (vp[3], vp[2], 3)
    assert np.abs(img[vp[3] // 2, vp[2] // 2].astype(int) - [128, 64, 128]).max() <= 2
    assert app.layout.left is not None and vp[0] > 0, "the view starts right of the controls"


def test_picker_switches_demo(drv):
    before = drv.view_pixels()
    drv.click("demo:swatch")
    assert drv.app.live.demo_id == "swatch" and drv.app.live.fault is None
    assert not np.array_equal(drv.view_pixels(), before)
    drv.click("demo:tiny")
    assert drv.app.live.demo_id == "tiny"


def test_dragging_a_slider_changes_the_value_and_the_pixels(drv):
    app = drv.app
    before = drv.view_pixels()
    x0, y0, x1, y1 = drv.probe.rect("param:red")
    drv.drag(((x0 + x1) / 2, (y0 + y1) / 2), ((x1 - x0) * 0.45, 0))
    assert app.live.values["red"] > 0.8
    after = drv.view_pixels()
    assert after[5, 5, 0] > before[5, 5, 0] + 60
    drv.click("param_reset:red")
    assert app.live.values["red"] == 0.5


def test_invalid_combination_is_refused_and_shown(drv, monkeypatch):
    app = drv.app
    cls = app.live.demo_cls

    def validate(values):
        from viewer.params import ParamError

        if values["red"] > 0.9:
            raise ParamError("red above 0.9 is refused by this test")

    monkeypatch.setattr(cls, "validate", classmethod(lambda c, v: validate(v)))
    x0, y0, x1, y1 = drv.probe.rect("param:red")
    drv.drag(((x0 + x1) / 2, (y0 + y1) / 2), ((x1 - x0) * 0.6, 0))
    assert app.live.values["red"] <= 0.9, "the last valid value is kept"
    assert "refused" in app.params.error


def test_story_steps_with_presentation_keys(drv):
    app, K = drv.app, drv.imgui.Key
    drv.key(K.page_down)
    assert app.lecture.story == "steps" and app.lecture.step == 0
    drv.frames(1)
    assert "caption" in drv.probe.items
    first = drv.view_pixels()
    drv.key(K.page_down)
    assert app.lecture.step == 1 and app.live.values["red"] == 1.0
    drv.key(K.right_arrow)
    assert app.lecture.step == 2 and app.live.values["dim"] is True
    assert not np.array_equal(drv.view_pixels(), first)
    drv.key(K.left_arrow)
    drv.key(K.page_up)
    assert app.lecture.step == 0 and app.live.values["red"] == 0.5
    drv.click("story:next")
    assert app.lecture.step == 1


def test_story_caption_has_its_own_band_and_the_last_step_says_so(drv):
    app, K = drv.app, drv.imgui.Key
    app.lecture.start(app.live, "steps")
    drv.frames(2)
    lay = app.layout
    assert lay.caption is not None, "a story step reserves a caption band"
    assert lay.caption.y >= lay.view.y + lay.view.h - 0.5, "the caption is under the view, never over it"
    _, y0, _, _ = drv.probe.rect("caption")
    assert y0 >= lay.view.y + lay.view.h - 1.0
    for _ in range(3):
        drv.key(K.right_arrow)
    assert app.lecture.step == 2 and "(last)" in app.lecture.caption_text(app.live)
    assert "last step" in (app.lecture.go(app.live, +1) or ""), "Right on the last step says so"
    app.lecture.start(app.live, None)
    drv.frames(2)
    assert app.layout.caption is None


def test_reference_view_shows_cpu_gpu_and_diff(drv):
    app = drv.app
    drv.click("reference:toggle")
    assert app.reference.open
    drv.frames(3)
    res = app.reference.result
    assert res is not None and not res.error, res
    assert res.passed and res.value == 0.0
    assert len(app.reference._textures) == 3 and "ref:image:2" in drv.probe.items
    dock, view = app.layout.dock, app.layout.view
    assert dock is not None and dock.y >= view.y + view.h - 0.5, "F3 docks under the view, never over it"
    assert app.reference.heat_limit == pytest.approx(2 / 255), "white in the heat map = the check's tolerance"
    n = app.reference.evaluations
    app.live.set_values({"red": 0.9})  # live values: a change re-evaluates (throttled)
    drv.clock.advance(0.3)
    drv.frames(2)
    assert app.reference.evaluations > n and app.reference.result.passed
    drv.click("ref:mode:1")
    drv.clock.advance(0.3)
    drv.frames(2)
    assert app.reference.mode == 1 and app.reference.result.passed
    drv.key(drv.imgui.Key.f3)
    assert not app.reference.open


def test_screenshots_never_overwrite(env, drv):
    _, root = env
    K = drv.imgui.Key
    drv.key(K.f12)
    drv.key(K.f12)
    drv.key(K.f12, K.mod_shift)
    shots = sorted((root / "shots").glob("*.png"))
    assert len(shots) >= 3, shots
    from PIL import Image

    sizes = {Image.open(p).size for p in shots}
    vp = drv.app.layout.view_viewport()
    assert (vp[2], vp[3]) in sizes and tuple(drv.app.window.fb_size) in sizes
    names = [p.name for p in shots]
    assert len(set(names)) == len(names)


def test_camera_orbit_zoom_and_reset(drv):
    app = drv.app
    drv.click("demo:swatch")
    cam = app.live.camera
    view = app.layout.view
    yaw, dist = cam.yaw, cam.distance
    before = drv.view_pixels()
    drv.drag((view.x + view.w * 0.8, view.y + view.h * 0.8), (120, 0))
    assert cam.yaw != yaw
    assert not np.array_equal(drv.view_pixels(), before)
    drv.move(view.x + view.w / 2, view.y + view.h / 2)
    drv.io.add_mouse_wheel_event(0.0, 2.0)
    drv.frames(2)
    assert cam.distance < dist
    drv.key(drv.imgui.Key.c)
    assert cam.yaw == yaw and cam.distance == dist
    x0, y0, x1, y1 = drv.probe.rect("param:size")  # a drag that starts on a panel is the panel's
    drv.drag(((x0 + x1) / 2, (y0 + y1) / 2), (-(x1 - x0) * 0.3, 0))
    assert cam.yaw == yaw and app.live.values["size"] < 0.8


def test_demo_takes_its_own_drag(drv):
    app = drv.app
    drv.click("demo:swatch")
    view = app.layout.view
    yaw = app.live.camera.yaw
    drv.drag((view.x + view.w / 2, view.y + view.h / 2), (view.w * 0.2, 0))
    assert app.live.camera.yaw == yaw, "mouse_press returned updates: the camera must not move"
    assert app.live.values["handle"][0] > 0.3


def test_a_drag_refreshes_the_reference_view(drv):
    """Hooks return updates and the session applies them: the generation moves, so F3's comparison
    is re-run after a drag instead of showing the values from before it (it did, when hooks wrote
    the values themselves)."""
    app = drv.app
    app.reference.open, app.reference.mode = True, 0  # mode 0: the live values (1 is the defaults)
    drv.frames(3)
    n, gen = app.reference.evaluations, app.live.generation
    app.reference.open = False  # its panel floats over the view: out of the drag's way
    drv.frames(1)
    view = app.layout.view
    drv.drag((view.x + view.w / 2, view.y + view.h / 2), (view.w * 0.3, 0))
    assert app.live.values["red"] > 0.6 and app.live.generation > gen, "the drag's updates were applied"
    app.reference.open = True
    for _ in range(3):  # past the throttle and the quiet time a slow check waits for
        drv.clock.advance(1.0)
        drv.frames(1)
    assert app.reference.evaluations > n, "the reference view re-ran after the drag"
    app.reference.open = False


def test_lecture_mode_hides_panels_and_shows_help(drv):
    app, K = drv.app, drv.imgui.Key
    drv.key(K.tab)
    assert app.hide_ui and app.layout.left is None
    assert app.layout.view_viewport() == (0, 0, *app.window.fb_size)
    drv.key(K.f1)
    assert app.show_help
    drv.key(K.escape)
    assert not app.show_help
    drv.key(K.f2)
    assert app.ui.high_contrast
    drv.key(K.f2)
    drv.key(K.h)
    assert not app.hide_ui


def test_broken_shader_shows_error_panel_and_recovers(env, drv):
    _, root = env
    app = drv.app
    tint = root / "shaders" / "common" / "tint.glsl"
    good = tint.read_text()
    before = drv.view_pixels()
    tint.write_text(good.replace("return vec3(", "return nope + vec3("))
    _wait(drv, lambda: app.live.fault is not None)
    assert app.live.fault.location == "shaders/common/tint.glsl:3"
    drv.frames(1)
    assert "error:shader" in drv.probe.items
    assert np.array_equal(drv.view_pixels(), before), "the last good program keeps drawing"
    tint.write_text(good.replace("0.5", "0.9"))
    _wait(drv, lambda: app.live.fault is None)
    drv.frames(1)
    assert "error:shader" not in drv.probe.items
    assert not np.array_equal(drv.view_pixels(), before)
    tint.write_text(good)
    _wait(drv, lambda: app.live.records and "tint" in app.live.records[-1].what and app.live.records[-1].ok)


def test_exception_in_render_after_a_reload_keeps_the_last_good_version(env, drv):
    """An edit that imports and sets up but raises in render (``self.values`` -> ``self.valuez``)
    used to reload "ok" and blank the view; the last good instance now keeps drawing."""
    _, root = env
    app = drv.app
    module = root / "pkgs" / app.config.demo_package / "tiny.py"
    good = module.read_text()
    before = drv.view_pixels()
    module.write_text(good.replace("v = self.values\n", "v = self.valuez\n", 1))
    _wait(drv, lambda: app.live.fault is not None)
    assert app.live.fault.stage == "render" and "valuez" in app.live.fault.message
    drv.frames(3)  # the app keeps running, and so does the last good version of the demo
    assert not app.live.paused and "error:render" in drv.probe.items
    assert np.array_equal(drv.view_pixels(), before), "the view shows the last good version, not a blank"
    module.write_text(good)
    _wait(drv, lambda: not app.live.paused and app.live.fault is None)


def test_points_rows_can_be_added_and_removed(drv):
    app = drv.app
    drv.click("demo:swatch")
    assert len(app.live.values["marks"]) == 2
    drv.click("points_add:marks")
    assert len(app.live.values["marks"]) == 3
    drv.click("points_remove:marks:0")
    marks = app.live.values["marks"]
    assert len(marks) == 2 and marks[0].tolist() == [0.5, 0.5]


def test_next_and_previous_demo_keys(drv):
    app, K = drv.app, drv.imgui.Key
    order = app.catalog.ordered_ids()
    i = order.index(app.live.demo_id)
    drv.key(K.n)
    assert app.live.demo_id == order[(i + 1) % len(order)]
    drv.key(K.left_arrow, K.mod_ctrl)
    assert app.live.demo_id == order[i]


def test_preset_save_asks_before_overwriting_and_loads(drv):
    app = drv.app
    if "header:Presets and camera" not in drv.probe.items:
        drv.frames(1)
    drv.click("header:Presets and camera")  # the section starts closed
    path = app.presets.path()
    if path.exists():
        path.unlink()
    app.live.set_values({"red": 0.75})
    drv.click("preset:save")
    assert path.exists()
    first = path.read_text()
    app.live.set_values({"red": 0.25})
    drv.click("preset:save")  # the file exists: a confirmation dialog, nothing written yet
    assert path.read_text() == first and "preset:cancel" in drv.probe.items
    drv.click("preset:cancel")
    assert path.read_text() == first
    drv.click("preset:save")
    drv.click("preset:overwrite")
    assert path.read_text() != first
    app.live.set_values({"red": 0.6})
    drv.click(f"preset:load:{path.name}")
    assert app.live.values["red"] == 0.25
    drv.click("header:Presets and camera")


def test_recording_while_r_is_held_writes_a_gif(env, drv):
    _, root = env
    app, K = drv.app, drv.imgui.Key
    app.recorder.fps = 60.0
    drv.io.add_key_event(K.r, True)
    drv.frames(6)
    assert app.recorder.active
    drv.io.add_key_event(K.r, False)
    drv.frames(2)
    assert not app.recorder.active
    app.recorder.join()
    gifs = list((root / "shots").glob("*.gif"))
    assert gifs and "wrote" in app.recorder.status, app.recorder.status
    from PIL import Image

    assert app.recorder.count >= 3
    with Image.open(gifs[0]) as im:  # Pillow merges identical frames: this demo does not move
        im.seek(im.n_frames - 1)
        assert im.size[0] <= app.recorder.max_width


def _wait(drv, cond, timeout: float = 5.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        drv.frames(1)
        if cond():
            return
        time.sleep(0.01)
    raise AssertionError("condition not met in time")


def test_cglab_run_opens_the_real_default_demo(xdisplay, tmp_path):
    """The console entry point with the lecture demos: a few frames, then a clean exit."""
    env = dict(os.environ, DISPLAY=xdisplay)
    exe = Path(sys.executable).with_name("cglab")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "viewer"]
    proc = subprocess.run([*cmd, "run", "projection", "--story", "tour", "--frames", "3", "--shots-dir",
                           str(tmp_path)], env=env, cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "first frame" in proc.stdout, proc.stdout


def test_cglab_run_orbit_frame_stats_prints_one_json_line(xdisplay, tmp_path):
    """`--frames N --orbit --frame-stats`: frame times while orbiting, render scale, idle CPU after."""
    import json

    env = dict(os.environ, DISPLAY=xdisplay)
    exe = Path(sys.executable).with_name("cglab")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "viewer"]
    proc = subprocess.run([*cmd, "run", "ray_tracing", "--frames", "6", "--orbit", "--frame-stats"], env=env,
                          cwd=tmp_path, capture_output=True, text=True, timeout=90)
    assert proc.returncode == 0, proc.stderr[-2000:]
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("{"))
    stats = json.loads(line)
    assert set(stats) == {"demo", "frames", "median_ms", "p95_ms", "mean_render_scale", "idle_cpu"}
    assert stats["frames"] == 6 and 0.0 < stats["mean_render_scale"] <= 1.0 and 0.0 <= stats["idle_cpu"] <= 1.0


def test_fullscreen_toggle_resizes_the_view(drv):
    app, K = drv.app, drv.imgui.Key
    before = app.layout.fb_size
    drv.key(K.f11)
    drv.frames(3)
    assert app.window.fullscreen
    full = app.layout.fb_size
    drv.key(K.f11)
    drv.frames(3)
    assert not app.window.fullscreen and app.layout.fb_size == before
    assert full[0] >= before[0] and full[1] >= before[1]
    vp = app.layout.view_viewport()
    assert vp[0] + vp[2] <= before[0] and vp[1] + vp[3] <= before[1]


def test_hidpi_layout_maps_window_units_to_framebuffer_pixels():
    """No HiDPI display here: the arithmetic the window relies on, with a 2x framebuffer."""
    from viewer.ui.layout import compute_layout

    lay = compute_layout((1280.0, 720.0), (2560, 1440), 20.0, 300.0, 350.0, False)
    assert lay.view.x == 300.0 and lay.view.w == 1280.0 - 650.0
    x, y, w, h = lay.view_viewport()
    assert (x, w) == (600, 2 * 630) and h == 2 * 700 and y == 0, "GL origin is bottom-left"
    assert lay.to_view(300.0 + 10, 20.0 + 5) == (20.0, 10.0), "demo coordinates are framebuffer pixels"
    assert lay.view_size() == (1260, 1400)
    hidden = compute_layout((1280.0, 720.0), (2560, 1440), 20.0, 300.0, 350.0, True)
    assert hidden.view_viewport() == (0, 0, 2560, 1440)
    narrow = compute_layout((800.0, 600.0), (800, 600), 20.0, 500.0, 500.0, False)
    assert narrow.view.w >= 0.38 * 800 - 1, "sidebars never take the whole window"


def test_a_caption_band_shrinks_the_view_instead_of_covering_it():
    from viewer.ui.layout import compute_layout

    bare = compute_layout((1024.0, 640.0), (1024, 640), 20.0, 300.0, 320.0, False)
    lay = compute_layout((1024.0, 640.0), (1024, 640), 20.0, 300.0, 320.0, False, caption_h=120.0)
    assert lay.caption is not None and lay.view.h == bare.view.h - 120.0
    assert lay.caption.y >= lay.view.y + lay.view.h and lay.caption.w == lay.view.w, "under the view, not over it"
    capped = compute_layout((1024.0, 640.0), (1024, 640), 20.0, 300.0, 320.0, True, caption_h=900.0)
    assert capped.caption.h <= 0.45 * 640 and capped.view.h >= 0.55 * 640 - 1


def test_recorder_stops_by_itself_after_n_seconds(tmp_path):
    from viewer.ui.capture import Recorder

    rec = Recorder(tmp_path, fps=10.0)
    rec.start("demo", seconds=1.0, now=0.0)
    frame = np.zeros((48, 64, 3), dtype=np.uint8)
    t = 0.0
    while rec.active and t < 5:
        if rec.wants_frame(t):
            frame[:] = int(t * 50)
            rec.add(frame, now=t)
        t += 0.02
    assert not rec.active and 10 <= rec.count <= 12
    rec.join()
    assert len(list(tmp_path.glob("demo-*.gif"))) == 1 and "wrote" in rec.status


def test_notes_show_typeset_formulas_not_source(drv):
    """The Notes tab draws each $...$ as a typeset image (viewer.typeset), at the UI's font size."""
    app = drv.app
    for tab in ("Numbers", "Reloads", "Notes"):
        drv.click(f"tab:{tab}")
    formulas = app.window.formulas
    drv.frames(2)
    formulas.wait()
    drv.frames(3)
    assert formulas._textures, "the tiny demo's formula was uploaded as a texture and drawn"
    assert not formulas.errors and not app.ui_fault
    ((_, (w, h)),) = formulas._textures.values()
    assert 8 < h < 80 and w > h, (w, h)
    drv.click("demo:swatch")
    drv.click("tab:Numbers")
    drv.frames(2)
    assert not app.ui_fault and app.live.fault is None


def test_file_parameter_is_typed_and_checked(env, drv):
    _, root = env
    app, K = drv.app, drv.imgui.Key
    drv.click("demo:swatch")
    good = root / "notes.txt"
    good.write_text("hello\n")

    def type_path(text: str) -> None:
        drv.click("param:notes_file")
        drv.key(K.a, K.mod_ctrl)  # select what is there, then replace it
        drv.io.add_input_characters_utf8(text)
        drv.frames(1)
        drv.key(K.enter)

    type_path(str(root / "missing.txt"))
    assert app.live.values["notes_file"] == "" and "does not exist" in app.params.error
    type_path(str(good))
    assert app.live.values["notes_file"] == str(good.resolve()) and not app.params.error


def test_a_slow_reference_check_waits_to_be_asked(drv):
    app = drv.app
    ref = app.reference
    ref.open = True
    drv.frames(3)
    assert ref.result is not None
    old_manual, ref.manual = ref.manual, 0.0  # pretend every evaluation is too slow to follow changes
    try:
        n = ref.evaluations
        app.live.set_values({"red": 0.8})
        drv.clock.advance(0.3)
        drv.frames(3)
        assert ref.evaluations == n
        drv.click("ref:evaluate")
        drv.frames(1)
        assert ref.evaluations == n + 1
    finally:
        ref.manual = old_manual
        ref.open = False


def test_an_idle_window_sleeps_and_wakes_for_a_saved_file(env, drv):
    """No input, no change: after a few calm frames the app is not busy and draws nothing; a saved
    shader wakes it (issue: bezier used 137 % CPU idle, redrawing forever)."""
    _, root = env
    app = drv.app
    drv.clock.advance(5.0)  # past the frame budget's settling time and any notice of an earlier test
    drv.frames(6)
    assert app._calm >= 4 and not app.busy(), "calm frames: nothing left to draw"
    n = app.frame_index
    assert app.idle_step() is False and app.frame_index == n, "slept through the wait, drew nothing"
    tint = root / "shaders" / "common" / "tint.glsl"
    good = tint.read_text()
    try:
        tint.write_text(good.replace("0.5", "0.4", 1))
        woke = any(app.idle_step() for _ in range(20))
        assert woke, "a saved file wakes the sleeping window"
        assert app.busy(), "and it draws the next frames"
    finally:
        tint.write_text(good)
        for _ in range(20):
            if app.idle_step():
                break
        drv.frames(2)


def test_inspector_pins_a_pixel_and_follows_a_slider(drv):
    """I turns the inspector on; a click in the view pins a pixel (the demo does not get it); the
    Explain tab shows the steps, the CPU's and the GPU's values; a slider change updates them."""
    app, K = drv.app, drv.imgui.Key
    drv.key(K.i)
    assert app.inspector.active
    red = app.live.values["red"]
    view = app.layout.view
    drv.move(view.x + view.w * 0.3, view.y + view.h * 0.4)
    drv.io.add_mouse_button_event(0, True)
    drv.frames(1)
    drv.io.add_mouse_button_event(0, False)
    drv.frames(3)
    assert app.inspector.pin is not None and app.live.values["red"] == red, "the click pinned, the demo got nothing"
    expl = app.inspector.explanation
    assert expl is not None and len(expl.steps) == 3 and "explain:step:1" in drv.probe.items
    assert app.inspector.gpu is not None and expl.agrees(app.inspector.gpu), (expl.value, app.inspector.gpu)
    app.live.set_values({"red": 0.9})
    drv.frames(3)
    assert app.inspector.explanation.value[0] == pytest.approx(round(0.9 * 255) / 255)
    assert abs(app.inspector.gpu[0] - 0.9) < 2 / 255, "the GPU value was read again after the change"
    drv.key(K.i)
    assert not app.inspector.active and app.inspector.pin is not None, "the pin stays for the tab"
    app.inspector.pin = None


def test_a_notice_shows_in_the_view_then_goes(drv):
    app = drv.app
    app.ui.notify("saved /tmp/x.png")
    drv.frames(2)
    assert "notices" in drv.probe.items
    x0, y0, x1, _y1 = drv.probe.rect("notices")
    view = app.layout.view
    assert view.x <= x0 and x1 <= view.x + view.w + 1 and view.y <= y0, "in the view's corner"
    assert app.busy(), "drawn until it has gone"
    drv.clock.advance(4.0)
    drv.frames(1)
    assert not app.ui.live_notices(app.clock())


def test_editor_command_uses_visual_then_editor_then_the_opener(tmp_path):
    from viewer.ui.editor import demo_files, editor_command

    files = [tmp_path / "demo.py", tmp_path / "a.frag"]
    assert editor_command(files, {"VISUAL": "code -w", "EDITOR": "vim"}) == [["code", "-w", *map(str, files)]]
    assert editor_command(files, {"EDITOR": "gedit"})[0][0] == "gedit"
    assert editor_command(files, {}) == [["xdg-open", str(files[0])], ["xdg-open", str(files[1])]]
    from viewer.paths import SHADER_ROOT

    repo_demos = SHADER_ROOT.parent / "demos"
    got = demo_files(repo_demos, SHADER_ROOT, "shading")
    assert got[0].name == "demo.py" and any(p.suffix == ".frag" for p in got)


def test_preset_file_dialogs_load_anywhere_and_never_overwrite_silently(env, drv, tmp_path):
    """The desktop's file dialog (portable-file-dialogs) is stood in for by a finished request."""
    app = drv.app
    panel = app.presets

    class Done:
        def __init__(self, result):
            self._result = result

        def ready(self, timeout=0):
            return True

        def result(self):
            return self._result

    elsewhere = tmp_path / "far" / "away.json"
    elsewhere.parent.mkdir()
    app.live.set_values({"red": 0.3})
    panel._dialog = ("save", Done(str(elsewhere)))
    assert panel.poll_dialog(app.live) is False and elsewhere.exists(), "saved where the dialog said"
    app.live.set_values({"red": 0.7})
    panel._dialog = ("open", Done([str(elsewhere)]))
    panel.poll_dialog(app.live)
    assert app.live.values["red"] == 0.3, "loaded from where the dialog said"
    before = elsewhere.read_text()
    app.live.set_values({"red": 0.9})
    panel._dialog = ("save", Done(str(elsewhere)))
    assert panel.poll_dialog(app.live) is True and panel.confirm is not None, "an existing file: ask first"
    assert elsewhere.read_text() == before
    panel.confirm = None
    panel._dialog = ("open", Done([]))  # cancelled
    assert panel.poll_dialog(app.live) is False


def test_frame_budget_lowers_the_scale_while_dragging_and_refines_after():
    from viewer.ui.budget import SETTLE_S, FrameBudget

    b = FrameBudget(target_ms=50.0)
    assert b.choose(0.0, 10.0) == 1.0 and not b.owed(0.0), "no input: full resolution, nothing owed"
    b.input(1.0)
    scales = [b.choose(1.0 + 0.01 * i, 200.0) for i in range(8)]  # 200 ms frames while dragging
    assert scales[-1] < 0.6 and all(a >= c for a, c in itertools.pairwise(scales))
    assert b.owed(1.1)
    assert b.choose(1.0 + SETTLE_S + 0.01, 40.0) == 1.0, "input stopped: back to full resolution"
    assert not b.owed(1.0 + SETTLE_S + 0.02)


def test_long_titles_are_elided_to_the_panel_and_keep_a_tooltip(drv):
    from viewer.ui.context import elided

    app, got = drv.app, {}
    draw = app.catalog.draw

    def draw_and_measure(ui, current):
        long = "Bézier curves, B-splines and spline interpolation, de Casteljau and de Boor"
        shown = elided(long, 120.0)
        got.update(shown=shown, w=drv.imgui.calc_text_size(shown).x, short=elided("Ray tracing", 120.0))
        return draw(ui, current)

    app.catalog.draw = draw_and_measure
    try:
        drv.frames(1)
    finally:
        app.catalog.draw = draw
    assert got["shown"].endswith("…") and got["w"] <= 120.0 and got["shown"].startswith("Bézier")
    assert got["short"] == "Ray tracing", "a title that fits is left alone"
