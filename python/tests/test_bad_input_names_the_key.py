"""Every class of bad input raises the documented exception, naming the key or argument."""

import numpy as np
import re

import pytest

import xcheck
from conftest import run_cli


def test_a_bad_scenario_raises_scenario_error_with_the_cli_s_line(tmp_path):
    bad = run_cli("scenario", check=0).stdout.replace("duration = 60.0", "duration = -1.0")
    path = tmp_path / "bad.toml"
    path.write_text(bad)
    expected = run_cli("check", path, check=2).stderr.strip().removeprefix("error: ")
    with pytest.raises(xcheck.ScenarioError) as e:
        xcheck.Scenario.load(path)
    assert str(e.value) == expected and "duration" in expected and "-1" in expected
    with pytest.raises(ValueError, match="duration"):
        xcheck.Scenario.from_toml(bad)
    assert issubclass(xcheck.ScenarioError, ValueError)


def test_unreadable_toml_and_unknown_keys_are_scenario_errors():
    with pytest.raises(xcheck.ScenarioError):
        xcheck.Scenario.from_toml("this is not toml")
    text = xcheck.Scenario.paper().to_toml().replace("duration =", "durration =", 1)
    with pytest.raises(xcheck.ScenarioError, match="durration"):
        xcheck.Scenario.from_toml(text)


def test_paper_variants_refuse_a_bad_link_count_and_a_mix():
    with pytest.raises(xcheck.ScenarioError, match="7"):
        xcheck.Scenario.paper(links=7)
    with pytest.raises(ValueError, match="links"):
        xcheck.Scenario.paper(links=12, auto=True)
    assert xcheck.Scenario.paper(links=12).n_links == 12


def test_a_limit_is_named():
    with pytest.raises(xcheck.ScenarioError, match="limit"):
        xcheck.simulate(None, limits={"samples": 0})
    with pytest.raises(xcheck.ScenarioError, match="--limit"):
        xcheck.simulate(None, limits={"nonsense": 3})


@pytest.mark.parametrize("value", [-1, 2**70, 1.9, 2.0, True, "10", None])
def test_a_limit_that_is_not_a_whole_number_is_named_with_its_value(value):
    # A fraction is not truncated, a bool is not 1, and a number past 2^64 is not an
    # OverflowError: each is the one scenario error naming the key and the value.
    for call in (lambda: xcheck.simulate(None, limits={"search": value}), lambda: xcheck.Scenario.paper(limits={"search": value})):
        with pytest.raises(xcheck.ScenarioError, match=r"limits\['search'\] = " + re.escape(repr(value))):
            call()


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"model": "mujoco"}, "mujoco"),
        ({"stage": "IX"}, "IX"),
        ({"integrator": "euler"}, "euler"),
        ({"rtol": 1.0}, "rtol"),
        ({"dt": 1e-3}, "dt"),
        ({"model": "rapier", "dt": -1.0}, "dt"),
        ({"substeps": 0}, "substeps"),
    ],
)
def test_simulate_names_the_bad_setting(kwargs, key):
    with pytest.raises(ValueError, match=key):
        xcheck.simulate(None, **kwargs)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"models": ["rigid"]}, "models"),
        ({"models": ["rigid", "rigid"]}, "rigid"),
        ({"models": ["rigid", "ode"]}, "ode"),
        ({"reference": "rapier", "models": ["rigid", "bondgraph"]}, "reference"),
        ({"tip_tol": float("nan")}, "tip_tol"),
        ({"stages": ["nope"]}, "nope"),
    ],
)
def test_compare_names_the_bad_setting(kwargs, key):
    with pytest.raises(ValueError, match=key):
        xcheck.compare(None, **kwargs)


def _pose(n=6, rows=5):
    t = np.arange(rows) * 0.01
    base = np.zeros((rows, 3))
    q = np.tile(xcheck.Controller(xcheck.Scenario.paper()).initial_state()[1], (rows, 1))
    return t, base, q


@pytest.mark.parametrize(
    "mutate, key",
    [
        (lambda t, b, q: (t, b[:, :2], q), "base"),
        (lambda t, b, q: (t, b, q[:, :5]), "q"),
        (lambda t, b, q: (t[:-1], b, q), "base"),
        (lambda t, b, q: (t.reshape(-1, 1), b, q), "t"),
        (lambda t, b, q: (t, b, q.ravel()), "q"),
        (lambda t, b, q: (np.where(np.arange(len(t)) == 2, np.nan, t), b, q), r"t\[2\]"),
        (lambda t, b, q: (t, np.where(np.arange(3) == 1, np.inf, b), q), r"base\[0, 1\]"),
        (lambda t, b, q: (t, b, np.where(np.arange(6) == 3, np.nan, q)), r"q\[0, 3\]"),
        (lambda t, b, q: (t[::-1].copy(), b, q), r"t\[1\]"),
        (lambda t, b, q: (t, b + 1e7, q), r"base\[0, 0\]"),
        (lambda t, b, q: (t, b, [["a"] * 6] * 5), "q"),
    ],
)
def test_audit_names_the_bad_array(mutate, key):
    t, b, q = mutate(*_pose())
    with pytest.raises(ValueError, match=key):
        xcheck.audit(None, t, b, q)


@pytest.mark.parametrize(
    "args, key",
    [
        ((0.0, [0, 0], [0, 0, 0], [0] * 6, [0] * 6), "base"),
        ((0.0, [0, 0, 0], [0, 0, 0], [0] * 5, [0] * 6), "q"),
        ((0.0, [0, 0, 0], [0, 0, 0], [0] * 6, [0] * 7), "qdot"),
        ((0.0, [0, 0, np.nan], [0, 0, 0], [0] * 6, [0] * 6), r"base\[2\]"),
        ((float("inf"), [0, 0, 0], [0, 0, 0], [0] * 6, [0] * 6), "t"),
    ],
)
def test_the_controller_names_the_bad_argument(args, key):
    c = xcheck.Controller(xcheck.Scenario.paper())
    with pytest.raises(ValueError, match=key):
        c.torques(*args)


def test_the_controller_refuses_time_going_back_and_an_unplanned_stage():
    c = xcheck.Controller(xcheck.Scenario.paper())
    base, q = c.initial_state()
    c.torques(1.0, base, [0, 0, 0], q, [0] * 6)
    with pytest.raises(ValueError, match="t = 0.5"):
        c.torques(0.5, base, [0, 0, 0], q, [0] * 6)
    with pytest.raises(ValueError, match="auto"):
        xcheck.Controller(xcheck.Scenario.paper(auto=True), stage="auto")


def test_a_folder_that_is_not_a_comparison_s_is_refused(tmp_path):
    (tmp_path / "mine.txt").write_text("keep me")
    report = xcheck.compare(None, models=["rigid", "bondgraph"], stages="I")
    with pytest.raises(ValueError, match="mine.txt"):
        report.write(tmp_path)
    assert (tmp_path / "mine.txt").read_text() == "keep me"
