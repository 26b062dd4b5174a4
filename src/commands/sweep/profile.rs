//! `xcheck sweep FILE --profile N`: the per-case cost, part by part, in CPU seconds of one
//! thread. Writes nothing that survives.

use std::path::Path;

use campaign::Sweep;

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

/// `--profile N`: the per-case cost, part by part, in CPU seconds of one thread.
pub fn run(ctx: &Ctx, file: &Path, n: usize) -> Result<i32, Failure> {
    use judge::{Judged, compare_pair, conservation};
    let sweep = Sweep::from_file(file, &ctx.setup).map_err(classed)?.with_build(crate::context::build_info());
    let n = n.min(sweep.case_count());
    if n == 0 {
        return Err(bad_msg(format!("--profile = 0: profile at least one case")));
    }
    let tol = sweep.file.tolerances.tolerances();
    let mut parts: Vec<(String, f64)> = Vec::new();
    let mut add = |name: &str, t: f64| match parts.iter_mut().find(|p| p.0 == name) {
        Some(p) => p.1 += t,
        None => parts.push((name.to_string(), t)),
    };
    let wall = std::time::Instant::now();
    let start = process_cpu();
    let pb = plain_bar(ctx, n as u64);
    for i in 0..n {
        pb.set_position(i as u64);
        let c = sweep.case(i);
        let t = process_cpu();
        let Ok((scenario, knobs)) = sweep.scenario_of(&c) else { continue };
        add("build and validate the case", process_cpu() - t);
        for st in &sweep.stages {
            let t = process_cpu();
            let s = match campaign::plan_stage(&scenario, st, &sweep.registry, &sweep.limits) {
                Ok(p) => p.unwrap_or_else(|| scenario.clone()),
                Err(_) => continue,
            };
            add("plan (automatic stages)", process_cpu() - t);
            let params = s.stage(st).map_err(|e| Failure::BadInput(e.into()))?.clone();
            let model = space_robot::Model::new(&s);
            let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
            let mut runs = Vec::new();
            for sim in campaign::case_models(&sweep.registry, &sweep.models, &knobs, ctx.limits()) {
                let t = process_cpu();
                let out = sim.run(&s, &params, &space_robot::run::NoProgress);
                add(&format!("run {}", sim.id()), process_cpu() - t);
                let Ok(out) = out else { continue };
                let t = process_cpu();
                let audit =
                    judge::audit::audit_model(&model, &out.trajectory, &Default::default()).map_err(|e| Failure::Runtime(e.into()))?;
                add("audit (exact shapes, between samples)", process_cpu() - t);
                runs.push((sim.id(), sim.tolerances(), out, audit));
            }
            let t = process_cpu();
            let judged: Vec<Judged> =
                runs.iter().map(|(id, tol, out, _)| Judged { id, trajectory: &out.trajectory, tolerances: *tol }).collect();
            let mut verdicts = 0;
            for a in 0..judged.len() {
                verdicts += conservation(&judged[a], &tol).len();
                for b in a + 1..judged.len() {
                    verdicts += compare_pair(st, &judged[a], &judged[b], &names, &tol).criteria.len();
                }
                let _ = space_robot::summary::RunSummary::of(&runs[a].2.trajectory, &names);
            }
            add("judge (pairs, conservation, summaries)", process_cpu() - t);
            std::hint::black_box(verdicts);
        }
        let t = process_cpu();
        let rec = campaign::run_case(&sweep, &c);
        let cost_of_everything = process_cpu() - t;
        let t = process_cpu();
        let json = serde_json::to_string_pretty(&rec)?;
        let dir = std::env::temp_dir().join(format!("xcheck-profile-{}", std::process::id()));
        space_robot::write_file(&dir.join("case.json"), json.as_bytes()).map_err(|e| Failure::Runtime(e.into()))?;
        add("write the record", process_cpu() - t);
        let _ = std::fs::remove_dir_all(&dir);
        add("(check: run_case as the campaign runs it)", cost_of_everything);
    }
    pb.finish_and_clear();
    let total = process_cpu() - start;
    let check = parts.iter().find(|p| p.0.starts_with("(check")).map_or(0.0, |p| p.1);
    let per_case = (total - check) / n as f64;
    say!(ctx, "{}: {n} cases, parts one after the other, CPU seconds per case", sweep.file.name);
    for (name, t) in &parts {
        if !name.starts_with("(check") {
            say!(ctx, "  {:<42} {:8.4} s  {:5.1} %", name, t / n as f64, 100.0 * t / (total - check));
        }
    }
    say!(ctx, "  {:<42} {:8.4} s", "total (the parts one after the other)", per_case);
    say!(ctx, "  {:<42} {:8.4} s", "run_case (the models in parallel threads)", check / n as f64);
    say!(
        ctx,
        "  => {:.0} cases per minute on 2 idle cores ({:.0} on one); wall {:.1} s here",
        120.0 / per_case,
        60.0 / per_case,
        wall.elapsed().as_secs_f64()
    );
    Ok(0)
}
