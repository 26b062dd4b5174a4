//! The sweep's maps: the legend beside the data, never over it; the barrier map colours
//! the barrier's misses; a least-clearance map on a colour scale with its zero contour;
//! the paper's position ringed. Checked on the SVG's structure, not its pixels.

use crate::sweep_common;
use sweep_common::*;

use campaign::{CaseRecord, Picture, Shard, pictures};

/// A 3 × 3 grid of the hexagon's centre around the paper's (0.90, 0.72) m.
const GRID: &str = r#"
name = "grid"
base = "paper"
stages = ["I"]
models = ["rigid", "rapier"]
[[vary]]
key = "obstacles.hexagon.center[0]"
grid = { from = 0.8, to = 1.0, steps = 3 }
[[vary]]
key = "obstacles.hexagon.center[1]"
grid = { from = 0.62, to = 0.82, steps = 3 }
"#;

const PURPLE: &str = "#7528A0";

/// The grid's records, their outcomes set by hand: least clearance 0.95 − x m, so contact
/// on the right column (x = 1.0) only; the barrier below 0 on that column's lower two cases
/// and at the lower left (a false alarm), so its top case is the barrier's one miss.
fn records() -> (campaign::Sweep, Vec<CaseRecord>) {
    let sweep = sweep(GRID);
    let dir = tempfile::tempdir().unwrap();
    let mut records = run(&sweep, dir.path(), Shard::ALL, 2).records;
    assert_eq!(records.len(), 9);
    for r in &mut records {
        let (x, y) = xy(r);
        let st = &mut r.stages[0];
        let clearance = 0.95 - x;
        let barrier = if (x > 0.95 && y < 0.8) || (x < 0.85 && y < 0.65) { -0.01 } else { 0.05 };
        st.contact = Some(clearance < 0.0);
        for m in &mut st.models {
            m.contact = clearance < 0.0;
            m.least_clearance[0].1 = Some(clearance);
            m.least_pseudo_distance[0].1 = Some(barrier);
        }
    }
    (sweep, records)
}

fn xy(r: &CaseRecord) -> (f64, f64) {
    (r.values[0].number.unwrap(), r.values[1].number.unwrap())
}

fn picture<'a>(all: &'a [Picture], name: &str) -> &'a str {
    &all.iter().find(|p| p.name == name).unwrap_or_else(|| panic!("no picture {name}")).svg
}

/// The value of attribute `name` in the element text `el`.
fn attr(el: &str, name: &str) -> f64 {
    let i = el.find(&format!(" {name}=\"")).unwrap_or_else(|| panic!("no {name} in {el}")) + name.len() + 3;
    el[i..i + el[i..].find('"').unwrap()].parse().unwrap()
}

fn elements<'a>(svg: &'a str, tag: &str) -> Vec<&'a str> {
    svg.match_indices(&format!("<{tag} ")).map(|(i, _)| &svg[i..i + svg[i..].find('>').unwrap()]).collect()
}

/// The data squares (width = height > the legend's 10 px swatches), in drawing order:
/// one per case, in case order.
fn squares(svg: &str) -> Vec<&str> {
    elements(svg, "rect").into_iter().filter(|r| attr(r, "width") == attr(r, "height") && attr(r, "width") > 12.0).collect()
}

/// The x of the text element holding `label`.
fn text_x(svg: &str, label: &str) -> f64 {
    let i = svg.find(&format!(">\n{label}\n</text>")).unwrap_or_else(|| panic!("no legend text {label:?}"));
    attr(&svg[svg[..i].rfind("<text ").unwrap()..i], "x")
}

fn points(el: &str) -> Vec<(f64, f64)> {
    let p = &el[el.find("points=\"").unwrap() + 8..];
    p[..p.find('"').unwrap()]
        .split_whitespace()
        .map(|xy| {
            let (x, y) = xy.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

fn fill(el: &str) -> (u8, u8, u8) {
    let i = el.find("fill=\"#").unwrap() + 7;
    let h = |k: usize| u8::from_str_radix(&el[i + k..i + k + 2], 16).unwrap();
    (h(0), h(2), h(4))
}

#[test]
fn every_map_keeps_its_legend_beside_the_data_and_rings_the_paper() {
    let (sweep, records) = records();
    let all = pictures(&sweep, &records).unwrap();
    for what in ["agreement", "contact", "barrier", "outcome", "clearance"] {
        let svg = picture(&all, &format!("map-I-{what}"));
        let sq = squares(svg);
        assert_eq!(sq.len(), 9, "{what}: one square per case");
        let right = sq.iter().map(|r| attr(r, "x") + attr(r, "width")).fold(0.0, f64::max);
        // Legend texts (and the scale's) start right of every square; the axes' are centred.
        let legend: Vec<f64> =
            elements(svg, "text").into_iter().filter(|t| t.contains("text-anchor=\"start\"")).map(|t| attr(t, "x")).collect();
        assert!(legend.len() >= 3, "{what}: no legend");
        assert!(legend.iter().all(|&x| x > right), "{what}: a legend text (x = {legend:?}) lies over the data (right edge {right})");
        text_x(svg, "the paper&apos;s position");
        // The ring is centred on the square of the paper's case.
        let paper = sq[records.iter().position(|r| (xy(r).0 - 0.9).abs() < 1e-9 && (xy(r).1 - 0.72).abs() < 1e-9).unwrap()];
        let centre = (attr(paper, "x") + attr(paper, "width") / 2.0, attr(paper, "y") + attr(paper, "height") / 2.0);
        assert!(
            elements(svg, "circle").iter().any(|c| (attr(c, "cx") - centre.0).abs() <= 1.0 && (attr(c, "cy") - centre.1).abs() <= 1.0),
            "{what}: no ring on the paper's position {centre:?}"
        );
    }
}

#[test]
fn the_barrier_map_colours_its_misses() {
    let (sweep, records) = records();
    let all = pictures(&sweep, &records).unwrap();
    let svg = picture(&all, "map-I-barrier");
    for label in
        ["contact, barrier &lt; 0 too (2)", "contact missed: barrier ≥ 0 (1)", "false alarm: barrier &lt; 0, clear (1)", "clear (5)"]
    {
        text_x(svg, label);
    }
    // The miss (top right) in its own colour, and nothing else.
    let sq = squares(svg);
    let purple: Vec<usize> = (0..9).filter(|&k| sq[k].contains(&format!("fill=\"{PURPLE}\""))).collect();
    let miss: Vec<usize> = (0..9).filter(|&k| xy(&records[k]).0 > 0.95 && xy(&records[k]).1 > 0.8).collect();
    assert_eq!(purple, miss);
}

#[test]
fn the_least_clearance_map_has_a_scale_and_its_zero_contour() {
    let (sweep, records) = records();
    let all = pictures(&sweep, &records).unwrap();
    let svg = picture(&all, "map-I-clearance");
    text_x(svg, "least clearance (mm)");
    text_x(svg, "zero clearance (between cases)");
    // Below 0 red, above blue, case by case.
    for (r, sq) in records.iter().zip(squares(svg)) {
        let c = r.stages[0].models[0].least_clearance[0].1.unwrap();
        let (red, _, blue) = fill(sq);
        assert!(if c < 0.0 { red > blue } else { blue > red }, "case {}: clearance {c} drawn {:?}", r.id, fill(sq));
    }
    // The contour: black lines 2 px wide, one in the legend, one per grid cell it crosses
    // (two), halfway between the middle column (+0.05 m) and the right one (−0.05 m).
    let legend = text_x(svg, "zero clearance (between cases)");
    let contour: Vec<Vec<(f64, f64)>> = elements(svg, "polyline")
        .into_iter()
        .filter(|l| l.contains("stroke=\"#000000\" stroke-width=\"2\""))
        .map(points)
        .filter(|p| p.iter().all(|q| q.0 < legend - 40.0))
        .collect();
    assert_eq!(contour.len(), 2, "{contour:?}");
    let column = |x: f64| {
        let k = records.iter().position(|r| (xy(r).0 - x).abs() < 1e-9).unwrap();
        let sq = squares(svg)[k];
        attr(sq, "x") + attr(sq, "width") / 2.0
    };
    let half = (column(0.9) + column(1.0)) / 2.0;
    for q in contour.iter().flatten() {
        assert!((q.0 - half).abs() <= 1.5, "a contour point at x = {} px, not at {half} px", q.0);
    }
    // Without a full grid there is no contour.
    let partial = pictures(&sweep, &records[..8]).unwrap();
    assert!(!picture(&partial, "map-I-clearance").contains("zero clearance"));
}
