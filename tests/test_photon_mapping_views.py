"""The photon-mapping views reproduced on the CPU: pathtrace.frag's paths with its seeds, the radius
ramp, and the inspector's estimate for a pixel."""

from __future__ import annotations

import numpy as np

from demos.photon_mapping import DEMO, scene
from demos.photon_mapping import estimate as est
from demos.photon_mapping import reference as ref
from demos.photon_mapping.pathtrace import path_trace
from demos.photon_mapping.views import RAMP
from viewer.camera import OrbitCamera
from viewer.render import instantiate


def test_ramp_and_radius_range():
    assert np.allclose(est.ramp_colour(0.0, RAMP), RAMP[0]) and np.allclose(est.ramp_colour(1.0, RAMP), RAMP[-1])
    assert np.allclose(est.ramp_colour(1.5 / len(RAMP), RAMP), RAMP[1], atol=1e-6)  # texel 1's centre
    assert np.allclose(est.ramp_colour(2.0 / len(RAMP), RAMP), (RAMP[1].astype(float) + RAMP[2]) / 2, atol=1e-6)
    assert est.radius_range(np.array([0.0, 0.031, 0.04])) == 0.05
    assert np.allclose(est.srgb(np.array([0.0, 1.0, 2.0])), [0.0, 1.0, 1.0])


def test_cpu_path_trace_is_the_reference_views(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        cam = OrbitCamera(**ref.CAMERA_DEFAULTS)
        size = (20, 15)
        view, proj = cam.view(), cam.projection(size[0] / size[1])
        le = scene.light_radiance(25.0)
        gpu = inst.demo.passes.path_trace(size, view, proj, le, 3, 5, True, True)
        cpu = path_trace(np.linalg.inv(proj @ view), np.linalg.inv(view)[:3, 3], size, le, 3, 5)
        assert np.mean(np.abs(gpu - cpu).max(-1) > 2e-3) <= 0.01 and cpu.mean() > 0.1
        other = path_trace(np.linalg.inv(proj @ view), np.linalg.inv(view)[:3, 3], size, le, 3, 6)
        assert np.abs(other - gpu).max() > 0.1  # another seed is another picture
    finally:
        inst.release()
