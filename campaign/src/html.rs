//! `sweep.html` and its pictures: outcome maps over the first two numeric varied keys
//! (agree or not, contact or clear, how the case ended), the distribution of the largest
//! tip difference of every pair of models, and the worst cases with links to their reports.

use std::path::Path;

use serde::Serialize;

use crate::file::SweepError;
use crate::maps::{BLUE, Fill, GREEN, GREY, HistData, HistFigure, MapData, MapFigure, ORANGE, PURPLE, RED, picture};
use crate::record::{CaseRecord, StageRecord, Status};
use crate::resolve::Sweep;
use crate::summary::number;
pub use report::figure::Plot as Picture;

/// An outcome map: its name, the category of a stage, the legend.
type MapKind = (&'static str, fn(&StageRecord) -> usize, Vec<(&'static str, plotters::style::RGBColor)>);

fn agreement(s: &StageRecord) -> usize {
    match (s.status, s.agree) {
        (Status::Ok, Some(true)) => 0,
        (Status::Ok, _) => 1,
        _ => 2,
    }
}
fn contact(s: &StageRecord) -> usize {
    match (s.status, s.contact) {
        (Status::Ok, Some(true)) => 0,
        (Status::Ok, _) => 1,
        _ => 2,
    }
}
/// The reference model's barrier (the paper's pseudo-distance of the joints and the tip)
/// against its exact audit: 0 a contact the barrier saw (some pseudo-distance below 0), 1 a
/// contact it missed (every pseudo-distance ≥ 0), 2 a false alarm (below 0, no contact),
/// 3 clear, 4 not run.
fn barrier(s: &StageRecord) -> usize {
    let below = |m: &crate::record::ModelRecord| m.least_pseudo_distance.iter().any(|(_, p)| p.is_some_and(|p| p < 0.0));
    match (s.status, s.models.first()) {
        (Status::Ok, Some(m)) if m.contact && below(m) => 0,
        (Status::Ok, Some(m)) if m.contact => 1,
        (Status::Ok, Some(m)) if below(m) => 2,
        (Status::Ok, Some(_)) => 3,
        _ => 4,
    }
}
/// The least exact clearance of any model to any obstacle, m (None: not run, no obstacle).
fn least_clearance(s: &StageRecord) -> Option<f64> {
    let all = s.models.iter().flat_map(|m| m.least_clearance.iter().filter_map(|(_, c)| *c));
    if s.status == Status::Ok { all.reduce(f64::min) } else { None }
}
fn ended(s: &StageRecord) -> usize {
    match s.status {
        Status::Ok => 0,
        Status::Unplanned => 1,
        Status::Failed => 2,
        Status::Invalid => 3,
    }
}

/// Every picture of the campaign.
pub fn pictures(sweep: &Sweep, records: &[CaseRecord]) -> Result<Vec<Picture>, SweepError> {
    let mut out = Vec::new();
    let numeric = numeric_keys(sweep, records);
    for stage in &sweep.stages {
        let rows: Vec<(&CaseRecord, &StageRecord)> =
            records.iter().filter_map(|r| Some((r, r.stages.iter().find(|s| &s.stage == stage)?))).collect();
        if let Some(&jx) = numeric.first() {
            out.extend(maps(sweep, stage, &rows, jx, numeric.get(1).copied())?);
        }
        let mut series: Vec<(String, Vec<f64>)> = Vec::new();
        for (_, s) in &rows {
            for p in &s.pairs {
                if let Some(d) = p.max_tip_difference.filter(|d| *d > 0.0) {
                    match series.iter_mut().find(|x| x.0 == p.of) {
                        Some(x) => x.1.push(d.log10()),
                        None => series.push((p.of.clone(), vec![d.log10()])),
                    }
                }
            }
        }
        let data = HistData { label: "log10 of the largest tip difference over the run (m)".into(), series };
        let fig = HistFigure { data, title: format!("Stage {stage}: tip differences between models") };
        let caption = format!("Stage {stage}: distribution over the cases of the largest tip difference of each pair of models");
        out.push(picture(&fig, format!("differences-{}", folder(stage)), caption)?);
    }
    Ok(out)
}

/// The indices of the varied keys whose every value is a number.
fn numeric_keys(sweep: &Sweep, records: &[CaseRecord]) -> Vec<usize> {
    (0..sweep.file.vary.len()).filter(|&j| records.iter().all(|r| r.values[j].number.is_some())).collect()
}

/// The maps of one stage over key `jx` and key `jy` (or the case index): the four outcome
/// maps and the least clearance.
fn maps(
    sweep: &Sweep,
    stage: &str,
    rows: &[(&CaseRecord, &StageRecord)],
    jx: usize,
    jy: Option<usize>,
) -> Result<Vec<Picture>, SweepError> {
    let key = |j: usize| sweep.file.vary[j].key.clone();
    let keys = [key(jx), jy.map_or("case".into(), key)];
    let at = |r: &CaseRecord, j: usize| r.values[j].number.unwrap_or(0.0);
    let points: Vec<(f64, f64)> = rows.iter().map(|(r, _)| (at(r, jx), jy.map_or(r.index as f64, |j| at(r, j)))).collect();
    let label = if sweep.base.name == "paper" { "the paper's position" } else { "the base scenario's position" };
    let base = match (sweep.base_number(&keys[0]), jy.and_then(|_| sweep.base_number(&keys[1]))) {
        (Some(x), Some(y)) => Some(((x, y), label.to_string())),
        _ => None,
    };
    let kinds: [MapKind; 4] = [
        ("agreement", agreement, vec![("agree", GREEN), ("disagree", RED), ("not run", GREY)]),
        ("contact", contact, vec![("contact", RED), ("clear", BLUE), ("not run", GREY)]),
        (
            "barrier",
            barrier,
            vec![
                ("contact, barrier < 0 too", RED),
                ("contact missed: barrier ≥ 0", PURPLE),
                ("false alarm: barrier < 0, clear", ORANGE),
                ("clear", BLUE),
                ("not run", GREY),
            ],
        ),
        ("outcome", ended, vec![("ran", GREEN), ("no plan", ORANGE), ("failed", RED), ("invalid", GREY)]),
    ];
    let mut fills: Vec<(&str, Fill)> = kinds
        .into_iter()
        .map(|(what, f, legend)| (what, Fill::Categories { of: rows.iter().map(|(_, s)| f(s)).collect(), legend }))
        .collect();
    fills.push(("clearance", Fill::Clearance(rows.iter().map(|(_, s)| least_clearance(s)).collect())));
    let mut out = Vec::new();
    for (what, fill) in fills {
        let caption = match what {
            "clearance" => format!(
                "Stage {stage}: least clearance of any model to any obstacle over {} and {} (the summary's least clearance; below 0: a contact); \
                 the black line is zero, interpolated between neighbouring cases of a full grid",
                keys[0], keys[1]
            ),
            _ => format!("Stage {stage}: {what} over {} and {}", keys[0], keys[1]),
        };
        let data = MapData { keys: keys.clone(), points: points.clone(), fill, base: base.clone() };
        let title = format!("Stage {stage}: {}", if what == "clearance" { "least clearance" } else { what });
        out.push(picture(&MapFigure { data, title }, format!("map-{}-{what}", folder(stage)), caption)?);
    }
    Ok(out)
}

fn folder(stage: &str) -> String {
    stage.chars().map(|c| if c.is_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

#[derive(Serialize)]
struct Worst {
    id: String,
    /// Its report exists: the id links to it.
    report: bool,
    stage: String,
    values: String,
    status: &'static str,
    diff: String,
    failing: String,
    message: String,
}

#[derive(Serialize)]
struct Counts {
    stage: String,
    rows: usize,
    ok: usize,
    agree: usize,
    disagree: usize,
    contact: usize,
    unplanned: usize,
    invalid: usize,
    failed: usize,
}

/// Most worst cases listed.
const WORST: usize = 25;

impl Worst {
    /// Stage `s` of case `r`, with its sort key: the largest tip difference, or infinity when
    /// the stage did not end well.
    fn of(r: &CaseRecord, s: &StageRecord, dir: &Path) -> (f64, Worst) {
        let diff = s.pairs.iter().filter_map(|p| p.max_tip_difference).fold(f64::NEG_INFINITY, f64::max);
        let key = if s.status != Status::Ok { f64::INFINITY } else { diff };
        let worst = Worst {
            id: r.id.clone(),
            report: dir.join("reports").join(&r.id).join("report.html").is_file(),
            stage: s.stage.clone(),
            values: r.values.iter().map(|v| format!("{} = {}", v.key, v.value)).collect::<Vec<_>>().join(", "),
            status: s.status.as_str(),
            diff: if diff.is_finite() { number(diff) } else { String::new() },
            failing: s.criteria.iter().filter(|c| !c.pass).map(|c| format!("{}: {}", c.of, c.name)).collect::<Vec<_>>().join("; "),
            message: s.message.clone(),
        };
        (key, worst)
    }
}

/// The [`WORST`] worst stages of every case, worst first; ties in case order.
fn worst_cases(records: &[CaseRecord], dir: &Path) -> Vec<Worst> {
    let mut worst: Vec<(f64, Worst)> = records.iter().flat_map(|r| r.stages.iter().map(move |s| Worst::of(r, s, dir))).collect();
    // The sort is stable.
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    worst.truncate(WORST);
    worst.into_iter().map(|w| w.1).collect()
}

impl Counts {
    /// How the records' runs of stage `st` ended.
    fn of(st: &str, records: &[CaseRecord]) -> Counts {
        let rows: Vec<&StageRecord> = records.iter().filter_map(|r| r.stages.iter().find(|s| s.stage == st)).collect();
        let ok: Vec<&&StageRecord> = rows.iter().filter(|s| s.status == Status::Ok).collect();
        Counts {
            stage: st.to_string(),
            rows: rows.len(),
            ok: ok.len(),
            agree: ok.iter().filter(|s| s.agree == Some(true)).count(),
            disagree: ok.iter().filter(|s| s.agree == Some(false)).count(),
            contact: ok.iter().filter(|s| s.contact == Some(true)).count(),
            unplanned: rows.iter().filter(|s| s.status == Status::Unplanned).count(),
            invalid: rows.iter().filter(|s| s.status == Status::Invalid).count(),
            failed: rows.iter().filter(|s| s.status == Status::Failed).count(),
        }
    }
}

/// A picture as the page template shows it.
#[derive(Serialize)]
struct Fig<'a> {
    svg: &'a str,
    title: &'a str,
}

/// The outcome maps (`maps`) or the other pictures.
fn figs(pictures: &[Picture], maps: bool) -> Vec<Fig<'_>> {
    pictures.iter().filter(|p| p.name.starts_with("map-") == maps).map(|p| Fig { svg: &p.svg, title: &p.title }).collect()
}

/// What the page template is given.
#[derive(Serialize)]
struct Page<'a> {
    name: &'a str,
    records: usize,
    total: usize,
    models: String,
    stages: String,
    keys: String,
    counts: Vec<Counts>,
    maps: Vec<Fig<'a>>,
    map_keys: String,
    histograms: Vec<Fig<'a>>,
    worst: Vec<Worst>,
}

/// The page (its pictures inline).
/// A case's id is a link where its report exists in `dir` (`xcheck sweep report` writes it).
pub fn page(sweep: &Sweep, records: &[CaseRecord], pictures: &[Picture], dir: &Path) -> Result<String, SweepError> {
    let worst = worst_cases(records, dir);
    let counts: Vec<Counts> = sweep.stages.iter().map(|st| Counts::of(st, records)).collect();
    let numeric: Vec<&str> = numeric_keys(sweep, records).into_iter().take(2).map(|j| sweep.file.vary[j].key.as_str()).collect();
    let ctx = minijinja::Value::from(minijinja::value::Serde(Page {
        name: &sweep.file.name,
        records: records.len(),
        total: sweep.case_count(),
        models: sweep.models.join(", "),
        stages: sweep.stages.join(", "),
        keys: sweep.file.vary.iter().map(|v| v.key.as_str()).collect::<Vec<_>>().join(", "),
        counts,
        maps: figs(pictures, true),
        map_keys: numeric.join(" and "),
        histograms: figs(pictures, false),
        worst,
    }));
    report::template::render("sweep.html.j2", include_str!("../templates/sweep.html.j2"), ctx)
        .map_err(|e| SweepError::Plot { name: "sweep.html".into(), message: e.to_string() })
}
