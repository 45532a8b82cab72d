"""The CPU path tracer reproduces the shader's own paths (its PCG streams): the estimate, not only its
expectation; and the inspector explains every view's pixels with them."""

from __future__ import annotations

import numpy as np

from demos.path_tracing import DEMO
from demos.path_tracing import reference as ref
from viewer.explain import pixel_of
from viewer.render import instantiate, render_image


def test_pcg_streams_are_the_shaders():
    def pcg(v: int) -> int:
        state = (v * 747796405 + 2891336453) & 0xFFFFFFFF
        word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & 0xFFFFFFFF
        return (word >> 22) ^ word

    assert int(ref.sample_state(np.array(3), np.array(4), 5, np.array(6))) == pcg(3 + pcg(4 + pcg(5 + pcg(6))))
    s = ref.PcgStreams(np.array([7, 9], dtype=np.uint32))
    u = s.take(np.array([1]), 2)
    assert u[0, 0] == (pcg(9) >> 8) / 2 ** 24 and u[0, 1] == (pcg(pcg(9)) >> 8) / 2 ** 24 and s.s[0] == 7


def test_same_seed_image_is_the_gpu_estimate(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        values = inst.demo.values.with_(floor="glossy", tall_block="mirror", spp=3, seed=11)
        gpu = inst.demo.gpu_estimate(values, (12, 10))["image"]
        cpu = ref.same_seed_image({k: values[k] for k in ref.DEFAULTS}, ref.camera_of({}), (12, 10), 3, 11)
        err = np.abs(gpu - cpu).max(axis=-1)
        assert np.mean(err > 1e-3) <= 0.01 and cpu.max() > 0.1
        other = ref.same_seed_image({k: values[k] for k in ref.DEFAULTS}, ref.camera_of({}), (12, 10), 3, 12)
        assert np.abs(other - gpu).max() > 0.05  # another seed is another estimate
    finally:
        inst.release()


def test_partition_view_pixels_are_explained(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        inst.demo.values = inst.demo.values.with_(view="partition", spp=2, render_scale=0.5)
        camera = DEMO.new_camera()
        size = (160, 120)
        img = render_image(ctx, inst.demo, size, camera=camera, labels=False)
        bad = []
        for x, y in ((20, 40), (100, 40), (30, 100), (120, 90), (60, 70)):
            e = inst.demo.explain((x, y), size, camera)
            assert e.steps and e.value is not None
            if not e.agrees(pixel_of(img, (x, y))):
                bad.append((x, y))
        assert not bad
    finally:
        inst.release()
