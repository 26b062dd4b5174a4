"""examples/python/quickstart.py runs as written and says what it found."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_quickstart_runs(tmp_path):
    p = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / "quickstart.py"), str(tmp_path / "sweep")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=1800,
    )
    assert p.returncode == 0, p.stderr
    assert "stage I:" in p.stdout and "audit of the NumPy trajectory:" in p.stdout and "sweep rows:" in p.stdout
