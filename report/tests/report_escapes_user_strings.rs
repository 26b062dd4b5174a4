//! Scenario, stage and obstacle names are the user's text: the report and every SVG must
//! show them escaped, never as markup (a name could otherwise put a working `<script>` in
//! the page), and the page must stay well formed and self-contained.

use judge::{CompareOptions, compare_stage};
use report::write_outputs;
use space_robot::Scenario;

const EVIL: &str = "<script>alert(1)</script> \"q\" & 'a'";

fn hostile() -> Scenario {
    let mut s = Scenario::paper();
    s.name = format!("scenario {EVIL}");
    s.duration = 2.0;
    s.stages.retain(|st| st.name == "I");
    s.stages[0].name = format!("I {EVIL}");
    for (i, o) in s.obstacles.iter_mut().enumerate() {
        o.name = format!("{EVIL} {i}");
    }
    s
}

/// Every `&` starts an entity or a character reference.
fn entities_ok(text: &str) -> Result<(), String> {
    for (i, _) in text.match_indices('&') {
        let rest = &text[i + 1..];
        let end = rest
            .find(';')
            .filter(|&e| e > 0 && e < 10)
            .ok_or_else(|| format!("bare & at {i}: {:?}", &text[i..(i + 20).min(text.len())]))?;
        let name = &rest[..end];
        let ok = name.chars().all(|c| c.is_ascii_alphanumeric())
            || (name.starts_with('#') && name[1..].trim_start_matches('x').chars().all(|c| c.is_ascii_hexdigit()));
        if !ok {
            return Err(format!("bad entity &{name};"));
        }
    }
    Ok(())
}

/// Every tag is closed in order (void `meta` aside; `<x/>` closes itself): text holding a
/// raw `<` or an unbalanced tag fails.
fn tags_balanced(text: &str) -> Result<(), String> {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').ok_or("unclosed <")? + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('!') || tag.starts_with('?') || tag.ends_with('/') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack.pop().ok_or_else(|| format!("</{name}> closes nothing"))?;
            if top != name.trim() {
                return Err(format!("</{name}> closes <{top}>"));
            }
        } else {
            let name: String = tag.chars().take_while(|c| !c.is_whitespace()).collect();
            if !name.chars().all(|c| c.is_ascii_alphanumeric()) || name.is_empty() {
                return Err(format!("not a tag: <{tag}>"));
            }
            if name != "meta" {
                stack.push(name);
            }
        }
    }
    if stack.is_empty() { Ok(()) } else { Err(format!("unclosed: {stack:?}")) }
}

#[test]
fn hostile_names_are_escaped_in_the_page_and_every_svg() {
    let s = hostile();
    let stage = s.stages[0].name.clone();
    let r = compare_stage(&s, &stage, &CompareOptions::default(), &|_, _| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("compare-report-escape-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let files = write_outputs(&dir, &s, std::slice::from_ref(&r)).unwrap();

    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(!html.to_lowercase().contains("<script"), "raw <script in report.html");
    entities_ok(&html).unwrap();
    tags_balanced(&html).unwrap();
    // The names are there, escaped: in the title, the headings and the obstacle rows.
    let escaped = "&lt;script&gt;alert(1)&lt;&#x2f;script&gt; &quot;q&quot; &amp; &#x27;a&#x27;";
    assert!(html.contains(&format!("<title>xcheck compare: scenario {escaped}</title>")));
    assert!(html.contains(&format!("<h2 id=\"stage-1\">Stage I {escaped}</h2>")));
    for i in 0..s.obstacles.len() {
        assert!(html.contains(&format!("<th>{escaped} {i}: pseudo &lt; 0 (joints)</th>")), "obstacle {i} row");
    }

    // Self-contained: nothing is fetched (links only to anchors in the page).
    for needle in ["src=", "<link", "@import", "url(", "<iframe", "<object"] {
        assert!(!html.contains(needle), "report.html contains {needle}");
    }
    assert!(html.match_indices("href=\"").all(|(i, _)| html[i + 6..].starts_with('#')), "a link leaves the page");

    let svgs: Vec<_> = files.iter().filter(|f| f.extension().is_some_and(|e| e == "svg")).collect();
    assert_eq!(svgs.len(), 5, "four plots and the animation: {svgs:?}");
    for f in svgs {
        let svg = std::fs::read_to_string(f).unwrap();
        assert!(!svg.to_lowercase().contains("<script"), "raw <script in {}", f.display());
        entities_ok(&svg).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        tags_balanced(&svg).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    // The stage name is in every plot's caption and the animation's title, as XML text.
    for name in ["tip_path", "distances", "joints", "drift", "animation"] {
        let svg = std::fs::read_to_string(dir.join(s.stages[0].folder_name()).join(format!("{name}.svg"))).unwrap();
        assert!(svg.contains("&lt;script&gt;"), "{name}.svg lacks the escaped stage name");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
