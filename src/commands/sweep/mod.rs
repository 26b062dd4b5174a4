//! `xcheck sweep`: validation campaigns (the `campaign` crate) on the command line: run a
//! sweep file into a folder, merge shard folders, one case's full report
//! ([`case_report`]), the per-case cost ([`profile`]).

mod case_report;
mod profile;

use std::path::{Path, PathBuf};

use campaign::{CampaignReport, RunOptions, Shard, Status, Sweep};
use clap::{Args, Subcommand};
use indicatif::ProgressStyle;

use crate::context::{Ctx, say};
use crate::exit::{Failure, bad_msg, classed};
use crate::progress::plain_bar;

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
    /// Run every case's models itself: share no run between cases whose model inputs are
    /// equal (the summaries are the same bytes either way; see docs/sweeps.md).
    #[arg(long)]
    no_share: bool,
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

/// Runs `xcheck sweep`.
pub fn run(ctx: &Ctx, a: &SweepArgs) -> Result<i32, Failure> {
    if a.example {
        crate::context::out(format_args!("{}", campaign::EXAMPLE))?;
        return Ok(0);
    }
    match &a.command {
        Some(SweepCommand::Merge { dirs, out }) => merge(ctx, dirs, out),
        Some(SweepCommand::Report { dir, case }) => case_report::run(ctx, dir, case),
        None => {
            if let (Some(file), Some(n)) = (&a.file, a.profile) {
                return profile::run(ctx, file, n);
            }
            let (Some(file), Some(out)) = (&a.file, &a.out) else {
                return Err(bad_msg("xcheck sweep FILE --out DIR: both are needed".into()));
            };
            campaign_run(ctx, a, file, out)
        }
    }
}

fn campaign_run(ctx: &Ctx, a: &SweepArgs, file: &Path, out: &Path) -> Result<i32, Failure> {
    let sweep = Sweep::from_file(file, &ctx.setup).map_err(classed)?.with_build(crate::context::build_info());
    let shard = a.shard.as_deref().map(Shard::parse).transpose().map_err(classed)?.unwrap_or(Shard::ALL);
    if let Some(n) = a.threads
        && !(1..=1024).contains(&n)
    {
        return Err(bad_msg(format!("--threads = {n}: must lie in 1..=1024")));
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(a.threads.unwrap_or(0)).build()?;
    let pb = plain_bar(ctx, 0);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} cases, {per_sec}, eta {eta} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_prefix("sweep");
    let report = pool.install(|| {
        campaign::run_campaign(&sweep, out, RunOptions { shard, retry_failed: a.retry_failed, share: !a.no_share }, &|done, todo| {
            pb.set_length(todo as u64);
            pb.set_position(done as u64);
        })
    });
    pb.finish_and_clear();
    let report = report.map_err(classed)?;
    say!(
        ctx,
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
    finish(ctx, &report, out)
}

/// Prints the counts and returns the exit code.
fn finish(ctx: &Ctx, report: &CampaignReport, out: &Path) -> Result<i32, Failure> {
    let rows: Vec<&campaign::StageRecord> = report.records.iter().flat_map(|r| &r.stages).collect();
    let count = |f: &dyn Fn(&campaign::StageRecord) -> bool| rows.iter().filter(|s| f(s)).count();
    say!(
        ctx,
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
        say!(ctx, "  {again} cases invalid or failed: once their cause is fixed (e.g. a raised --limit), rerun with --retry-failed");
    }
    say!(ctx, "  open {}", out.join("sweep.html").display());
    match report.failed() {
        0 => Ok(if report.negative() { 1 } else { 0 }),
        n => Err(Failure::Runtime(anyhow::anyhow!(
            "{n} of {} rows failed at run time (status failed in summary.csv, with the message)",
            rows.len()
        ))),
    }
}

fn merge(ctx: &Ctx, dirs: &[PathBuf], out: &Path) -> Result<i32, Failure> {
    let report = campaign::merge(dirs, out, &ctx.setup, &crate::context::build_info()).map_err(classed)?;
    say!(ctx, "merged {} folders: {} of {} cases into {}", dirs.len(), report.records.len(), report.total, out.display());
    let missing = report.total - report.records.len();
    let code = finish(ctx, &report, out);
    if missing > 0 {
        return Err(Failure::Runtime(anyhow::anyhow!(
            "{missing} of {} cases are in none of the folders: a shard did not finish",
            report.total
        )));
    }
    code
}
