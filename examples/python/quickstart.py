"""xcheck from Python in three steps: run the paper, audit a NumPy trajectory, a small sweep.

    pip install ./python pandas pyarrow      # from the repository's root
    python examples/python/quickstart.py [SWEEP_DIR]

(The test suite runs this script: python/tests/test_examples_run.py.)
"""

import sys
import tempfile

import numpy as np

import xcheck

# 1. Every model on the paper's stage I, judged pair by pair and audited.
paper = xcheck.Scenario.paper()
report = xcheck.compare(paper, stages="I")
print(f"stage I: agree={report.agree}, certified clear={report.certified_clear} (exit {report.exit_code})")
crit = report.criteria("I")
print(crit[["model_a", "model_b", "criterion", "value", "tolerance", "pass"]].head(8).to_string(index=False))

# 2. The exact audit of a trajectory from any engine, here a NumPy one: the rigid model's
#    run with the base moved 5 cm in -x from t = 20 s on (it then hits the hexagon).
rigid = report.run("I", "rigid")
t, base, q = rigid.t, rigid.base.copy(), rigid.q
base[t > 20.0, 0] -= 0.05
found = xcheck.audit(paper, t, base, q)
print(f"audit of the NumPy trajectory: {found}")
for c in found.contacts[:3]:
    print(f"  contact {c['pair']}: {c['start']:.2f}–{c['end']:.2f} s")
print("  least clearances:", {k: round(v["clearance"], 4) for k, v in found.least_clearances.items()})

# 3. A small sweep into pandas: the hexagon's centre at two x positions, two models.
out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="xcheck-sweep-")
df = xcheck.sweep(
    {
        "name": "hexagon x, stage I",
        "base": "paper",
        "stages": ["I"],
        "models": ["rigid", "bondgraph"],
        "vary": [{"key": "obstacles.hexagon.center[0]", "values": [0.90, 0.95]}],
    },
    out=out,
)
print(f"sweep rows: {len(df)} (exit {df.attrs['exit_code']}); columns {', '.join(df.columns[:6])}, …")
print(df.iloc[:, :8].to_string(index=False))
