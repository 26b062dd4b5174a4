"""`audit` of arrays gives the report `xcheck audit` gives for the same data as a CSV: on a
contact, a contact found only between samples, and a clear run; with degrees and absolute
angles too."""

import numpy as np
import pytest

import xcheck
from conftest import load_json, run_cli, without_volatile


@pytest.fixture(scope="module")
def run():
    """The rigid model's stage I of the paper: t, base, q."""
    tr = xcheck.simulate(xcheck.Scenario.paper(), model="rigid", stage="I")
    return tr.t, tr.base, tr.q


def moving_with(center, motion):
    """`xcheck scenario --moving` with its debris at `center`, moving by `motion`, not turning."""
    text = run_cli("scenario", "--moving", check=0).stdout
    out, in_debris = [], False
    for line in text.splitlines():
        in_debris |= line == 'name = "debris"'
        if in_debris and line.startswith("center = "):
            line = f"center = {center}"
        elif in_debris and line.startswith("motion = "):
            line = f"motion = {motion}"
        elif in_debris and line.startswith("rotation_rate = "):
            line = "rotation_rate = 0.0"
        in_debris &= line != ""
        out.append(line)
    return "\n".join(out) + "\n"


SCENARIOS = {
    "clear": lambda: run_cli("scenario", check=0).stdout,
    # The hexagon moved onto stage I's path: sampled contact.
    "contact": lambda: run_cli("scenario", check=0).stdout.replace("center = [0.90, 0.72]", "center = [0.95, 0.72]"),
    # Debris crossing the arm between two samples (10 ms apart) and gone at both.
    "between": lambda: moving_with(
        "[-10.0, 0.7]", '{ kind = "waypoints", times = [0.011, 0.0311], points = [[-10.0, 0.7], [10.0, 0.7]] }'
    ),
}


def write_pose_csv(path, t, base, q):
    n = q.shape[1]
    header = ["t", "base_x", "base_y", "base_angle"] + [f"q{j}" for j in range(1, n + 1)]
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for i in range(len(t)):
            f.write(",".join(repr(float(v)) for v in (t[i], *base[i], *q[i])) + "\n")


def cli_audit(tmp_path, toml, t, base, q, *flags):
    scen, csv, js = tmp_path / "s.toml", tmp_path / "traj.csv", tmp_path / "audit.json"
    scen.write_text(toml)
    write_pose_csv(csv, t, base, q)
    p = run_cli("audit", csv, "--scenario", scen, "--json", js, "--quiet", *flags)
    return p.returncode, load_json(js)


@pytest.mark.parametrize("case", ["clear", "contact", "between"])
def test_audit_of_arrays_is_the_cli_audit_of_the_same_csv(case, run, tmp_path):
    toml = SCENARIOS[case]()
    t, base, q = run
    report = xcheck.audit(xcheck.Scenario.from_toml(toml), t, base, q)
    code, theirs = cli_audit(tmp_path, toml, t, base, q)
    assert without_volatile(load_json(report.to_json())) == without_volatile(theirs)
    assert report.exit_code == code
    if case == "clear":
        assert report.certified_clear and not report.contacts and code == 0
    elif case == "contact":
        assert report.any_contact and any("hexagon" in c["pair"] for c in report.contacts) and code == 1
    else:
        assert report.between_samples and all("debris" in b["pair"] for b in report.between_samples) and code == 1
        for b in report.between_samples:  # inside one sample interval, the debris gone at both ends
            assert b["sample_before"] <= b["start"] <= b["end"] <= b["sample_after"], b


def test_degrees_and_absolute_angles_read_as_the_cli_reads_them(run, tmp_path):
    t, base, q = run
    psi = base[:, 2:3] + np.cumsum(q, axis=1)  # absolute link angles
    base_deg = base.copy()
    base_deg[:, 2] = np.degrees(base[:, 2])
    q_deg = np.degrees(psi)
    toml = SCENARIOS["contact"]()
    report = xcheck.audit(xcheck.Scenario.from_toml(toml), t, base_deg, q_deg, degrees=True, absolute_angles=True)
    _, theirs = cli_audit(tmp_path, toml, t, base_deg, q_deg, "--degrees", "--absolute-angles")
    assert without_volatile(load_json(report.to_json())) == without_volatile(theirs)
    assert report.any_contact


def test_a_strided_view_is_audited_as_its_copy(run):
    """A strided view (every other sample) is audited as the copy of it is."""
    t, base, q = run
    view = xcheck.audit(None, t[::2], base[::2], q[::2])
    copy = xcheck.audit(None, t[::2].copy(), base[::2].copy(), q[::2].copy())
    assert without_volatile(view.data) == without_volatile(copy.data)
