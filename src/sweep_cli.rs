//! `xcheck sweep`: validation campaigns (judge::sweep) on the command line.

use crate::outputs::say;
use std::path::{Path, PathBuf};

use campaign::{CampaignReport, RunOptions, Shard, Status, Sweep, SweepError};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::Failure;

/// Exit codes of `xcheck sweep`.
pub const SWEEP_EXIT_CODES: &str = "Exit codes:
  0  the campaign ran: every case and stage ran, the models agree, no contact
  1  the campaign ran with a negative finding in some row: disagreement, contact, no plan,
     an invalid case (each is a row with its message)
  2  bad input: the sweep file, its base scenario, a flag, a folder of another sweep or of
     another build
  3  runtime failure: a case's run failed (diverged, a step budget; its row says which, the
     summaries are written), writing failed, a merge is missing cases";

/// Run a validation campaign: every case of a sweep file, judged and audited.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true, after_help = SWEEP_EXIT_CODES)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The sweep file (TOML; `xcheck sweep --example` prints a commented one).
    #[arg(required_unless_present = "example")]
    file: Option<PathBuf>,
    /// The campaign folder: `cases/<id>.json` per case, `summary.csv`, `.json`, `.parquet`,
    /// `timings.csv`, `sweep.html`. Rerunning into it skips the cases already done.
    #[arg(long, required_unless_present_any = ["example", "profile"])]
    out: Option<PathBuf>,
    /// Run only the cases with index ≡ K (mod N), e.g. `--shard 0/4`; join the folders with
    /// `xcheck sweep merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Rerunning into a folder: run again the cases that were invalid or whose run failed
    /// (e.g. after raising a --limit), not only the missing ones.
    #[arg(long)]
    retry_failed: bool,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Print a commented example sweep file.
    #[arg(long)]
    example: bool,
    /// Instead of running the campaign: run its first N cases one after the other on one
    /// thread and print the CPU time of each part (models, audit, judging, record), with
    /// the cases per minute two cores would give. Writes nothing.
    #[arg(long, value_name = "N")]
    profile: Option<usize>,
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Join shard folders of one sweep into the summary a single run gives.
    Merge {
        /// The shard folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Write the full compare report (plots, animation) of one case: DIR/reports/ID/, replaced
    /// as a whole.
    Report {
        /// The campaign folder.
        dir: PathBuf,
        /// The case: its id (e.g. 000042-1a2b3c4d) or its index.
        case: String,
    },
}

fn sweep_failure(e: SweepError) -> Failure {
    if e.is_bad_input() { Failure::BadInput(e.into()) } else { Failure::Runtime(e.into()) }
}

/// Runs `xcheck sweep`.
pub fn sweep(a: &SweepArgs, limits: space_robot::Limits) -> Result<i32, Failure> {
    if a.example {
        print!("{}", campaign::EXAMPLE);
        return Ok(0);
    }
    match &a.command {
        Some(SweepCommand::Merge { dirs, out }) => merge(dirs, out, &limits),
        Some(SweepCommand::Report { dir, case }) => report(dir, case, &limits),
        None => {
            if let (Some(file), Some(n)) = (&a.file, a.profile) {
                return profile(file, n, &limits);
            }
            let (Some(file), Some(out)) = (&a.file, &a.out) else {
                return Err(Failure::BadInput(anyhow::anyhow!("xcheck sweep FILE --out DIR: both are needed")));
            };
            run(a, file, out, &limits)
        }
    }
}

/// A progress bar on stderr, hidden under `--quiet`.
fn bar(len: u64) -> ProgressBar {
    if crate::outputs::quiet() { ProgressBar::hidden() } else { ProgressBar::new(len) }
}

fn run(a: &SweepArgs, file: &Path, out: &Path, limits: &space_robot::Limits) -> Result<i32, Failure> {
    let sweep = Sweep::from_file(file, limits).map_err(sweep_failure)?.with_build(crate::outputs::build_info());
    let shard = a.shard.as_deref().map(Shard::parse).transpose().map_err(sweep_failure)?.unwrap_or(Shard::ALL);
    if let Some(n) = a.threads
        && !(1..=1024).contains(&n)
    {
        return Err(Failure::BadInput(anyhow::anyhow!("--threads = {n}: must lie in 1..=1024")));
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(a.threads.unwrap_or(0)).build()?;
    let pb = bar(0);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} cases, {per_sec}, eta {eta} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_prefix("sweep");
    let report = pool.install(|| {
        campaign::run_campaign(&sweep, out, RunOptions { shard, retry_failed: a.retry_failed }, &|done, todo| {
            pb.set_length(todo as u64);
            pb.set_position(done as u64);
        })
    });
    pb.finish_and_clear();
    let report = report.map_err(sweep_failure)?;
    say!(
        "{}: {} cases in this shard ({} run now, {} of them again; {} already done), {} of {} recorded in {}",
        sweep.file.name,
        report.in_shard,
        report.ran,
        report.retried,
        report.skipped,
        report.records.len(),
        report.total,
        out.display()
    );
    finish(&report, out)
}

/// Prints the counts and returns the exit code.
fn finish(report: &CampaignReport, out: &Path) -> Result<i32, Failure> {
    let rows: Vec<&campaign::StageRecord> = report.records.iter().flat_map(|r| &r.stages).collect();
    let count = |f: &dyn Fn(&campaign::StageRecord) -> bool| rows.iter().filter(|s| f(s)).count();
    say!(
        "  rows {}: agree {}, disagree {}, contact {}, no plan {}, invalid {}, failed {}",
        rows.len(),
        count(&|s| s.status == Status::Ok && s.agree == Some(true)),
        count(&|s| s.status == Status::Ok && s.agree == Some(false)),
        count(&|s| s.contact == Some(true)),
        count(&|s| s.status == Status::Unplanned),
        count(&|s| s.status == Status::Invalid),
        count(&|s| s.status == Status::Failed),
    );
    let again = report.records.iter().filter(|r| r.stages.iter().any(|s| s.retryable())).count();
    if again > 0 {
        say!("  {again} cases invalid or failed: once their cause is fixed (e.g. a raised --limit), rerun with --retry-failed");
    }
    say!("  open {}", out.join("sweep.html").display());
    match report.failed() {
        0 => Ok(if report.negative() { 1 } else { 0 }),
        n => Err(Failure::Runtime(anyhow::anyhow!(
            "{n} of {} rows failed at run time (status failed in summary.csv, with the message)",
            rows.len()
        ))),
    }
}

fn merge(dirs: &[PathBuf], out: &Path, limits: &space_robot::Limits) -> Result<i32, Failure> {
    let report = campaign::merge(dirs, out, limits, &crate::outputs::build_info()).map_err(sweep_failure)?;
    say!("merged {} folders: {} of {} cases into {}", dirs.len(), report.records.len(), report.total, out.display());
    let missing = report.total - report.records.len();
    let code = finish(&report, out);
    if missing > 0 {
        return Err(Failure::Runtime(anyhow::anyhow!(
            "{missing} of {} cases are in none of the folders: a shard did not finish",
            report.total
        )));
    }
    code
}

fn report(dir: &Path, case: &str, limits: &space_robot::Limits) -> Result<i32, Failure> {
    let bad = |m: String| Failure::BadInput(anyhow::anyhow!(m));
    let manifest = campaign::read_manifest(dir)
        .map_err(sweep_failure)?
        .ok_or_else(|| bad(format!("{}: has no sweep.json: not a campaign folder", dir.display())))?;
    let sweep = Sweep::from_manifest(&manifest, limits, &crate::outputs::build_info()).map_err(sweep_failure)?;
    let n = sweep.case_count();
    let index = match case.parse::<usize>() {
        Ok(i) => i,
        Err(_) => case
            .split('-')
            .next()
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or_else(|| bad(format!("CASE = {case}: expected a case id (000042-1a2b3c4d) or an index")))?,
    };
    if index >= n {
        return Err(bad(format!("CASE = {case}: the sweep has cases 0..{n}")));
    }
    let c = sweep.case(index);
    if case.contains('-') && c.id != case {
        return Err(bad(format!("CASE = {case}: no such case; case {index} is {}", c.id)));
    }
    let (scenario, knobs) = sweep.scenario_of(&c).map_err(|m| bad(format!("case {}: {m}", c.id)))?;
    let mut s = scenario;
    for st in &sweep.stages {
        match campaign::plan_stage(&s, st) {
            Ok(Some(planned)) => s = planned,
            Ok(None) => {}
            Err((_, m)) => return Err(Failure::Negative(anyhow::anyhow!("case {}, stage {st}: {m}", c.id))),
        }
    }
    let opts = judge::CompareOptions {
        models: campaign::case_models(&sweep.models, &knobs, limits),
        tolerances: sweep.file.tolerances.tolerances(),
        limits: *limits,
        ..Default::default()
    };
    let pb = if crate::outputs::quiet() { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    pb.set_message(format!("case {}", c.id));
    let results = judge::compare_all(&s, Some(&sweep.stages), &opts, &|_, _, _| pb.tick());
    pb.finish_and_clear();
    let results = results.map_err(|e| Failure::Runtime(e.into()))?;
    if crate::outputs::human() {
        print!("{}", report::page::text_summary(&results));
    }
    let out = dir.join("reports").join(&c.id);
    let files = report::write_outputs(&out, &s, &results).map_err(crate::cli::compare_failure)?;
    let page = campaign::refresh_page(&sweep, dir).map_err(sweep_failure)?;
    say!("wrote {} files; open {} (linked from {})", files.len(), out.join("report.html").display(), page.display());
    Ok(judge::exit_code(&results))
}

/// CPU time of the process (every thread), s.
fn process_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// `--profile N`: the per-case cost, part by part, in CPU seconds of one thread.
fn profile(file: &Path, n: usize, limits: &space_robot::Limits) -> Result<i32, Failure> {
    use judge::{Judged, compare_pair, conservation};
    let sweep = Sweep::from_file(file, limits).map_err(sweep_failure)?.with_build(crate::outputs::build_info());
    let n = n.min(sweep.case_count());
    if n == 0 {
        return Err(Failure::BadInput(anyhow::anyhow!("--profile = 0: profile at least one case")));
    }
    let tol = sweep.file.tolerances.tolerances();
    let mut parts: Vec<(String, f64)> = Vec::new();
    let mut add = |name: &str, t: f64| match parts.iter_mut().find(|p| p.0 == name) {
        Some(p) => p.1 += t,
        None => parts.push((name.to_string(), t)),
    };
    let wall = std::time::Instant::now();
    let start = process_cpu();
    let pb = bar(n as u64);
    for i in 0..n {
        pb.set_position(i as u64);
        let c = sweep.case(i);
        let t = process_cpu();
        let Ok((scenario, knobs)) = sweep.scenario_of(&c) else { continue };
        add("build and validate the case", process_cpu() - t);
        for st in &sweep.stages {
            let t = process_cpu();
            let s = match campaign::plan_stage(&scenario, st) {
                Ok(p) => p.unwrap_or_else(|| scenario.clone()),
                Err(_) => continue,
            };
            add("plan (automatic stages)", process_cpu() - t);
            let params = s.stage(st).map_err(|e| Failure::BadInput(e.into()))?.clone();
            let model = space_robot::Model::new(&s);
            let names: Vec<String> = model.obstacles.iter().map(|o| o.name.clone()).collect();
            let mut runs = Vec::new();
            for sim in campaign::case_models(&sweep.models, &knobs, limits) {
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
    say!("{}: {n} cases, parts one after the other, CPU seconds per case", sweep.file.name);
    for (name, t) in &parts {
        if !name.starts_with("(check") {
            say!("  {:<42} {:8.4} s  {:5.1} %", name, t / n as f64, 100.0 * t / (total - check));
        }
    }
    say!("  {:<42} {:8.4} s", "total (the parts one after the other)", per_case);
    say!("  {:<42} {:8.4} s", "run_case (the models in parallel threads)", check / n as f64);
    say!(
        "  => {:.0} cases per minute on 2 idle cores ({:.0} on one); wall {:.1} s here",
        120.0 / per_case,
        60.0 / per_case,
        wall.elapsed().as_secs_f64()
    );
    Ok(0)
}
