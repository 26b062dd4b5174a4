"""The Controller is the models' control law with its own state: locked joints held at
their angles, the active pair driven by the tip PID, the integral kept, the schedule's
switches applied; and it is cheap enough to call at every millisecond step."""

import time

import numpy as np
import pytest

import xcheck


@pytest.fixture
def paper():
    return xcheck.Scenario.paper()


def test_locked_joints_at_their_hold_angle_and_at_rest_get_no_torque(paper):
    c = xcheck.Controller(paper, stage="I")
    base, q = c.initial_state()
    tau = c.torques(0.0, base, [0, 0, 0], q, [0.0] * 6)
    assert tau.shape == (6,) and tau.dtype == np.float64
    a, b = c.active
    for j in range(1, 7):
        if j in (a, b):
            assert tau[j - 1] != 0.0
        else:
            assert tau[j - 1] == 0.0 and c.locked[j - 1]


def test_a_locked_joint_off_its_angle_is_pulled_back(paper):
    c = xcheck.Controller(paper, stage="I")
    base, q = c.initial_state()
    locked = c.locked.index(True)
    q2 = list(q)
    q2[locked] += 0.01
    tau = c.torques(0.0, base, [0, 0, 0], q2, [0.0] * 6)
    assert tau[locked] < 0.0


def test_the_integral_is_the_tip_error_held_over_each_step(paper):
    c = xcheck.Controller(paper, stage="I")
    base, q = c.initial_state()
    c.torques(0.0, base, [0, 0, 0], q, [0.0] * 6)
    e0 = c.tracking_error
    assert c.z == (0.0, 0.0) and e0 > 0
    c.torques(0.001, base, [0, 0, 0], q, [0.0] * 6)
    assert np.hypot(*c.z) == pytest.approx(0.001 * e0, rel=1e-12)
    c.torques(0.001, base, [0, 0, 0], q, [0.0] * 6)  # the same time again: nothing more
    assert np.hypot(*c.z) == pytest.approx(0.001 * e0, rel=1e-12)
    c.reset()
    assert c.z == (0.0, 0.0)


def test_the_schedule_switches_the_pair_and_locks_the_old_joint_where_it_is():
    s = xcheck.Scenario.paper()
    stage = next(st for st in s.stages if len(xcheck.Controller(s, stage=st).schedule) > 1)
    c = xcheck.Controller(s, stage=stage)
    (t0, first), (t1, second) = c.schedule[0], c.schedule[1]
    base, q = c.initial_state()
    c.torques(t0, base, [0, 0, 0], q, [0.0] * 6)
    assert c.active == tuple(first)
    moved = np.array(q) + 0.002
    c.torques(t1, base, [0, 0, 0], moved, [0.0] * 6)
    assert c.active == tuple(second)
    for j in set(first) - set(second):
        assert c.theta_lock[j - 1] == moved[j - 1]


def test_a_call_costs_a_few_microseconds(paper):
    c = xcheck.Controller(paper)
    base, q = (np.array(v, dtype=float) for v in c.initial_state())
    v, qd, out = np.zeros(3), np.zeros(6), np.zeros(6)
    n = 20000
    t0 = time.perf_counter()
    for i in range(n):
        c.torques(i * 1e-3, base, v, q, qd, out=out)
    per_call = (time.perf_counter() - t0) / n
    assert per_call < 50e-6, f"{per_call * 1e6:.1f} µs per call"
