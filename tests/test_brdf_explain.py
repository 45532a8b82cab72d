"""The brdf demo explains its pixels: the sun and the Monte Carlo sky (same PCG seeds as the GLSL)
match the GPU pixel by pixel, and the PCG of ``shaders/common/random.glsl`` is reproduced."""

from __future__ import annotations

import numpy as np
import pytest

from demos.brdf import DEMO
from demos.brdf import reference as ref
from viewer.explain import pixel_of
from viewer.render import instantiate, render_image

SIZE = (240, 160)


def test_pcg_is_the_shaders_hash():
    def pcg(v: int) -> int:  # O'Neill's PCG hash in plain integers
        state = (v * 747796405 + 2891336453) & 0xFFFFFFFF
        word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & 0xFFFFFFFF
        return (word >> 22) ^ word

    for v in (0, 1, 12345, 0xFFFFFFFF):
        assert int(ref.pcg(v)) == pcg(v)
    u = ref.stream_uniforms(ref.seed_state((3, 4), 1), 64)
    assert ((0 <= u) & (u < 1)).all() and len(set(u.tolist())) == 64


@pytest.mark.parametrize("settings", [{"view": "radiance", "light": "sun"},
                                      {"view": "radiance", "light": "sky", "spp": 8}])
def test_explained_sphere_pixels_equal_the_gpu(ctx, shaders, settings):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        inst.demo.values = inst.demo.values.with_(**settings)
        camera = DEMO.new_camera()
        img = render_image(ctx, inst.demo, SIZE, camera=camera, labels=False)
        lit, bad = 0, []
        for y in np.linspace(6, SIZE[1] - 7, 9).astype(int):
            for x in np.linspace(6, SIZE[0] - 7, 13).astype(int):
                e = inst.demo.explain((int(x), int(y)), SIZE, camera)
                if e.value is None or e.edge:
                    continue
                lit += bool(np.any(np.abs(e.value - ref.BACKGROUND) > 0.05))
                if not e.agrees(pixel_of(img, (x, y))):
                    bad.append((x, y, e.value.round(4).tolist(), pixel_of(img, (x, y)).round(4).tolist()))
        assert lit >= 10 and not bad, bad[:4]
    finally:
        inst.release()
