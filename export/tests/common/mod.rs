//! What the read-back tests share: an XML element tree read by quick-xml's reader (not the
//! export's writer), the scenarios exported, and the scenario's own numbers to compare with.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use space_robot::Scenario;

/// One element of a parsed document: its tag, unescaped attributes, children, comments.
#[derive(Debug, Clone, Default)]
pub struct Element {
    pub tag: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// The comments directly inside this element, in order, each with the index of the
    /// child it precedes.
    pub comments: Vec<(usize, String)>,
}

impl Element {
    /// The attribute `key`, if present.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The attribute `key`, which must be present.
    pub fn attr(&self, key: &str) -> &str {
        self.get(key).unwrap_or_else(|| panic!("<{}> has no {key}", self.tag))
    }

    /// The attribute `key` as numbers.
    pub fn numbers(&self, key: &str) -> Vec<f64> {
        self.attr(key).split_whitespace().map(|t| t.parse().unwrap_or_else(|_| panic!("{key}: {t:?} is not a number"))).collect()
    }

    /// The children with tag `tag`.
    pub fn all<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }

    /// The one child with tag `tag`.
    pub fn one<'a>(&'a self, tag: &'a str) -> &'a Element {
        let mut found = self.all(tag);
        let first = found.next().unwrap_or_else(|| panic!("<{}> has no <{tag}>", self.tag));
        assert!(found.next().is_none(), "<{}> has more than one <{tag}>", self.tag);
        first
    }

    /// Every element below this one, depth first, without recursion (the MJCF chain nests
    /// one body per link).
    pub fn descendants(&self) -> Vec<&Element> {
        let (mut out, mut stack) = (Vec::new(), vec![self]);
        while let Some(e) = stack.pop() {
            out.push(e);
            stack.extend(e.children.iter().rev());
        }
        out
    }
}

fn element(e: &BytesStart<'_>) -> Element {
    let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
    let attributes = e
        .attributes()
        .map(|a| {
            let a = a.expect("a well-formed attribute");
            (String::from_utf8(a.key.as_ref().to_vec()).unwrap(), a.unescape_value().expect("a well-escaped value").into_owned())
        })
        .collect();
    Element { tag, attributes, ..Element::default() }
}

/// The root element of `xml`, read with a stack (no recursion); panics on malformed XML.
pub fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let mut stack = vec![Element::default()];
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => stack.push(element(&e)),
            Event::Empty(e) => stack.last_mut().unwrap().children.push(element(&e)),
            Event::End(_) => {
                let done = stack.pop().unwrap();
                stack.last_mut().unwrap().children.push(done);
            }
            Event::Comment(c) => {
                let parent = stack.last_mut().unwrap();
                let text = c.decode().unwrap().into_owned();
                assert!(!text.contains("--"), "a comment holds `--`: {text}");
                parent.comments.push((parent.children.len(), text));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut top = stack.pop().unwrap();
    assert_eq!(top.children.len(), 1, "one root element");
    top.children.pop().unwrap()
}

/// The scenarios exported: the paper's 6 links, its 24-link cut, and one whose every link
/// differs (lengths, masses, inertias), with damping, a turned and moved base and another
/// joint-1 offset: what is read back must be each scenario's own numbers.
pub fn scenarios() -> Vec<Scenario> {
    let mut distinct = Scenario::paper();
    distinct.name = "distinct".into();
    distinct.links.length = vec![0.4, 0.55, 0.6, 0.3, 0.7, 0.45];
    distinct.links.mass = vec![1.0, 1.5, 2.0, 0.5, 3.0, 0.75];
    distinct.links.inertia = vec![0.1, 0.25, 0.5, 0.05, 0.9, 0.2];
    distinct.links.initial_angles = vec![5.0, -20.0, 45.0, 10.0, -60.0, 90.0];
    distinct.links.joint_damping = 0.7;
    distinct.base.position = [0.3, -0.2];
    distinct.base.angle = 12.0;
    distinct.base.joint1_offset = 0.45;
    vec![Scenario::paper(), Scenario::paper_links(24).unwrap(), distinct]
}
