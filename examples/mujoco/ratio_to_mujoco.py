"""Our whole `xcheck simulate` process against MuJoCo's stepping loop, side by side in one run.

    python examples/mujoco/ratio_to_mujoco.py XCHECK_BINARY[,XCHECK_BINARY...] [REPEATS]

For n = 6, 24 and 48 links (`xcheck scenario --links N`, the paper's arm cut into N links):
MuJoCo's C loop over the exported robot (`mj_step(model, data, nstep=60000)`: 60 s at 1 ms,
no controller, no output) against the whole process `XCHECK simulate --model M --stage
STAGE --rtol 5e-7 --atol 5e-9 --out F --quiet` for the rigid model and the bond graph, on
stages I and III. Each figure is the least of REPEATS (default 5) wall times, every side
interleaved; the ratio is ours / MuJoCo's (BENCHMARKS.md: goal <= 0.1). Use a release build.
Several binaries (comma-separated: a build before a change and one after) are timed side by
side in the same run, each against the same MuJoCo figure.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco

import xcheck


def mujoco_loop(scenario: xcheck.Scenario) -> float:
    model = mujoco.MjModel.from_xml_string(xcheck.export_mjcf(scenario))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    start = time.perf_counter()
    mujoco.mj_step(model, data, nstep=int(round(60.0 / model.opt.timestep)))
    return time.perf_counter() - start


def ours(binary: str, scenario_file: Path, model: str, stage: str, out: Path) -> float:
    args = [binary, "simulate", "--model", model, "--stage", stage, "--rtol", "5e-7", "--atol", "5e-9",
            "--scenario", str(scenario_file), "--out", str(out), "--quiet"]
    start = time.perf_counter()
    subprocess.run(args, check=True)
    return time.perf_counter() - start


def main() -> int:
    binaries = sys.argv[1].split(",")
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print(f"MuJoCo {mujoco.__version__}; least of {repeats}, interleaved")
    ours_head = " | ".join(f"{b} (s) | ratio" for b in binaries)
    print(f"| n | model | stage | MuJoCo loop (s) | {ours_head} |")
    print("| ---: | --- | --- | ---: |" + " ---: | ---: |" * len(binaries))
    with tempfile.TemporaryDirectory() as d:
        for n in (6, 24, 48):
            scenario = xcheck.Scenario.paper(links=n)
            path = Path(d) / f"links{n}.toml"
            path.write_text(scenario.to_toml())
            for model in ("bondgraph", "rigid"):
                for stage in ("I", "III"):
                    best_mj, best = float("inf"), [float("inf")] * len(binaries)
                    for _ in range(repeats):
                        best_mj = min(best_mj, mujoco_loop(scenario))
                        for i, b in enumerate(binaries):
                            best[i] = min(best[i], ours(b, path, model, stage, Path(d) / "run.csv"))
                    cells = " | ".join(f"{t:.4f} | {t / best_mj:.3f}" for t in best)
                    print(f"| {n} | {model} | {stage} | {best_mj:.3f} | {cells} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
