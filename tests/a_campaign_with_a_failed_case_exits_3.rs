//! Guards the campaign's exit code and the cluster job files: a case whose run failed makes
//! `xcheck sweep` (and a merge holding it) exit 3 as `compare` does, after writing every row;
//! the SLURM and Kubernetes shard scripts pass 0 and 1 (a finding) as success and fail on 3.

use std::path::Path;
use std::process::Command;

use crate::run_xcheck::codes_and_text as xcheck;

#[test]
fn a_diverged_case_makes_the_campaign_exit_3() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut base = space_robot::Scenario::paper();
    base.stages.truncate(1);
    base.duration = 1.0;
    std::fs::write(d.join("base.toml"), base.to_toml_string()).unwrap();
    // Rapier at 0.01 s, 5.5 times its stability limit here, diverges within 0.1 s.
    let sweep = "name = \"diverges\"\nbase = \"base.toml\"\nmodels = [\"rigid\", \"rapier\"]\n[[vary]]\nkey = \"settings.rapier.dt\"\nvalues = [1e-3, 0.01]\n";
    std::fs::write(d.join("s.toml"), sweep).unwrap();
    let (s, o) = (d.join("s.toml").display().to_string(), d.join("o").display().to_string());
    let (code, out, err) = xcheck(&["sweep", &s, "--out", &o]);
    assert_eq!(code, 3, "{out}{err}");
    assert!(err.contains("1 of 2 rows failed at run time"), "{err}");
    let csv = std::fs::read_to_string(d.join("o").join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "every row is written: {csv}");
    assert!(csv.lines().nth(2).unwrap().contains(",failed,"));
    let (code, _, err) = xcheck(&["sweep", "merge", &o, "--out", &d.join("m").display().to_string()]);
    assert_eq!(code, 3, "{err}");
}

/// A stand-in `xcheck` in `dir` that exits `code`.
fn fake_xcheck(dir: &Path, code: i32) -> std::path::PathBuf {
    let bin = dir.join(format!("bin{code}"));
    std::fs::create_dir_all(&bin).unwrap();
    let exe = bin.join("xcheck");
    std::fs::write(&exe, format!("#!/bin/sh\nexit {code}\n")).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    bin
}

/// The exit code of `script` (a shell script's text) run by `sh` with `xcheck` exiting `code`.
fn job_exit(script: &str, code: i32, args: &[&str]) -> i32 {
    let dir = tempfile::tempdir().unwrap();
    let bin = fake_xcheck(dir.path(), code);
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let file = dir.path().join("job.sh");
    std::fs::write(&file, script).unwrap();
    let out = Command::new("bash")
        .arg(&file)
        .args(args)
        .env("PATH", path)
        .env("XCHECK", bin.join("xcheck"))
        .env("SLURM_ARRAY_TASK_ID", "0")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .env("JOB_COMPLETION_INDEX", "0")
        .env("SHARDS", "2")
        .output()
        .unwrap();
    out.status.code().unwrap_or(-1)
}

/// The shell script of every container of the Kubernetes file (the block after `- |`).
fn k8s_scripts(yaml: &str) -> Vec<String> {
    let mut scripts = Vec::new();
    let mut lines = yaml.lines().peekable();
    while let Some(l) = lines.next() {
        if l.trim() == "- |" {
            let indent = lines.peek().map_or(0, |n| n.len() - n.trim_start().len());
            let mut body = String::new();
            while let Some(n) = lines.next_if(|n| n.trim().is_empty() || n.len() - n.trim_start().len() >= indent) {
                body.push_str(n.get(indent..).unwrap_or(""));
                body.push('\n');
            }
            scripts.push(body);
        }
    }
    scripts
}

#[test]
fn job_files_fail_on_exit_3_and_pass_findings() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy");
    let read = |p: &str| std::fs::read_to_string(root.join(p)).unwrap();
    let mut scripts = vec![("slurm shard", read("slurm/sweep-array.sbatch")), ("slurm merge", read("slurm/merge.sbatch"))];
    let k8s = k8s_scripts(&read("k8s/sweep-job.yaml"));
    assert_eq!(k8s.len(), 2, "the shard and the merge container");
    scripts.extend(k8s.into_iter().map(|s| ("k8s", s)));
    for (name, script) in &scripts {
        for (xcheck_exit, job) in [(0, 0), (1, 0), (2, 2), (3, 3)] {
            assert_eq!(job_exit(script, xcheck_exit, &["s.toml", "root"]), job, "{name}: xcheck exit {xcheck_exit}");
        }
    }
}
