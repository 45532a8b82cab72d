"""Volume rendering figures: the GPU ray caster at 1280×720 on the frog, and the numpy ray caster.

Run: ``.venv/bin/python bench/bench_volume.py [--frames N] [--cpu-size WxH]``. Prints figures —
among them the full-resolution frog frame with and without empty-space skipping and their ratio,
measured in the same run, and the frame at the reduced scales the frame budget picks while the
user orbits;
asserts nothing (shared, noisy machines: compare ratios within one run). Each GPU frame is
forced to finish by reading one pixel back (``ctx.finish()`` alone can under-report a heavy
shader); the first two frames are discarded (shader compilation, texture upload). Beside each
wall time, the CPU time the process (llvmpipe's threads included) spent on a frame, divided by the
cores: what the frame would take on an idle machine of that many cores, however loaded this one is.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

CORES = os.cpu_count() or 1
CPU_PER_CORE: list[float] = []  # every timed frame's process CPU time / CORES, in the order timed

def _gpu_frames(ctx, demo, size: tuple[int, int], frames: int, budget: float = 1.0, warmup: int = 2) -> list[float]:
    """Wall time of each frame; ``budget``: the frame budget's render scale (the window's, while orbiting)."""
    from viewer.demo import Frame
    from viewer.gl import Target

    target = Target(ctx, size)
    cam = demo.new_camera()
    times = []
    try:
        for i in range(frames + warmup):
            t0, c0 = time.perf_counter(), time.process_time()
            frame = Frame(ctx=ctx, target=target.fbo, size=size, camera=cam, budget=budget)
            frame.use()
            target.fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
            demo.render(frame)
            target.fbo.read(viewport=(0, 0, 1, 1), components=3)  # forces completion
            if i >= warmup:
                times.append(time.perf_counter() - t0)
                CPU_PER_CORE.append((time.process_time() - c0) / CORES)
    finally:
        target.release()
    return times


def _interleaved(ctx, demos: list, size: tuple[int, int], frames: int) -> list[tuple[list[float], list[float]]]:
    """Frame times of several demo instances drawn in turn (a, b, a, b, ...), so that the load of a
    shared machine falls on all of them alike and their ratio holds."""
    times: list[list[float]] = [[] for _ in demos]
    cpu: list[list[float]] = [[] for _ in demos]
    for demo in demos:
        _gpu_frames(ctx, demo, size, 0)
    for _ in range(frames):
        for i, demo in enumerate(demos):
            times[i] += _gpu_frames(ctx, demo, size, 1, warmup=0)
            cpu[i].append(CPU_PER_CORE[-1])
    return [(t, c) for t, c in zip(times, cpu, strict=True)]


def _fmt(samples: list[float], cpu: list[float] | None = None) -> str:
    """Wall times; with ``cpu`` (the same frames' CPU time per core) its median too."""
    cpu = CPU_PER_CORE[-len(samples):] if cpu is None else cpu
    return (f"mean {statistics.mean(samples) * 1e3:8.1f} ms  (min {min(samples) * 1e3:.1f}, "
            f"max {max(samples) * 1e3:.1f}, n={len(samples)}); CPU/core median {statistics.median(cpu) * 1e3:.0f} ms")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--frames", type=int, default=5, help="timed GPU frames per configuration")
    ap.add_argument("--cpu-size", default="160x90", help="size of the numpy ray caster's image")
    ap.add_argument("--quick", action="store_true", help="only skipping on/off and the frame budget's scales")
    args = ap.parse_args()
    cw, ch = (int(x) for x in args.cpu_size.lower().split("x"))

    from demos.transfer_function import DEMO, cpu_image
    from demos.transfer_function.scene import volume_of
    from viewer.context import create_headless_context, gl_info
    from viewer.paths import SHADER_ROOT
    from viewer.render import instantiate
    from viewer.shaders import ShaderLibrary

    hc = create_headless_context()
    info = gl_info(hc.ctx)
    print(f"renderer: {info['renderer']} / {info['version']}")
    shaders = ShaderLibrary(SHADER_ROOT)
    base = DEMO.schema.defaults()
    vol = volume_of(base)
    print(f"frog volume: {vol.dims[0]}x{vol.dims[1]}x{vol.dims[2]} voxels (resolution {base.resolution}), "
          f"step {base.step}, {DEMO.default_size} default size")
    size = (1280, 720)
    pair = [instantiate(hc.ctx, DEMO, shaders, base.with_(skipping=s)) for s in (True, False)]
    try:
        on, off = _interleaved(hc.ctx, [p.demo for p in pair], size, args.frames)
    finally:
        for p in pair:
            p.release()
    for label, (times, cpu) in (("with empty-space skipping", on), ("without empty-space skipping", off)):
        print(f"GPU {size[0]}x{size[1]} default (pre, shaded, termination 0.99) {label:<30s} {_fmt(times, cpu)}")
    (on_t, on_c), (off_t, off_c) = on, off
    print(f"empty-space skipping: full-resolution frog frame {statistics.median(off_t) * 1e3:.0f} ms without, "
          f"{statistics.median(on_t) * 1e3:.0f} ms with (medians, frames interleaved): "
          f"{statistics.median(off_t) / statistics.median(on_t):.2f}x faster; by CPU time per core "
          f"{statistics.median(off_c) * 1e3:.0f} / {statistics.median(on_c) * 1e3:.0f} ms = "
          f"{statistics.median(off_c) / statistics.median(on_c):.2f}x ({CORES} cores)")
    configs = {
        "post-interpolative": {"classification": "post"},
        "unshaded": {"shading": False},
        "back-to-front (no early termination)": {"compositing": "back_to_front"},
        "front-to-back, termination 1.0": {"termination": 1.0},
        "step 0.02 (4x larger)": {"step": 0.02},
    }
    for label, overrides in ({} if args.quick else configs).items():
        values = base.with_(**overrides)
        inst = instantiate(hc.ctx, DEMO, shaders, values)
        try:
            times = _gpu_frames(hc.ctx, inst.demo, size, args.frames)
        finally:
            inst.release()
        print(f"GPU {size[0]}x{size[1]} {label:<66s} {_fmt(times)}")
    for scale in (0.5, 0.35, 0.25, 0.2):  # the frame budget's reduced scales while the user orbits
        inst = instantiate(hc.ctx, DEMO, shaders, base)
        try:
            for lod in (DEMO.interactive_step, 1.0):  # the step grows while interacting, or not
                inst.demo.interactive_step = lod
                times = _gpu_frames(hc.ctx, inst.demo, size, args.frames, budget=scale)
                print(f"GPU {size[0]}x{size[1]} default at frame-budget scale {scale:<4g} (step up to "
                      f"{lod:g} Δs){'':<12s} {_fmt(times)}")
        finally:
            inst.release()

    values = base.with_(show_editor=False, show_box=False)
    for label, overrides in () if args.quick else (("default", {}), ("unshaded", {"shading": False})):
        v = values.with_(**overrides)
        cpu_image(v, (16, 9))  # warm the caches (volume, classification)
        t0 = time.perf_counter()
        cpu_image(v, (cw, ch))
        dt = time.perf_counter() - t0
        print(f"CPU numpy ray caster {cw}x{ch} {label:<10s} {dt * 1e3:9.1f} ms  "
              f"({dt / (cw * ch) * 1e6:.1f} µs per pixel; 1280x720 would take ~{dt * 1280 * 720 / (cw * ch):.0f} s)")
    hc.release()


if __name__ == "__main__":
    main()
