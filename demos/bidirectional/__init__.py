"""Bidirectional path tracing (lecture section 6: "for each vertex on the camera path, check visibility to
each vertex on the light path"): a progressive GLSL bidirectional path tracer with the strategies (s, t ≥ 2)
weighted by multiple importance sampling, beside the path tracer at equal samples or equal time, in a Cornell
box lit only indirectly (or by a caustic off a mirror), held to statistical checks against a numpy twin.

``DEMO`` is the viewer's demo; the CPU reference is plain numpy, importable without a GL context:
``from demos.bidirectional import trace_bdpt``.
"""

from demos.bidirectional.demo import DEMO, BidirectionalDemo
from demos.bidirectional.reference import (
    DEFAULTS,
    ESTIMATORS,
    HEURISTICS,
    Bdpt,
    mis_weights,
    path_pdfs,
    render_reference,
    strategies,
    trace_bdpt,
)

__all__ = ["DEFAULTS", "DEMO", "ESTIMATORS", "HEURISTICS", "Bdpt", "BidirectionalDemo", "mis_weights", "path_pdfs",
           "render_reference", "strategies", "trace_bdpt"]
