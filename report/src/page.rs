//! `report.html`: one self-contained page (no external file, script or font) that reads
//! as a validation report: each stage's verdict (agreement and exact contacts) and its
//! tip-path figure first, then the other plots and the animation as inline SVG, then the
//! evidence folded in `<details>` (opened where it holds a failure): the departures from
//! the reference, every pair's criteria, momentum conservation, the runs and the audit.
//!
//! The page is rendered by minijinja from `templates/report.html.j2`, which escapes every
//! value as HTML; only the SVGs (escaped as XML when drawn) are marked safe. The tables are
//! built from a list of runs ([`runs`]), one column each.

use minijinja::Value;
use minijinja::value::Serde;
use serde::Serialize;
use space_robot::Scenario;
use space_robot::intervals::describe;
use space_robot::math::Real;
use space_robot::obstacles::Obstacle;
use space_robot::provenance::Provenance;
use space_robot::run::RunOutput;
use space_robot::summary::RunSummary;

use crate::figure::Plot;
use crate::format::{fmt_length, fmt_num};
use judge::StageResult;
use judge::audit::{AuditReport, ObstacleAudit, body_label};
use judge::{Criterion, StageComparison};

const TEMPLATE: &str = include_str!("../templates/report.html.j2");
const TEMPLATE_NAME: &str = "report.html.j2";

/// One model's run of a stage, as the report shows it: one column of its tables.
#[derive(Debug, Clone, Copy)]
pub struct RunRef<'a> {
    /// Column heading, e.g. `bond graph`.
    pub label: &'a str,
    /// The run.
    pub run: &'a RunOutput,
    /// Its summary.
    pub summary: &'a RunSummary,
    /// Its exact collision audit.
    pub audit: &'a AuditReport,
}

/// The runs of a stage in column order, the reference first.
pub fn runs(r: &StageResult) -> Vec<RunRef<'_>> {
    r.runs.iter().map(|m| RunRef { label: &m.id, run: &m.output, summary: &m.summary, audit: &m.audit }).collect()
}

/// A number for a table cell: fixed for ordinary magnitudes, scientific otherwise.
fn fmt_val(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e-2 && x.abs() < 1e4 => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
        None => "—".into(),
    }
}

fn opt_t(t: Option<f64>) -> String {
    t.map_or("—".into(), |t| format!("{t:.2} s"))
}

/// The tolerances a pair was judged with, as one sentence.
///
/// ```
/// use judge::{compare_pair, Judged, Tolerances};
/// use engine::simulator::AgreementTolerances;
/// use space_robot::trajectory::Trajectory;
/// let empty = Trajectory::default();
/// let a = Judged { id: "a", trajectory: &empty, tolerances: AgreementTolerances::default() };
/// let c = compare_pair("I", &a, &a, &[], &Tolerances::default());
/// assert!(report::page::tolerance_sentence(&c).starts_with("tip 1 mm, joint angles 0.1°"));
/// ```
pub fn tolerance_sentence(c: &StageComparison) -> String {
    let t = &c.tolerances;
    format!(
        "tip {}, joint angles {}°, interval ends ±{} s (intervals merged across gaps < {} s), \
         tracking lost beyond {} (both models within {} s of each other)",
        fmt_length(c.tip_tolerance),
        fmt_num(c.joint_tolerance_deg),
        fmt_num(t.interval_end),
        fmt_num(t.merge_gap),
        fmt_length(t.lost_tracking),
        fmt_num(t.lost_tracking_time),
    )
}

#[derive(Serialize)]
struct Page<'a> {
    scenario: &'a str,
    agree: bool,
    /// "stage I, rapier: debris 23.19–24.32 s" for every run whose exact audit finds a contact.
    contacts: Vec<String>,
    stages: Vec<StageView>,
    provenance: ProvenanceView<'a>,
    extra: Vec<FigureView>,
}

/// One line per run whose exact audit finds a contact with an obstacle or itself.
fn contact_lines(results: &[StageResult]) -> Vec<String> {
    let mut out = Vec::new();
    for r in results {
        for m in r.runs.iter().filter(|m| m.audit.any_contact) {
            let mut what: Vec<String> = m
                .audit
                .obstacles
                .iter()
                .filter(|o| !o.contacts.is_empty())
                .map(|o| {
                    format!(
                        "{} {}",
                        o.name,
                        o.contacts.iter().map(|c| format!("{:.2}–{:.2} s", c.start, c.end)).collect::<Vec<_>>().join(", ")
                    )
                })
                .collect();
            if !m.audit.self_contacts.is_empty() {
                what.push("itself".into());
            }
            out.push(format!("stage {}, {}: {}", r.stage, m.id, what.join("; ")));
        }
    }
    out
}

/// The provenance table at the foot of the page.
#[derive(Serialize)]
struct ProvenanceView<'a> {
    rows: Vec<(&'static str, String)>,
    scenario_toml: &'a str,
}

impl<'a> ProvenanceView<'a> {
    fn of(p: &'a Provenance) -> Self {
        let b = &p.build;
        let unknown = || "unknown".to_string();
        let d = &b.dependencies;
        let rows = vec![
            ("xcheck", b.version.clone()),
            (
                "built from commit",
                b.commit.as_ref().map_or("unknown (not built in a git checkout)".into(), |c| {
                    format!("{c}{}", if b.dirty == Some(true) { " (with uncommitted changes)" } else { "" })
                }),
            ),
            ("rapier2d-f64", d.rapier2d_f64.clone().unwrap_or_else(unknown)),
            ("parry2d-f64", d.parry2d_f64.clone().unwrap_or_else(unknown)),
            ("diffsol", d.diffsol.clone().unwrap_or_else(unknown)),
            ("scenario SHA-256", p.scenario_sha256.clone()),
            ("command line", p.command_line.join(" ")),
            ("run at (UTC)", p.time.clone()),
        ];
        Self { rows, scenario_toml: &p.scenario_toml }
    }
}

/// A figure of a study shown after the stages (e.g. the convergence to the reference).
#[derive(Debug, Clone)]
pub struct ExtraFigure {
    /// The SVG, drawn by this crate (its text escaped as XML).
    pub svg: String,
    /// The caption, plain text.
    pub caption: String,
}

#[derive(Serialize)]
struct StageView {
    /// Anchor id, from the stage's position (names may hold any character).
    id: String,
    name: String,
    agree: bool,
    reference: String,
    /// The largest departure from the reference: model and tip difference.
    departure: String,
    failing: String,
    /// The contact lines of this stage (see [`contact_lines`]).
    contacts: Vec<String>,
    /// Every model conserves momentum.
    conserves: bool,
    schedule: String,
    departures: Table,
    pairs: Vec<PairView>,
    conservation: Vec<CriterionView>,
    tables: Vec<Table>,
    /// The tip-path figure, shown under the verdict.
    lead: Vec<FigureView>,
    /// The other figures and the animation.
    figures: Vec<FigureView>,
}

#[derive(Serialize)]
struct PairView {
    label: String,
    agree: bool,
    judged_until: String,
    tracking_lost_by: String,
    cut_short: bool,
    /// Empty when the tips never part.
    parted_at_time: String,
    max_tip_difference: String,
    tolerances: String,
    criteria: Vec<CriterionView>,
}

#[derive(Serialize)]
struct CriterionView {
    name: String,
    value: String,
    tolerance: String,
    unit: String,
    at: String,
    pass: bool,
    /// Neither pass nor fail (`Criterion::not_judged`).
    not_judged: bool,
    detail: String,
}

#[derive(Serialize)]
struct Table {
    title: String,
    /// Shown unfolded (it holds a failure).
    open: bool,
    numeric: bool,
    columns: Vec<String>,
    rows: Vec<TableRow>,
}

#[derive(Serialize)]
struct TableRow {
    label: String,
    cells: Vec<String>,
}

#[derive(Serialize)]
struct FigureView {
    /// The SVG, marked safe: its text was escaped as XML when it was drawn.
    svg: Value,
    caption: String,
}

fn row(label: impl Into<String>, runs: &[RunRef], cell: impl Fn(&RunRef) -> String) -> TableRow {
    TableRow { label: label.into(), cells: runs.iter().map(cell).collect() }
}

/// Name of obstacle `k` as the runs' summaries give it.
fn obstacle_name(runs: &[RunRef], k: usize) -> String {
    runs.iter().find_map(|r| r.summary.obstacles.get(k)).map_or_else(|| format!("obstacle {}", k + 1), |o| o.name.clone())
}

fn obstacle_count(runs: &[RunRef]) -> usize {
    runs.iter().map(|r| r.summary.obstacles.len().max(r.audit.obstacles.len())).max().unwrap_or(0)
}

fn runs_table(runs: &[RunRef]) -> Table {
    let mut rows = vec![
        row("method", runs, |r| r.run.method.clone()),
        row("steps", runs, |r| r.run.stats.steps.to_string()),
        row("rhs / Jacobian evals", runs, |r| format!("{} / {}", r.run.stats.rhs_evals, r.run.stats.jacobian_evals)),
        row("wall time", runs, |r| format!("{:.3} s", r.run.stats.wall_time)),
        row("tracking error RMS", runs, |r| format!("{:.3e} m", r.summary.tracking_rms)),
        row("tracking error max", runs, |r| format!("{:.3e} m", r.summary.tracking_max)),
        row("tracking lost at", runs, |r| opt_t(r.summary.tracking_lost_at)),
        row("max |p|", runs, |r| fmt_val(r.summary.max_linear_momentum) + " kg m/s"),
        row("max |L|", runs, |r| fmt_val(r.summary.max_angular_momentum) + " kg m²/s"),
    ];
    for k in 0..obstacle_count(runs) {
        let name = obstacle_name(runs, k);
        let cell =
            |f: fn(&space_robot::summary::ObstacleSummary) -> String| move |r: &RunRef| r.summary.obstacles.get(k).map_or("—".into(), f);
        rows.push(row(format!("{name}: pseudo < 0 (joints)"), runs, cell(|o| describe(&o.pseudo))));
        rows.push(row(format!("{name}: pseudo < 0 (arm)"), runs, cell(|o| describe(&o.pseudo_arm))));
        rows.push(row(format!("{name}: clearance < 0"), runs, cell(|o| describe(&o.clearance))));
        rows.push(row(format!("{name}: least clearance"), runs, cell(|o| format!("{:.4} m", o.min_clearance))));
    }
    Table { title: "Runs".into(), open: false, numeric: true, columns: runs.iter().map(|r| r.label.to_string()).collect(), rows }
}

fn audit_table(runs: &[RunRef], obstacles: &[Obstacle]) -> Table {
    let mut rows = Vec::new();
    for k in 0..obstacle_count(runs) {
        let name = obstacle_name(runs, k);
        let cell = |f: fn(&ObstacleAudit) -> String| move |r: &RunRef| r.audit.obstacles.get(k).map_or("—".into(), f);
        rows.push(row(format!("{name}: contacts (exact, continuous)"), runs, cell(|o| describe(&o.contacts))));
        if let Some(o) = obstacles.get(k).filter(|o| !o.motion.is_static()) {
            rows.push(row(format!("{name}: its centre at each contact (start → end)"), runs, |r: &RunRef| {
                let Some(a) = r.audit.obstacles.get(k) else { return "—".into() };
                if a.contacts.is_empty() {
                    return "none".into();
                }
                let at = |t: Real| {
                    let c = o.center_at(t);
                    format!("({:.3}, {:.3}) m", c.x, c.y)
                };
                a.contacts.iter().map(|iv| format!("{} → {}", at(iv.start), at(iv.end))).collect::<Vec<_>>().join("; ")
            }));
        }
        rows.push(row(
            format!("{name}: least clearance"),
            runs,
            cell(|o| format!("{:.4} m at {:.2} s ({})", o.min_clearance, o.min_at, body_label(o.closest_body))),
        ));
        rows.push(row(format!("{name}: barrier (arm) < 0"), runs, cell(|o| describe(&o.barrier.barrier))));
        rows.push(row(format!("{name}: barrier false alarms"), runs, cell(|o| describe(&o.barrier.false_alarms))));
        rows.push(row(format!("{name}: barrier misses"), runs, cell(|o| describe(&o.barrier.misses))));
        rows.push(row(
            format!("{name}: contacts found only between samples"),
            runs,
            cell(|o| o.bodies.iter().map(|b| b.between_samples.len()).sum::<usize>().to_string()),
        ));
    }
    rows.push(row("self-collision (non-adjacent bodies)", runs, |r| describe(&r.audit.self_contacts)));
    rows.push(row("least self-clearance", runs, |r| {
        r.audit.min_self_clearance.as_ref().map_or("—".into(), |(c, l, t)| format!("{c:.4} m ({l}) at {t:.2} s"))
    }));
    rows.push(row("between-sample check", runs, |r| {
        let c = &r.audit.continuous;
        format!(
            "{} intervals, {} certified at once, {} casts ({} hits, {} confirmed), {} found, {} unresolved",
            c.intervals, c.certified_at_once, c.casts, c.cast_hits, c.cast_hits_confirmed, c.contacts_found, c.unresolved
        )
    }));
    let open = runs.iter().any(|r| r.audit.any_contact);
    Table { title: "Exact collision audit".into(), open, numeric: false, columns: runs.iter().map(|r| r.label.to_string()).collect(), rows }
}

fn criterion_view(k: &Criterion) -> CriterionView {
    CriterionView {
        name: k.name.clone(),
        value: fmt_val(k.value),
        tolerance: fmt_val(Some(k.tolerance)),
        unit: k.unit.clone(),
        at: opt_t(k.at),
        pass: k.pass,
        not_judged: k.not_judged,
        detail: k.detail.clone(),
    }
}

fn schedule_text(schedule: &[(f64, [usize; 2])]) -> String {
    schedule.iter().map(|(t, p)| format!("{t} s: {{{}, {}}}", p[0], p[1])).collect::<Vec<_>>().join("; ")
}

fn pair_view(c: &StageComparison) -> PairView {
    PairView {
        label: c.label(),
        agree: c.agree,
        judged_until: format!("{:.2} s", c.judged_until),
        tracking_lost_by: c.tracking_lost_by.clone().unwrap_or_default(),
        cut_short: c.cut_short,
        parted_at_time: c.parted_at.map_or(String::new(), |t| format!("{t:.2} s")),
        max_tip_difference: format!("{:.3e} m", c.max_tip_difference_full_run),
        tolerances: tolerance_sentence(c),
        criteria: c.criteria.iter().map(criterion_view).collect(),
    }
}

/// How far each model departs from the reference: one row per model.
fn departures_table(r: &StageResult) -> Table {
    let cols = ["verdict", "max tip difference (judged)", "tolerance", "max joint difference", "parted at", "tracking lost", "momentum"];
    let rows = r
        .against_reference()
        .map(|c| {
            let value = |name: &str| c.criterion(name).map_or("—".into(), |k| fmt_val(k.value));
            let conserves = r.run(&c.models[1]).is_some_and(|m| m.conserves());
            TableRow {
                label: c.models[1].clone(),
                cells: vec![
                    if c.agree { "agrees".into() } else { "DISAGREES".into() },
                    value("tip position") + " m",
                    fmt_length(c.tip_tolerance),
                    value("joint angles") + "°",
                    opt_t(c.parted_at),
                    c.tracking_lost_at.map_or("no".into(), |t| format!("{t:.2} s")),
                    if conserves { "conserved".into() } else { "DRIFTS".into() },
                ],
            }
        })
        .collect();
    Table {
        title: format!("Departure from the reference ({})", r.reference().id),
        open: !r.agree(),
        numeric: false,
        columns: cols.map(String::from).to_vec(),
        rows,
    }
}

fn stage_view(index: usize, r: &StageResult, figs: &[Plot], anim: &str, obstacles: &[Obstacle]) -> StageView {
    let runs = runs(r);
    let view = |p: &Plot| FigureView { svg: Value::from_safe_string(strip_xml_decl(&p.svg).to_string()), caption: p.title.clone() };
    let (lead, rest): (Vec<&Plot>, Vec<&Plot>) = figs.iter().partition(|p| p.name == "tip_path");
    let mut figures: Vec<FigureView> = rest.into_iter().map(view).collect();
    figures.push(FigureView {
        svg: Value::from_safe_string(strip_xml_decl(anim).to_string()),
        caption: format!("Stage {}: animation of every arm (loops).", r.stage),
    });
    let worst = r.against_reference().max_by(|a, b| a.max_tip_difference_full_run.total_cmp(&b.max_tip_difference_full_run));
    StageView {
        id: format!("stage-{}", index + 1),
        name: r.stage.clone(),
        agree: r.agree(),
        reference: r.reference().id.clone(),
        departure: worst.map_or("—".into(), |c| format!("{}: {:.3e} m", c.models[1], c.max_tip_difference_full_run)),
        failing: r.failing().join("; "),
        contacts: contact_lines(std::slice::from_ref(r)),
        conserves: r.runs.iter().all(|m| m.conserves()),
        schedule: schedule_text(&r.schedule),
        departures: departures_table(r),
        pairs: r.pairs.iter().map(pair_view).collect(),
        conservation: r.runs.iter().flat_map(|m| m.conservation.iter().map(criterion_view)).collect(),
        tables: vec![runs_table(&runs), audit_table(&runs, obstacles)],
        lead: lead.into_iter().map(view).collect(),
        figures,
    }
}

/// The whole page. `plots[i]` are the static plots and the animation of `results[i]`.
///
/// Every string from the scenario or the results is escaped by the template; the template
/// is compiled in, so rendering fails only if it is broken (the crate's tests render it).
/// `provenance` is shown at the foot; `extra` figures after the stages.
pub fn html(
    scenario: &Scenario,
    results: &[StageResult],
    plots: &[(Vec<Plot>, String)],
    provenance: &Provenance,
    extra: &[ExtraFigure],
) -> String {
    let obstacles = Obstacle::all(scenario);
    let page = Page {
        scenario: &scenario.name,
        agree: !results.is_empty() && results.iter().all(|r| r.agree()),
        contacts: contact_lines(results),
        stages: results.iter().zip(plots).enumerate().map(|(i, (r, (figs, anim)))| stage_view(i, r, figs, anim, &obstacles)).collect(),
        provenance: ProvenanceView::of(provenance),
        extra: extra
            .iter()
            .map(|f| FigureView { svg: Value::from_safe_string(strip_xml_decl(&f.svg).to_string()), caption: f.caption.clone() })
            .collect(),
    };
    crate::template::render(TEMPLATE_NAME, TEMPLATE, Value::from(Serde(&page))).expect("the report template renders")
}

/// An SVG document without its XML declaration, for inlining in HTML.
fn strip_xml_decl(svg: &str) -> &str {
    let s = svg.trim_start();
    if s.starts_with("<?xml") { s.find("?>").map_or(s, |i| &s[i + 2..]) } else { s }
}
