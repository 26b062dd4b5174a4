//! `sweep.html` and its pictures: outcome maps over the first two numeric varied keys
//! (agree or not, contact or clear, how the case ended), the distribution of the largest
//! tip difference of every pair of models, and the worst cases with links to their reports.

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use super::file::SweepError;
use super::record::{CaseRecord, StageRecord, Status};
use super::resolve::Sweep;
use super::summary::{Table, number};

/// One picture: its file stem, caption, SVG text and PNG bytes.
pub struct Picture {
    /// File stem, e.g. `map-I-agreement`.
    pub name: String,
    /// Caption.
    pub title: String,
    /// SVG text.
    pub svg: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

/// A point of an outcome map: position and category (index into the legend).
struct MapData {
    keys: [String; 2],
    points: Vec<(f64, f64, usize)>,
    legend: Vec<(&'static str, RGBColor)>,
}

/// A histogram of log10 values per series.
struct HistData {
    label: String,
    series: Vec<(String, Vec<f64>)>,
}

const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(150, 150, 150);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const BLUE: RGBColor = RGBColor(31, 119, 180);

type Draw<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, m: &MapData, title: &str) -> Draw<DB> {
    let range = |f: fn(&(f64, f64, usize)) -> f64| {
        m.points.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)))
    };
    let ((lo, hi), (ylo, yhi)) = (range(|p| p.0), range(|p| p.1));
    let ((lo, hi), (ylo, yhi)) = if m.points.is_empty() { ((0.0, 1.0), (0.0, 1.0)) } else { ((lo, hi), (ylo, yhi)) };
    let pad = |a: f64, b: f64| if b > a { (b - a) * 0.05 } else { a.abs().max(1.0) * 0.05 };
    let (px, py) = (pad(lo, hi), pad(ylo, yhi));
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(lo - px..hi + px, ylo - py..yhi + py)?;
    chart.configure_mesh().x_desc(m.keys[0].as_str()).y_desc(m.keys[1].as_str()).light_line_style(WHITE.mix(0.0)).draw()?;
    let n = m.points.len().max(1) as f64;
    // Half-width of a marker: neighbours on a 20 × 20 grid just touch.
    let size = (110.0 / n.sqrt()).clamp(2.0, 9.0) as i32;
    for (k, (label, colour)) in m.legend.iter().enumerate() {
        let pts: Vec<(f64, f64)> = m.points.iter().filter(|p| p.2 == k).map(|p| (p.0, p.1)).collect();
        let c = *colour;
        chart
            .draw_series(pts.iter().map(|&(x, y)| EmptyElement::at((x, y)) + Rectangle::new([(-size, -size), (size, size)], c.filled())))?
            .label(format!("{label} ({})", pts.len()))
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()
}

fn draw_hist<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, h: &HistData, title: &str) -> Draw<DB> {
    let all: Vec<f64> = h.series.iter().flat_map(|s| s.1.iter().copied()).collect();
    let (lo, hi) = all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (lo, hi) = if all.is_empty() { (-6.0, 0.0) } else { ((lo - 0.25).floor(), (hi + 0.25).ceil()) };
    let bins = 40usize;
    let w = (hi - lo) / bins as f64;
    let counts: Vec<Vec<usize>> = h
        .series
        .iter()
        .map(|(_, v)| {
            let mut c = vec![0usize; bins];
            for &x in v {
                c[(((x - lo) / w) as usize).min(bins - 1)] += 1;
            }
            c
        })
        .collect();
    let top = counts.iter().flatten().copied().max().unwrap_or(1).max(1);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(lo..hi, 0usize..top + top / 10 + 1)?;
    chart.configure_mesh().x_desc(h.label.as_str()).y_desc("rows").draw()?;
    for (k, ((name, _), c)) in h.series.iter().zip(&counts).enumerate() {
        let colour = crate::plots::RUN_COLORS[(k + 1) % crate::plots::RUN_COLORS.len()];
        chart
            .draw_series(c.iter().enumerate().filter(|(_, n)| **n > 0).map(|(i, &n)| {
                let x0 = lo + w * i as f64;
                Rectangle::new([(x0 + w * 0.1, 0), (x0 + w * 0.9, n)], colour.mix(0.55).filled())
            }))?
            .label(name.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], colour.mix(0.55).filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    root.present()
}

const SIZE: (u32, u32) = (560, 460);

/// Draws a picture on the SVG backend.
type SvgDraw<'a> = &'a dyn Fn(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>;
/// Draws the same picture on the bitmap backend.
type PngDraw<'a> = &'a dyn Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>;
/// An outcome map: its name, the category of a stage, the legend.
type MapKind = (&'static str, fn(&StageRecord) -> usize, Vec<(&'static str, RGBColor)>);

fn render(name: String, title: String, draw: SvgDraw, draw_png: PngDraw) -> Result<Picture, SweepError> {
    crate::plots::register_font();
    let err = |message: String| SweepError::Plot { name: name.clone(), message };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        draw(&root).map_err(err)?;
    }
    let (w, h) = SIZE;
    let mut rgb = vec![0u8; 3 * (w * h) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        draw_png(&root).map_err(err)?;
    }
    let mut png = Vec::new();
    let mut enc = png::Encoder::new(&mut png, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Best);
    enc.write_header().and_then(|mut wr| wr.write_image_data(&rgb)).map_err(|e| err(e.to_string()))?;
    Ok(Picture { name, title, svg, png })
}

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
/// The reference model's barrier against its exact audit: 0 a real contact, 1 a false
/// alarm (some pseudo-distance below 0, no contact), 2 clear, 3 not run.
fn barrier(s: &StageRecord) -> usize {
    match (s.status, s.models.first()) {
        (Status::Ok, Some(m)) if m.contact => 0,
        (Status::Ok, Some(m)) if m.least_pseudo_distance.iter().any(|(_, p)| p.is_some_and(|p| p < 0.0)) => 1,
        (Status::Ok, Some(_)) => 2,
        _ => 3,
    }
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
    let numeric: Vec<usize> = (0..sweep.file.vary.len()).filter(|&j| records.iter().all(|r| r.values[j].number.is_some())).collect();
    for stage in &sweep.stages {
        let rows: Vec<(&CaseRecord, &StageRecord)> =
            records.iter().filter_map(|r| Some((r, r.stages.iter().find(|s| &s.stage == stage)?))).collect();
        if !numeric.is_empty() {
            let (jx, jy) = (numeric[0], numeric.get(1).copied());
            let keys = [sweep.file.vary[jx].key.clone(), jy.map_or("case".into(), |j| sweep.file.vary[j].key.clone())];
            let pos =
                |r: &CaseRecord| (r.values[jx].number.unwrap_or(0.0), jy.map_or(r.index as f64, |j| r.values[j].number.unwrap_or(0.0)));
            let maps: [MapKind; 4] = [
                ("agreement", agreement, vec![("agree", GREEN), ("disagree", RED), ("not run", GREY)]),
                ("contact", contact, vec![("contact", RED), ("clear", BLUE), ("not run", GREY)]),
                (
                    "barrier",
                    barrier,
                    vec![("contact (exact)", RED), ("false alarm: barrier < 0, clear", ORANGE), ("clear", BLUE), ("not run", GREY)],
                ),
                ("outcome", ended, vec![("ran", GREEN), ("no plan", ORANGE), ("failed", RED), ("invalid", GREY)]),
            ];
            for (what, f, legend) in maps {
                let points = rows.iter().map(|(r, s)| {
                    let (x, y) = pos(r);
                    (x, y, f(s))
                });
                let data = MapData { keys: keys.clone(), points: points.collect(), legend };
                let title = format!("Stage {stage}: {what}");
                let t2 = title.clone();
                out.push(render(
                    format!("map-{}-{what}", folder(stage)),
                    format!("Stage {stage}: {what} over {} and {}", keys[0], keys[1]),
                    &|root| draw_map(root, &data, &title).map_err(|e| e.to_string()),
                    &|root| draw_map(root, &data, &t2).map_err(|e| e.to_string()),
                )?);
            }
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
        let title = format!("Stage {stage}: tip differences between models");
        let t2 = title.clone();
        out.push(render(
            format!("differences-{}", folder(stage)),
            format!("Stage {stage}: distribution over the cases of the largest tip difference of each pair of models"),
            &|root| draw_hist(root, &data, &title).map_err(|e| e.to_string()),
            &|root| draw_hist(root, &data, &t2).map_err(|e| e.to_string()),
        )?);
    }
    Ok(out)
}

fn folder(stage: &str) -> String {
    stage.chars().map(|c| if c.is_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

#[derive(Serialize)]
struct Worst {
    id: String,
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

/// The page (its pictures inline).
pub fn page(sweep: &Sweep, records: &[CaseRecord], _table: &Table, pictures: &[Picture]) -> Result<String, SweepError> {
    let mut worst: Vec<(f64, Worst)> = Vec::new();
    for r in records {
        for s in &r.stages {
            let diff = s.pairs.iter().filter_map(|p| p.max_tip_difference).fold(f64::NEG_INFINITY, f64::max);
            let key = if s.status != Status::Ok { f64::INFINITY } else { diff };
            worst.push((
                key,
                Worst {
                    id: r.id.clone(),
                    stage: s.stage.clone(),
                    values: r.values.iter().map(|v| format!("{} = {}", v.key, v.value)).collect::<Vec<_>>().join(", "),
                    status: s.status.as_str(),
                    diff: if diff.is_finite() { number(diff) } else { String::new() },
                    failing: s.criteria.iter().filter(|c| !c.pass).map(|c| format!("{}: {}", c.of, c.name)).collect::<Vec<_>>().join("; "),
                    message: s.message.clone(),
                },
            ));
        }
    }
    // Worst first; ties in case order (the sort is stable).
    worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    worst.truncate(WORST);
    let counts: Vec<Counts> = sweep
        .stages
        .iter()
        .map(|st| {
            let rows: Vec<&StageRecord> = records.iter().filter_map(|r| r.stages.iter().find(|s| &s.stage == st)).collect();
            let ok: Vec<&&StageRecord> = rows.iter().filter(|s| s.status == Status::Ok).collect();
            Counts {
                stage: st.clone(),
                rows: rows.len(),
                ok: ok.len(),
                agree: ok.iter().filter(|s| s.agree == Some(true)).count(),
                disagree: ok.iter().filter(|s| s.agree == Some(false)).count(),
                contact: ok.iter().filter(|s| s.contact == Some(true)).count(),
                unplanned: rows.iter().filter(|s| s.status == Status::Unplanned).count(),
                invalid: rows.iter().filter(|s| s.status == Status::Invalid).count(),
                failed: rows.iter().filter(|s| s.status == Status::Failed).count(),
            }
        })
        .collect();
    #[derive(Serialize)]
    struct Fig<'a> {
        svg: &'a str,
        title: &'a str,
    }
    let figs = |maps: bool| -> Vec<Fig> {
        pictures.iter().filter(|p| p.name.starts_with("map-") == maps).map(|p| Fig { svg: &p.svg, title: &p.title }).collect()
    };
    let numeric: Vec<&str> = sweep
        .file
        .vary
        .iter()
        .enumerate()
        .filter(|(j, _)| records.iter().all(|r| r.values[*j].number.is_some()))
        .map(|(_, v)| v.key.as_str())
        .take(2)
        .collect();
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
    let ctx = minijinja::Value::from(minijinja::value::Serde(Page {
        name: &sweep.file.name,
        records: records.len(),
        total: sweep.case_count(),
        models: sweep.models.join(", "),
        stages: sweep.stages.join(", "),
        keys: sweep.file.vary.iter().map(|v| v.key.as_str()).collect::<Vec<_>>().join(", "),
        counts,
        maps: figs(true),
        map_keys: numeric.join(" and "),
        histograms: figs(false),
        worst: worst.into_iter().map(|w| w.1).collect(),
    }));
    let mut env = minijinja::Environment::new();
    env.add_template("sweep.html.j2", include_str!("../../templates/sweep.html.j2")).expect("the sweep template parses");
    env.get_template("sweep.html.j2")
        .and_then(|t| t.render(ctx))
        .map_err(|e| SweepError::Plot { name: "sweep.html".into(), message: e.to_string() })
}
