//! Hostile scenarios: an arm of many links exports and parses back in bounded time and
//! linear size, and names that need XML escaping reach both files intact.

use std::time::Instant;

use space_robot::Scenario;
use space_robot::scenario::{Limits, MotionParams};

use crate::common::parse;

#[test]
fn an_arm_of_1200_links_exports_and_parses_back_in_bounded_time_and_linear_size() {
    let links = 1200;
    let limits = Limits { max_links: links, ..Limits::default() };
    let s = Scenario::paper_links_with(links, &limits).unwrap();
    let start = Instant::now();
    let (mjcf, urdf) = (export::mjcf(&s).unwrap(), export::urdf(&s).unwrap());
    let mjcf_bodies =
        parse(&mjcf).descendants().iter().filter(|e| e.tag == "body" && e.get("name").is_some_and(|n| n.starts_with("link"))).count();
    let robot = urdf_rs::read_from_string(&urdf).unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    assert_eq!(mjcf_bodies, links);
    assert_eq!(robot.joints.iter().filter(|j| j.name.starts_with("joint")).count(), links);
    // Measured about 0.3 s (the URDF parser most of it); 30 s is a bound a 2-core CI
    // machine under load meets a hundred times over; a hang or a blow-up does not.
    assert!(elapsed < 30.0, "{links} links took {elapsed:.1} s");
    // The nested MJCF bodies are indented to a bounded depth, so each link costs the same
    // bytes (about 500 in MJCF, 950 in URDF); a fully indented chain would add 2 bytes per
    // line and level, some 7 kB per link at this depth.
    for (format, text) in [("MJCF", &mjcf), ("URDF", &urdf)] {
        let per_link = text.len() / links;
        assert!(per_link < 1500, "{format}: {per_link} bytes per link");
    }
}

#[test]
fn names_that_need_xml_escaping_reach_both_files_intact() {
    let mut s = Scenario::from_toml_str(space_robot::scenario::PAPER_MOVING_TOML).unwrap();
    s.name = r#"paper <&> "quoted" 'single' -- é"#.into();
    let hostile = r#"debris</body><body name="x">&amp;--"#;
    let moving = s.obstacles.iter().position(|o| o.motion.is_some()).unwrap();
    s.obstacles[moving].name = hostile.into();
    s.obstacles[moving].motion = Some(MotionParams::Linear { velocity: [-0.01, -0.02] });
    let body = format!("obstacle/{hostile}");

    let mjcf = export::mjcf(&s).unwrap();
    let doc = parse(&mjcf); // also refuses a comment holding `--`
    assert_eq!(doc.attr("model"), s.name);
    let names: Vec<&str> = doc.one("worldbody").all("body").map(|b| b.attr("name")).collect();
    assert!(names.contains(&body.as_str()), "{names:?}");
    assert_eq!(doc.one("worldbody").all("body").count(), 1 + s.obstacles.len(), "no body injected by a name");
    assert!(!mjcf.contains(hostile) && !mjcf.contains(&s.name), "names are escaped, never raw");

    let urdf = export::urdf(&s).unwrap();
    parse(&urdf);
    let robot = urdf_rs::read_from_string(&urdf).unwrap();
    assert_eq!(robot.name, s.name);
    assert!(robot.links.iter().any(|l| l.name == body), "the obstacle link keeps its name");
    assert!(!urdf.contains(hostile), "names are escaped, never raw");
}
