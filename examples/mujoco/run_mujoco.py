"""MuJoCo as a fourth model: the exported robot, driven by xcheck's controller, judged.

    pip install ./python mujoco pandas       # from the repository's root
    python examples/mujoco/run_mujoco.py [--out out/mujoco] [--stages I,II,III]

For each stage of the paper scenario this loads the robot as MJCF (``xcheck.export_mjcf``),
runs it in MuJoCo at its 1 ms step for the stage's 60 s, driven by ``xcheck.Controller`` (the
exact law our models use), and judges the run against our three models: in Python with
``xcheck.compare(..., external={"mujoco@STAGE": arrays})`` and on the command line with
``xcheck compare --with mujoco=FILE@STAGE``; the two verdicts must be the same. It prints,
and writes to OUT/agreement.json, the largest tip distance to the rigid model per stage
(required: at most 1e-4 m), and the time of MuJoCo's own stepping loop (``mj_step`` over
60 s in C, no controller, no output), the divisor of BENCHMARKS.md's ratios. The report
with MuJoCo beside the three models is OUT/report/report.html.

How the controller drives MuJoCo. The tip PID's torques of the active pair come from
``Controller.torques`` at every step (its integral advances by the step, as in the Rapier
model). The locks' PD servo (K_p = K_d = 5e4, so K_d / I is about 1e5 1/s) is too stiff for
any explicit step of 1 ms, so, as the Rapier model does with its implicit springs, it is
handed to MuJoCo's own joint spring and damper, which MuJoCo integrates implicitly: each
locked joint j gets stiffness K_p about the controller's hold angle ``theta_lock[j]`` and
damping K_d (+ the scenario's joint damping), the same law tau = K_p (theta_lock - theta) -
K_d thetadot. The run is recorded at every 1 ms step with its rates, so momentum is judged
too; xcheck interpolates it onto the stage's 10 ms samples.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import tomllib

import mujoco
import numpy as np

import xcheck

#: Largest tip distance to the rigid model allowed on every stage, m (issue 25).
TIP_BOUND = 1e-4


def load(scenario: xcheck.Scenario):
    """The exported robot in MuJoCo, with the addresses of our coordinates."""
    model = mujoco.MjModel.from_xml_string(xcheck.export_mjcf(scenario))
    n = scenario.n_links
    joints = ["base_x", "base_y", "base_angle"] + [f"joint{j}" for j in range(1, n + 1)]
    qpos = np.array([model.joint(j).qposadr[0] for j in joints])
    dof = np.array([model.joint(j).dofadr[0] for j in joints])
    return model, qpos, dof


def run_stage(scenario: xcheck.Scenario, stage: str) -> dict:
    """One stage in MuJoCo at its own step: arrays t, base, q and velocity at every step."""
    model, qpos, dof = load(scenario)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    params = tomllib.loads(scenario.to_toml())
    kp, kd = params["lock"]["kp"], params["lock"]["kd"]
    damping = params["links"]["joint_damping"]
    n, dt = scenario.n_links, model.opt.timestep
    steps = int(round(params["duration"] / dt))
    ctrl = xcheck.Controller(scenario, stage)
    tau = np.zeros(n)
    t = np.empty(steps + 1)
    coords = np.empty((steps + 1, n + 3))
    rates = np.empty((steps + 1, n + 3))
    arm_q, arm_v = qpos[3:], dof[3:]
    arm_joint = [model.joint(f"joint{j}").id for j in range(1, n + 1)]
    for k in range(steps + 1):
        x, v = data.qpos[qpos], data.qvel[dof]
        t[k], coords[k], rates[k] = data.time, x, v
        if k == steps:
            break
        ctrl.torques(data.time, x[:3], v[:3], x[3:], v[3:], out=tau)
        locked = np.array(ctrl.locked)
        for j in range(n):
            model.jnt_stiffness[arm_joint[j]] = kp if locked[j] else 0.0
            model.qpos_spring[arm_q[j]] = ctrl.theta_lock[j] if locked[j] else 0.0
            model.dof_damping[arm_v[j]] = damping + (kd if locked[j] else 0.0)
        data.ctrl[:] = np.where(locked, 0.0, tau)
        mujoco.mj_step(model, data)
    return {"t": t, "base": coords[:, :3], "q": coords[:, 3:], "velocity": rates}


def time_stepping(scenario: xcheck.Scenario, repeats: int = 5) -> float:
    """The best of ``repeats`` timings of MuJoCo's C loop over the stage's 60 s, s."""
    model, _, _ = load(scenario)
    data = mujoco.MjData(model)
    steps = int(round(60.0 / model.opt.timestep))
    best = float("inf")
    for _ in range(repeats):
        mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
        start = time.perf_counter()
        mujoco.mj_step(model, data, nstep=steps)
        best = min(best, time.perf_counter() - start)
    return best


def tip_to_rigid(report: xcheck.CompareReport, stage: str) -> float:
    """The largest tip distance between the rigid model and MuJoCo on the stage, m."""
    crit = report.criteria(stage)
    row = crit[(crit.model_a == "rigid") & (crit.model_b == "mujoco") & (crit.criterion == "tip position")]
    return float(row.value.iloc[0])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/mujoco")
    parser.add_argument("--stages", default="I,II,III")
    parser.add_argument("--models", default="rigid,bondgraph,rapier", help="our models to judge MuJoCo against")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    scenario = xcheck.Scenario.paper()
    stages = args.stages.split(",")
    models = args.models.split(",")
    runs, files = {}, {}
    for stage in stages:
        start = time.perf_counter()
        runs[stage] = run_stage(scenario, stage)
        files[stage] = os.path.join(args.out, f"mujoco-{stage}.csv")
        r = runs[stage]
        xcheck.write_run_csv(files[stage], r["t"], r["base"], r["q"], r["velocity"])
        print(f"stage {stage}: MuJoCo with the controller, {len(runs[stage]['t'])} steps in {time.perf_counter() - start:.2f} s")
    report = xcheck.compare(scenario, models=models, stages=stages, external={f"mujoco@{s}": runs[s] for s in stages})
    report.write(os.path.join(args.out, "report"))
    with_args = sum((["--with", f"mujoco={files[s]}@{s}"] for s in stages), [])
    cli_json = os.path.join(args.out, "cli-report.json")
    stage_flag = ["--stage", stages[0]] if len(stages) == 1 else []
    code = xcheck.main(["compare", "--quiet", "--models", ",".join(models), *stage_flag, *with_args,
                        "--out", os.path.join(args.out, "cli"), "--json", cli_json])
    cli = json.load(open(cli_json))
    tips = {s: tip_to_rigid(report, s) for s in stages}
    loop = time_stepping(scenario)
    summary = {
        "tip_to_rigid_m": tips,
        "bound_m": TIP_BOUND,
        "agree": report.agree,
        "cli_agree": cli["agree"],
        "cli_exit_code": code,
        "mujoco_step_loop_60s_s": loop,
        "mujoco_version": mujoco.__version__,
    }
    with open(os.path.join(args.out, "agreement.json"), "w") as f:
        json.dump(summary, f, indent=2)
    for s in stages:
        print(f"stage {s}: max |tip_rigid - tip_mujoco| = {tips[s]:.3e} m (bound {TIP_BOUND:g} m)")
    print(f"verdict: Python agree={report.agree}, command line agree={cli['agree']} (exit {code})")
    print(f"MuJoCo {mujoco.__version__} stepping loop, 60 s at 1 ms: {loop:.4f} s")
    ok = all(v <= TIP_BOUND for v in tips.values()) and report.agree == cli["agree"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
