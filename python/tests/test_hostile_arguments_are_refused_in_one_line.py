"""What the attack on the wheel found refused with pyo3's or NumPy's wording, silently
converted, or refused late, is refused up front in one line naming the argument and value."""

import time

import numpy as np
import pytest

import xcheck


def _one_line(e):
    assert "\n" not in str(e), str(e)
    return str(e)


@pytest.mark.parametrize("links", [-6, 2**70, 1.5, True, "6"])
def test_a_link_count_that_is_not_a_whole_number_is_a_scenario_error_naming_it(links):
    with pytest.raises(xcheck.ScenarioError, match=r"links = ") as e:
        xcheck.Scenario.paper(links=links)
    _one_line(e.value)


@pytest.mark.parametrize("substeps", [-1, 0, 2**70, 2.5, False])
def test_substeps_that_are_not_a_whole_number_from_one_are_named(substeps):
    for call in (
        lambda: xcheck.simulate(None, model="rapier", substeps=substeps),
        lambda: xcheck.compare(None, substeps=substeps),
    ):
        with pytest.raises(ValueError, match=r"substeps = ") as e:
            call()
        assert not isinstance(e.value, OverflowError)
        _one_line(e.value)


def _state():
    c = xcheck.Controller(xcheck.Scenario.paper())
    base, q = c.initial_state()
    return c, np.asarray(base, dtype=float), np.asarray(q, dtype=float)


@pytest.mark.parametrize(
    "out, words",
    [
        (np.zeros(6, dtype=np.float32), "float32"),
        (np.zeros(6).reshape(2, 3), "(2, 3)"),
        (np.zeros(12)[::2], "non-contiguous"),
        ("nope", "str"),
    ],
)
def test_an_unusable_out_array_is_named_in_one_line(out, words):
    c, base, q = _state()
    with pytest.raises(ValueError, match=r"^out: must be a writable contiguous float64 array") as e:
        c.torques(0.0, base, np.zeros(3), q, np.zeros(6), out=out)
    assert words in _one_line(e.value)


def test_a_read_only_out_array_is_refused_and_left_unchanged():
    c, base, q = _state()
    out = np.full(6, 7.0)
    out.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        c.torques(0.0, base, np.zeros(3), q, np.zeros(6), out=out)
    assert (out == 7.0).all()


def test_a_two_dimensional_state_is_named_in_one_line():
    c, base, q = _state()
    with pytest.raises(ValueError, match=r"^q: shape \(2, 6\), expected \(6,\)$") as e:
        c.torques(0.0, base, np.zeros(3), np.tile(q, (2, 1)), np.zeros(6))
    _one_line(e.value)


@pytest.mark.parametrize("bad", [np.zeros(6, dtype=complex), np.ma.masked_array(np.zeros(6), mask=[0, 1, 0, 0, 0, 0])])
def test_complex_and_masked_states_are_refused_not_cut(bad):
    c, base, q = _state()
    with pytest.raises(ValueError, match=r"^qdot: ") as e:
        c.torques(0.0, base, np.zeros(3), q, bad)
    _one_line(e.value)
    with pytest.raises(ValueError, match=r"^q: "):
        xcheck.dynamics.mass_matrix(xcheck.Scenario.paper(), base, bad)


@pytest.mark.parametrize("where, value", [("qdot", 1e308), ("q", 1e300), ("base_velocity", -1e7)])
def test_the_controller_holds_its_state_to_the_readers_bounds(where, value):
    # The bounds `audit` holds a file's poses and rates to (1e6 m, rad, m/s, rad/s): a torque
    # is never -inf, nor a state of 1e300 rad accepted.
    c, base, q = _state()
    args = {"base": base, "base_velocity": np.zeros(3), "q": q.copy(), "qdot": np.zeros(6)}
    args[where] = args[where].copy()
    args[where][0] = value
    with pytest.raises(ValueError, match=rf"^{where}\[0\] = .*beyond the limit"):
        c.torques(0.0, args["base"], args["base_velocity"], args["q"], args["qdot"])


def _arrays(rows):
    t = np.arange(rows) * 0.01
    base = np.zeros((rows, 3))
    q = np.tile(np.radians([10.0, 30.0, 30.0, -30.0, -30.0, -30.0]), (rows, 1))
    return t, base, q


@pytest.mark.parametrize(
    "mutate, name",
    [
        (lambda t, b, q: (t, b.astype(complex), q), "base"),
        (lambda t, b, q: (t, b, np.ma.masked_array(q, mask=np.zeros_like(q))), "q"),
    ],
)
def test_audit_refuses_complex_and_masked_arrays(mutate, name):
    with pytest.raises(ValueError, match=rf"^{name}: ") as e:
        xcheck.audit(None, *mutate(*_arrays(10)))
    _one_line(e.value)


def test_audit_refuses_one_row_it_cannot_audit_between():
    with pytest.raises(ValueError, match="at least two"):
        xcheck.audit(None, *_arrays(1))


def test_an_array_past_the_row_limit_is_refused_from_its_shape_at_once():
    t, base, q = _arrays(2_000_001)
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=r"2000001 samples, more than the audit reads \(2000000"):
        xcheck.audit(None, t, base, q)
    assert time.perf_counter() - t0 < 1.0


def test_a_scenario_text_past_the_file_limit_is_refused_before_parsing():
    text = xcheck.Scenario.paper().to_toml() + "#" * (2 << 20) + "\n"
    t0 = time.perf_counter()
    with pytest.raises(xcheck.ScenarioError, match=r"1048576 bytes"):
        xcheck.Scenario.from_toml(text)
    assert time.perf_counter() - t0 < 0.5


@pytest.mark.parametrize(
    "mutate, name",
    [
        (lambda t, b, q: (t, b, q.astype(complex) + 0.15j), "q"),
        (lambda t, b, q: (t, np.ma.masked_array(b), q), "base"),
    ],
)
def test_compare_refuses_complex_and_masked_outside_arrays(mutate, name):
    # The attack's complex q hid its dip in the imaginary part, which a float conversion cut
    # off: the run was certified clear where audit refused the arrays.
    t, base, q = mutate(*_arrays(301))
    with pytest.raises(ValueError, match=rf"^external\['me'\]: {name}: ") as e:
        xcheck.compare(None, models=["rigid"], stages="I", external={"me@I": {"t": t, "base": base, "q": q}})
    _one_line(e.value)


def test_long_numbers_in_messages_are_short():
    c, base, q = _state()
    with pytest.raises(ValueError, match=r"^t = 1e300: ") as e:
        c.torques(1e300, base, np.zeros(3), q, np.zeros(6))
    t, b, q2 = _arrays(2)
    q2[0, 0] = 1e300
    with pytest.raises(ValueError, match=r"q\[0, 0\] = 1e300: beyond"):
        xcheck.audit(None, t, b, q2)
    assert len(str(e.value)) < 100


@pytest.mark.parametrize("stages, says", [([], r"stages = \[\]: names no stage"), (["I", "I"], r"stages = I: is named twice")])
def test_compare_refuses_no_stage_and_a_stage_named_twice(stages, says):
    # An empty list was a Rust panic (InternalError); a repeated stage was compared twice.
    with pytest.raises(ValueError, match=says) as e:
        xcheck.compare(None, models=["rigid", "rapier"], stages=stages)
    assert not isinstance(e.value, xcheck.InternalError)
    _one_line(e.value)


def test_limits_that_are_not_a_dict_or_not_positive_are_scenario_errors():
    with pytest.raises(xcheck.ScenarioError, match=r"limits = \[1, 2\]: must be a dict"):
        xcheck.simulate(None, limits=[1, 2])
    with pytest.raises(xcheck.ScenarioError, match=r"limits\['steps'\] = 0: must be a whole number from 1"):
        xcheck.simulate(None, limits={"steps": 0})


def test_an_outside_run_of_one_row_is_refused_as_such():
    t, base, q = _arrays(1)
    with pytest.raises(ValueError, match="one sample only"):
        xcheck.compare(None, models=["rigid"], stages="I", external={"me@I": {"t": t, "base": base, "q": q}})
