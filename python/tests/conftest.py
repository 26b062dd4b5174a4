"""Shared fixtures: the command line the package is checked against, and scratch folders.

The command line is the `xcheck` binary of the same workspace build (target/debug/xcheck,
which ./test.sh builds), or the one named by $XCHECK; failing both, `python -m xcheck`
(the same crates through `xcheck.main`).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _cli():
    given = os.environ.get("XCHECK")
    if given:
        return [given]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    binary = target / "debug" / "xcheck"
    if binary.exists():
        return [str(binary)]
    return [sys.executable, "-m", "xcheck"]


CLI = _cli()


def run_cli(*args, check=None, **kw):
    """Runs the command line; returns the CompletedProcess (text). `check`: expected code."""
    env = dict(os.environ, SOURCE_DATE_EPOCH="0")
    p = subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True, env=env, **kw)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}: {p.stderr}"
    return p


@pytest.fixture
def cli():
    return run_cli


@pytest.fixture
def scratch(tmp_path):
    return tmp_path


def without_volatile(doc):
    """A JSON document without what differs between two runs of the same work: the
    provenance's time and command line, and measured wall times (docs/outputs.md)."""
    if isinstance(doc, dict):
        return {
            k: without_volatile(v)
            for k, v in doc.items()
            if k not in ("time", "command_line", "wall_time", "output_time")
        }
    if isinstance(doc, list):
        return [without_volatile(v) for v in doc]
    return doc


def load_json(path_or_text):
    text = Path(path_or_text).read_text() if isinstance(path_or_text, Path) else path_or_text
    return json.loads(text)
