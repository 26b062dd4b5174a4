"""compare(..., external=...): an outside run judged like a model (issue 25), the same
verdict as `xcheck compare --with`, and the MuJoCo example end to end."""

import json
import subprocess
import sys

import numpy as np
import pytest

import xcheck

from conftest import ROOT, run_cli


def _short():
    text = xcheck.Scenario.paper().to_toml().replace("duration = 60.0", "duration = 3.0")
    s = xcheck.Scenario.from_toml(text.split("[[stages]]")[0] + "[[stages]]" + text.split("[[stages]]")[1])
    assert s.n_links == 6
    return s


def _tip(report, stage, other):
    c = report.criteria(stage)
    return float(c[(c.model_b == other) & (c.criterion == "tip position")].value.iloc[0])


def test_a_trajectory_of_the_rigid_model_agrees_with_it_exactly_and_its_momentum_is_not_judged():
    s = _short()
    rigid = xcheck.simulate(s, model="rigid", stage="I")
    report = xcheck.compare(s, models=["rigid"], external={"copy": rigid})
    assert report.agree and report.exit_code == 0
    assert _tip(report, "I", "copy") == 0.0
    run = next(r for r in json.loads(report.to_json())["stages"][0]["runs"] if r["model"] == "copy")
    assert all(c["not_judged"] and not c["pass"] for c in run["conservation"]), run["conservation"]


def test_arrays_with_rates_have_their_momentum_judged_and_match_the_command_line(tmp_path):
    s = _short()
    rigid = xcheck.simulate(s, model="rigid", stage="I")
    # The robot at its initial pose drifting rigidly at 0.1 m/s, its rates those of its
    # poses: P = 206 kg x 0.1 m/s.
    t = rigid.t
    base = np.tile(rigid.base[0], (len(t), 1))
    base[:, 0] += 0.1 * t
    q = np.tile(rigid.q[0], (len(t), 1))
    velocity = np.zeros((len(t), 9))
    velocity[:, 0] = 0.1
    arrays = {"t": t, "base": base, "q": q, "velocity": velocity}
    report = xcheck.compare(s, models=["rigid"], external={"ext@I": arrays})
    run = next(r for r in json.loads(report.to_json())["stages"][0]["runs"] if r["model"] == "ext")
    rates, linear = (next(c for c in run["conservation"] if c["name"].startswith(k)) for k in ("rates agree", "linear momentum"))
    assert rates["pass"] and rates["value"] < 1e-9, rates
    assert "not_judged" not in linear and abs(linear["value"] - 20.6) < 1e-9 and not linear["pass"]
    assert not report.agree and report.exit_code == 1
    # The same run as a file, through the command line: the same verdict and criteria.
    csv = tmp_path / "ext.csv"
    header = "t,base_x,base_y,base_angle," + ",".join(f"q{j}" for j in range(1, 7))
    header += ",base_vx,base_vy,base_omega," + ",".join(f"dq{j}" for j in range(1, 7))
    np.savetxt(csv, np.hstack([t[:, None], base, q, velocity]), fmt="%.17g", delimiter=",", header=header, comments="")
    scenario = tmp_path / "short.toml"
    scenario.write_text(s.to_toml())
    out = tmp_path / "report.json"
    p = run_cli("compare", "--quiet", "--scenario", scenario, "--models", "rigid", "--with", f"ext={csv}",
                "--out", tmp_path / "cmp", "--json", out, check=1)
    cli = json.loads(out.read_text())
    ours = json.loads(report.to_json())
    assert cli["agree"] == ours["agree"]
    strip = lambda doc: [[(c["name"], c["value"], c["pass"]) for c in p["criteria"]] for p in doc["stages"][0]["pairs"]]  # noqa: E731
    assert strip(cli) == strip(ours), p.stderr


@pytest.mark.parametrize(
    "arrays, says",
    [
        ({"t": [0.0, 1.0]}, "expected a path, a Trajectory or arrays"),
        ({"t": np.arange(3.0), "base": np.zeros((3, 3)), "q": np.zeros((3, 5))}, "missing column `q6`"),
        ({"t": np.arange(3.0), "base": np.zeros((2, 3)), "q": np.zeros((3, 6))}, "shapes"),
        ({"t": np.array([0.0, 1.0, np.nan]), "base": np.zeros((3, 3)), "q": np.zeros((3, 6))}, "bad value \"nan\""),
        ({"t": np.arange(3.0), "base": np.zeros((3, 3)), "q": np.zeros((3, 6))}, "covers t = 0"),
        ({"t": np.arange(4.0), "base": np.zeros((4, 3)), "q": np.zeros((4, 6)), "velocity": np.zeros((4, 8))}, "velocity shape"),
    ],
)
def test_bad_outside_arrays_raise_value_error_naming_the_run(arrays, says):
    with pytest.raises(ValueError, match="ext") as e:
        xcheck.compare(_short(), models=["rigid"], external={"ext": arrays})
    assert says in str(e.value), str(e.value)


def test_the_mujoco_example_agrees_with_the_rigid_model_to_a_tenth_of_a_millimetre(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "mujoco" / "run_mujoco.py"), "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stdout + p.stderr
    found = json.loads((tmp_path / "agreement.json").read_text())
    assert set(found["tip_to_rigid_m"]) == {"I", "II", "III"}
    assert all(v <= 1e-4 for v in found["tip_to_rigid_m"].values()), found
    assert found["agree"] is True and found["cli_agree"] is True and found["cli_exit_code"] == 0
    print(p.stdout)


def test_a_contact_between_the_stage_samples_fails_compare_as_it_fails_audit():
    """The outside run's collisions are judged on its own rows (1 ms here), not on the copy
    resampled onto the stage's 10 ms grid: a 4 ms dip of joint 2 into the hexagon between
    two stage samples fails both `audit` and `compare`."""
    s = xcheck.Scenario.paper()
    rigid = xcheck.simulate(s, model="rigid", stage="I")
    t = np.arange(60_001) * 1e-3
    base = np.column_stack([np.interp(t, rigid.t, rigid.base[:, k]) for k in range(3)])
    q = np.column_stack([np.interp(t, rigid.t, rigid.q[:, k]) for k in range(6)])
    q[(t >= 14.703 - 1e-9) & (t <= 14.707 + 1e-9), 1] += 0.15
    assert xcheck.audit(s, t, base, q).exit_code == 1
    report = xcheck.compare(s, models=["rigid"], stages="I", external={"me@I": {"t": t, "base": base, "q": q}})
    assert report.exit_code == 1
    run = next(r for r in json.loads(report.to_json())["stages"][0]["runs"] if r["model"] == "me")
    assert run["audit"]["samples"] == 60_001 and not run["audit"]["certified_clear"], run["audit"]["samples"]
