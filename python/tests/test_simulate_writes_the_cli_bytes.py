"""`simulate(...).write_csv` writes exactly what `xcheck simulate` writes, for every model,
and its arrays and JSON are the CSV's and the command line's."""

import numpy as np
import pytest

import xcheck
from conftest import load_json, without_volatile


@pytest.fixture(scope="module")
def paper():
    return xcheck.Scenario.paper()


@pytest.mark.parametrize("model", xcheck.MODELS)
def test_write_csv_is_byte_identical_to_xcheck_simulate(model, paper, cli, tmp_path):
    ours = tmp_path / "ours.csv"
    theirs = tmp_path / "theirs.csv"
    tr = xcheck.simulate(paper, model=model, stage="I")
    tr.write_csv(ours)
    cli("simulate", "--model", model, "--stage", "I", "--out", theirs, "--json", tmp_path / "theirs.json", "--quiet", check=0)
    assert ours.read_bytes() == theirs.read_bytes()
    assert tr.to_csv().encode() == theirs.read_bytes()
    # The summary document is the command line's, but for time, command line and wall times.
    assert without_volatile(load_json(tr.to_json())) == without_volatile(load_json(tmp_path / "theirs.json"))


def test_the_arrays_are_the_csv_columns(paper):
    pd = pytest.importorskip("pandas")
    tr = xcheck.simulate(paper, model="rigid", stage="I")
    df = pd.read_csv(__import__("io").StringIO(tr.to_csv()))
    n, k = paper.n_links, len(paper.obstacles)
    assert tr.t.shape == (len(df),) and tr.base.shape == (len(df), 3) and tr.q.shape == (len(df), n)
    assert tr.clearance.shape == (len(df), k) and tr.active.shape == (len(df), 2)
    assert tr.t.dtype == np.float64 and tr.q.dtype == np.float64
    np.testing.assert_array_equal(tr.base, df[["base_x", "base_y", "base_angle"]].to_numpy())
    np.testing.assert_array_equal(tr.q, df[[f"q{j}" for j in range(1, n + 1)]].to_numpy())
    np.testing.assert_array_equal(tr.tip, df[["tip_x", "tip_y"]].to_numpy())
    np.testing.assert_array_equal(tr.clearance, df[[f"clearance_{j}" for j in range(1, k + 1)]].to_numpy())
    frame = tr.to_pandas()
    assert list(frame.columns) == list(df.columns)
    assert (frame["active"] == df["active"]).all()


def test_an_automatic_stage_is_planned_first_as_the_cli_does(cli, tmp_path):
    auto = xcheck.Scenario.paper(auto=True)
    tr = xcheck.simulate(auto, model="rigid", stage="auto")
    theirs = tmp_path / "auto.csv"
    scen = tmp_path / "auto.toml"
    scen.write_text(cli("scenario", "--auto", check=0).stdout)
    cli("simulate", "--scenario", scen, "--model", "rigid", "--stage", "auto", "--out", theirs, "--quiet", check=0)
    assert tr.to_csv().encode() == theirs.read_bytes()
    assert len(set(map(tuple, tr.active))) > 1, "the planned stage switches pairs"
