//! `audit`: the exact collision audit of any tool's run, streamed from a CSV file, standard
//! input or the caller's samples (Python's arrays), on the threads `xcheck audit` uses.

use std::path::Path;

use judge::audit::{AuditError, AuditReport, AuditSettings, SampleSource, audit_samples_until};
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Model, Scenario};

use super::env::Env;
use super::error::AppError;

/// Where the audited samples come from.
pub enum AuditSource<'a> {
    /// A trajectory CSV (`-`: standard input), read with these options.
    File(&'a Path, &'a ReadOptions),
    /// The caller's samples.
    Samples(&'a mut dyn SampleSource),
}

/// The audit of `source` against `scenario` (validated), within the environment's budgets;
/// stops when its cancel flag is set.
pub fn audit(env: &Env, scenario: &Scenario, source: AuditSource) -> Result<AuditReport, AppError> {
    let model = Model::new(scenario);
    let settings = AuditSettings::within(&env.limits);
    let run = |samples: &mut dyn SampleSource| audit_samples_until(&model, samples, &settings, env.cancel);
    let (n, n_obs) = (scenario.n_links(), scenario.obstacles.len());
    let report = match source {
        AuditSource::Samples(samples) => run(samples),
        AuditSource::File(path, opts) if path.as_os_str() == "-" => {
            let stdin = std::io::stdin().lock();
            SampleReader::with_source(stdin, "standard input", n, n_obs, opts).map_err(AuditError::from).and_then(|mut r| run(&mut r))
        }
        AuditSource::File(path, opts) => {
            let name = path.display().to_string();
            if path.is_dir() {
                return Err(AppError::About { key: name, reason: "is a directory, not a trajectory CSV".into() });
            }
            let file = std::fs::File::open(path).map_err(|e| AppError::About { key: name.clone(), reason: e.to_string() })?;
            SampleReader::with_source(file, &name, n, n_obs, opts).map_err(AuditError::from).and_then(|mut r| run(&mut r))
        }
    };
    Ok(report?)
}
