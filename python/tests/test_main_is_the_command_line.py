"""`xcheck.main(argv)` and the `xcheck` console script run the command line."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import xcheck
from conftest import run_cli


def test_main_checks_a_scenario_with_the_cli_s_exit_codes(tmp_path, capfd):
    good = tmp_path / "good.toml"
    good.write_text(xcheck.Scenario.paper().to_toml())
    assert xcheck.main(["check", str(good)]) == 0
    bad = tmp_path / "bad.toml"
    bad.write_text(good.read_text().replace("duration = 60.0", "duration = -1.0"))
    assert xcheck.main(["check", str(bad)]) == 2
    assert "duration" in capfd.readouterr().err
    # The limits of one call do not stay for the next.
    assert xcheck.main(["--limit", "links=3", "check", str(good)]) == 2
    assert xcheck.main(["check", str(good)]) == 0


def test_the_console_script_prints_the_paper_scenario():
    exe = Path(sys.executable).with_name("xcheck")
    assert exe.exists(), "pip install gives the xcheck command"
    out = subprocess.run([str(exe), "scenario"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout == run_cli("scenario", check=0).stdout


def test_to_toml_reads_back_to_the_same_scenario():
    for s in (xcheck.Scenario.paper(), xcheck.Scenario.paper(auto=True), xcheck.Scenario.paper(moving=True), xcheck.Scenario.paper(links=12)):
        assert xcheck.Scenario.from_toml(s.to_toml()) == s
