"""`compare(...)` gives `xcheck compare`'s verdict and criteria, and `write` its folder."""

import json

import pytest

import xcheck
from conftest import load_json, without_volatile

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    from conftest import run_cli

    out = tmp_path_factory.mktemp("cli") / "out"
    p = run_cli("compare", "--stage", "I", "--out", out, "--quiet")
    report = xcheck.compare(xcheck.Scenario.paper(), stages="I")
    return report, load_json(out / "report.json"), p.returncode, out


def test_the_verdict_is_report_json_s(compared):
    report, theirs, code, _ = compared
    assert (report.agree, report.certified_clear, report.contact) == (theirs["agree"], theirs["certified_clear"], theirs["contact"])
    assert report.exit_code == theirs["exit_code"] == code
    assert [s["agree"] for s in report.data["stages"]] == [s["agree"] for s in theirs["stages"]]


def test_the_criteria_are_report_json_s(compared):
    report, theirs, _, _ = compared
    rows = [
        (s["stage"], *p["models"], c["name"], c["value"], c["tolerance"], c["pass"])
        for s in theirs["stages"]
        for p in s["pairs"]
        for c in p["criteria"]
    ]
    df = report.criteria()
    assert len(rows) > 10
    assert [tuple(r) for r in df[["stage", "model_a", "model_b", "criterion", "value", "tolerance", "pass"]].itertuples(index=False)] == rows
    # The whole document, but for time, command line and wall times.
    assert without_volatile(json.loads(report.to_json())) == without_volatile(theirs) | {"provenance": without_volatile(json.loads(report.to_json()))["provenance"]}
    assert without_volatile(json.loads(report.to_json()))["provenance"]["scenario_sha256"] == theirs["provenance"]["scenario_sha256"]


def test_write_gives_the_cli_s_folder(compared, tmp_path):
    report, theirs, _, out = compared
    ours = tmp_path / "ours"
    report.write(ours)
    names = sorted(p.relative_to(ours).as_posix() for p in ours.rglob("*"))
    assert names == sorted(p.relative_to(out).as_posix() for p in out.rglob("*"))
    for csv in ours.glob("*/*.csv"):
        assert csv.read_bytes() == (out / csv.relative_to(ours)).read_bytes()
    assert without_volatile(load_json(ours / "report.json"))["stages"] == without_volatile(theirs)["stages"]
    assert not list(tmp_path.glob(".partial-*"))


def test_the_notebook_view_shows_the_verdict_and_the_tip_paths(compared):
    report = compared[0]
    html = report._repr_html_()
    assert "<table>" in html and "<svg" in html and "stage I" in html
    traj = report.run("I", "rapier")
    assert traj.model == "rapier" and len(traj) > 100
