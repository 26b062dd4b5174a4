//! `xcheck sweep FILE --profile N`: the per-case cost, part by part, in CPU seconds of one
//! thread. Writes nothing that survives.

use std::path::Path;

use campaign::{ModelKnobs, Sweep};
use engine::simulator::AgreementTolerances;
use judge::{Judged, Tolerances, compare_pair, conservation};
use space_robot::Scenario;
use space_robot::run::RunOutput;

use crate::context::{Ctx, say};
use crate::exit::{Failure, bad_msg, classed};
use crate::progress::plain_bar;

/// CPU time of the process (every thread), s.
fn process_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// One model's profiled run: its id, its tolerances, its output and its audit.
type ProfiledRun = (String, AgreementTolerances, RunOutput, judge::AuditReport);

/// The CPU seconds of each part, summed over the cases, in the order first met.
#[derive(Default)]
struct Parts(Vec<(String, f64)>);

impl Parts {
    /// Adds `t` seconds to the part `name`.
    fn add(&mut self, name: &str, t: f64) {
        match self.0.iter_mut().find(|p| p.0 == name) {
            Some(p) => p.1 += t,
            None => self.0.push((name.to_string(), t)),
        }
    }

    /// Adds the CPU time since `t0` to the part `name`.
    fn since(&mut self, name: &str, t0: f64) {
        self.add(name, process_cpu() - t0);
    }
}

/// `--profile N`: the per-case cost, part by part, in CPU seconds of one thread.
pub fn run(ctx: &Ctx, file: &Path, n: usize) -> Result<i32, Failure> {
    let sweep = Sweep::from_file(file, &ctx.setup).map_err(classed)?.with_build(crate::context::build_info());
    let n = n.min(sweep.case_count());
    if n == 0 {
        return Err(bad_msg(format!("--profile = 0: profile at least one case")));
    }
    let tol = sweep.file.tolerances.tolerances();
    let mut parts = Parts::default();
    let wall = std::time::Instant::now();
    let start = process_cpu();
    let pb = plain_bar(ctx, n as u64);
    for i in 0..n {
        pb.set_position(i as u64);
        profile_case(ctx, &sweep, i, &tol, &mut parts)?;
    }
    pb.finish_and_clear();
    say_profile(ctx, &sweep, n, &parts, process_cpu() - start, wall.elapsed().as_secs_f64())?;
    Ok(0)
}

/// Times case `i` part by part, then as the campaign runs it.
fn profile_case(ctx: &Ctx, sweep: &Sweep, i: usize, tol: &Tolerances, parts: &mut Parts) -> Result<(), Failure> {
    let c = sweep.case(i);
    let t = process_cpu();
    let Ok((scenario, knobs)) = sweep.scenario_of(&c) else { return Ok(()) };
    parts.since("build and validate the case", t);
    for st in &sweep.stages {
        profile_stage(ctx, sweep, &scenario, &knobs, st, tol, parts)?;
    }
    let t = process_cpu();
    let rec = campaign::run_case(sweep, &c);
    let cost_of_everything = process_cpu() - t;
    let t = process_cpu();
    let json = serde_json::to_string_pretty(&rec)?;
    let dir = std::env::temp_dir().join(format!("xcheck-profile-{}", std::process::id()));
    space_robot::write_file(&dir.join("case.json"), json.as_bytes()).map_err(|e| Failure::Runtime(e.into()))?;
    parts.since("write the record", t);
    let _ = std::fs::remove_dir_all(&dir);
    parts.add("(check: run_case as the campaign runs it)", cost_of_everything);
    Ok(())
}

/// Times one stage of a case: planning, each model's run and audit, and the judging.
fn profile_stage(
    ctx: &Ctx,
    sweep: &Sweep,
    scenario: &Scenario,
    knobs: &ModelKnobs,
    st: &str,
    tol: &Tolerances,
    parts: &mut Parts,
) -> Result<(), Failure> {
    let t = process_cpu();
    let s = match campaign::plan_stage(scenario, st, &sweep.registry, &sweep.limits) {
        Ok(p) => p.unwrap_or_else(|| scenario.clone()),
        Err(_) => return Ok(()),
    };
    parts.since("plan (automatic stages)", t);
    let params = s.stage(st).map_err(|e| Failure::BadInput(e.into()))?.clone();
    let model = space_robot::Model::new(&s);
    let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
    let mut runs: Vec<ProfiledRun> = Vec::new();
    for sim in campaign::case_models(&sweep.registry, &sweep.models, knobs, ctx.limits()) {
        let t = process_cpu();
        let out = sim.run(&s, &params, &space_robot::run::NoProgress);
        parts.since(&format!("run {}", sim.id()), t);
        let Ok(out) = out else { continue };
        let t = process_cpu();
        let audit =
            judge::audit::audit_sampled(&model, &out.trajectory, &Default::default(), None).map_err(|e| Failure::Runtime(e.into()))?;
        parts.since("audit (exact shapes, between samples)", t);
        runs.push((sim.id(), sim.tolerances(), out, audit));
    }
    let t = process_cpu();
    std::hint::black_box(judge_runs(st, &runs, &names, tol));
    parts.since("judge (pairs, conservation, summaries)", t);
    Ok(())
}

/// Judges the runs as a case does (pairs, conservation, summaries); the number of verdicts.
fn judge_runs(st: &str, runs: &[ProfiledRun], names: &[String], tol: &Tolerances) -> usize {
    let judged: Vec<Judged> = runs.iter().map(|(id, tol, out, _)| Judged { id, trajectory: &out.trajectory, tolerances: *tol }).collect();
    let mut verdicts = 0;
    for a in 0..judged.len() {
        verdicts += conservation(&judged[a], tol).len();
        for b in a + 1..judged.len() {
            verdicts += compare_pair(st, &judged[a], &judged[b], names, tol).criteria.len();
        }
        let _ = space_robot::summary::RunSummary::of(&runs[a].2.trajectory, names);
    }
    verdicts
}

/// Prints each part's CPU seconds per case and the cases per minute they give.
fn say_profile(ctx: &Ctx, sweep: &Sweep, n: usize, parts: &Parts, total: f64, wall: f64) -> Result<(), Failure> {
    let check = parts.0.iter().find(|p| p.0.starts_with("(check")).map_or(0.0, |p| p.1);
    let per_case = (total - check) / n as f64;
    say!(ctx, "{}: {n} cases, parts one after the other, CPU seconds per case", sweep.file.name);
    for (name, t) in &parts.0 {
        if !name.starts_with("(check") {
            say!(ctx, "  {:<42} {:8.4} s  {:5.1} %", name, t / n as f64, 100.0 * t / (total - check));
        }
    }
    say!(ctx, "  {:<42} {:8.4} s", "total (the parts one after the other)", per_case);
    say!(ctx, "  {:<42} {:8.4} s", "run_case (the models in parallel threads)", check / n as f64);
    say!(ctx, "  => {:.0} cases per minute on 2 idle cores ({:.0} on one); wall {:.1} s here", 120.0 / per_case, 60.0 / per_case, wall);
    Ok(())
}
