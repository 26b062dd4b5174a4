"""The rigid model's dynamics at a given state, for checking an outside engine against it.

Coordinates (docs/model.md section 11): q = (X, Y, phi, theta_1..n), the base's centre of
mass in world axes, its angle, the relative joint angles; qdot likewise, the base CM's
velocity in world axes. MuJoCo's qpos/qvel of the exported MJCF are exactly these; the
section gives the map to Pinocchio's planar joint.
"""

from __future__ import annotations

from typing import Sequence

import numpy as _np

from . import _native
from ._native import Scenario

__all__ = ["mass_matrix", "free_accelerations"]


def mass_matrix(scenario: Scenario, base: Sequence[float], q: Sequence[float]) -> _np.ndarray:
    """M(q), shape (n + 3, n + 3), at ``base`` = (X, Y, phi) and joint angles ``q`` (n,)."""
    return _native.mass_matrix(scenario, base, q)


def free_accelerations(
    scenario: Scenario,
    base: Sequence[float],
    q: Sequence[float],
    base_velocity: Sequence[float],
    qdot: Sequence[float],
    tau: Sequence[float],
) -> _np.ndarray:
    """qddot, shape (n + 3,), of the free robot under joint torques ``tau`` (n,, N m):
    no controller, no joint damping, no external force."""
    return _native.free_accelerations(scenario, base, q, base_velocity, qdot, tau)
