"""The shaders' random numbers on the CPU: ``shaders/common/random.glsl``'s PCG hash in numpy, bit for bit.

Monte Carlo demos check their GPU output against a numpy reference that draws *the same* random
numbers (same seeds, same streams), so a pixel or a Markov chain can be compared exactly, not
only in distribution. The hash is PCG's output permutation used as a hash (O'Neill 2014;
Jarzynski & Olano 2020): ``state = v · 747796405 + 2891336453``,
``word = ((state >> ((state >> 28) + 4)) ^ state) · 277803737``, ``pcg(v) = (word >> 22) ^ word``,
all in wrapping uint32 arithmetic as GLSL's ``uint``. A uniform number takes the top 24 bits,
``u = (s >> 8) / 2²⁴`` in [0, 1), exact in float32.
"""

from __future__ import annotations

import numpy as np

_U32 = np.uint32


def pcg(v: np.ndarray | int) -> np.ndarray:
    """``pcg(v)`` of ``common/random.glsl`` on uint32 values of any shape."""
    with np.errstate(over="ignore"):
        state = np.asarray(v, dtype=_U32) * _U32(747796405) + _U32(2891336453)
        word = ((state >> ((state >> _U32(28)) + _U32(4))) ^ state) * _U32(277803737)
    return (word >> _U32(22)) ^ word


def uniform24(s: np.ndarray | int) -> np.ndarray:
    """``float(s >> 8u) / 16777216.0``: a state's uniform number in [0, 1), float64 (exact)."""
    return (np.asarray(s, dtype=_U32) >> _U32(8)).astype(np.float64) / 16777216.0


def rand(states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``rand(inout s)``: advance every state once; ``(new states, u)``."""
    s = pcg(states)
    return s, uniform24(s)
