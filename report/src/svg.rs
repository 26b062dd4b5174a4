//! A small SVG writer: elements with attributes, children and SMIL `<animate>` loops, into
//! one string. Attribute values are written as given (numbers formatted by the caller);
//! text content is escaped.

use std::fmt::Display;

use plotters::style::RGBColor;
use space_robot::math::Vec2;

/// `rgb(r,g,b)` of a palette colour.
pub fn rgb(c: RGBColor) -> String {
    format!("rgb({},{},{})", c.0, c.1, c.2)
}

/// Points as `x,y x,y …`, 0.1 mm.
pub fn points(p: &[Vec2]) -> String {
    p.iter().map(|v| format!("{:.4},{:.4}", v.x, v.y)).collect::<Vec<_>>().join(" ")
}

/// Values of one animated attribute, frame by frame, `;`-separated.
pub fn values<T>(frames: impl IntoIterator<Item = T>, f: impl Fn(T) -> String) -> String {
    frames.into_iter().map(f).collect::<Vec<_>>().join(";")
}

/// An SVG document being written.
pub struct Svg {
    out: String,
    /// Length of one animation loop, s.
    dur: f64,
}

/// One element's attributes, in order.
pub type Attrs<'a> = &'a [(&'a str, &'a dyn Display)];

impl Svg {
    /// A document whose animations loop every `dur` s.
    pub fn new(dur: f64) -> Self {
        Self { out: String::new(), dur }
    }

    fn tag(&mut self, name: &str, attrs: Attrs) {
        self.out.push('<');
        self.out.push_str(name);
        for (k, v) in attrs {
            self.out.push_str(&format!(r#" {k}="{v}""#));
        }
    }

    /// `<name attrs>`, children to follow, then [`Svg::close`].
    pub fn open(&mut self, name: &str, attrs: Attrs) -> &mut Self {
        self.tag(name, attrs);
        self.out.push('>');
        self
    }

    /// `</name>`.
    pub fn close(&mut self, name: &str) -> &mut Self {
        self.out.push_str(&format!("</{name}>"));
        self
    }

    /// `<name attrs/>`.
    pub fn leaf(&mut self, name: &str, attrs: Attrs) -> &mut Self {
        self.tag(name, attrs);
        self.out.push_str("/>");
        self
    }

    /// `<name attrs>text</name>`, the text escaped.
    pub fn text(&mut self, name: &str, attrs: Attrs, text: &str) -> &mut Self {
        self.open(name, attrs);
        self.out.push_str(&xml_escape(text));
        self.close(name)
    }

    /// `<name attrs>` with one looping animation per `(attribute, values)`, then `</name>`.
    pub fn animated(&mut self, name: &str, attrs: Attrs, animations: &[(&str, String)]) -> &mut Self {
        self.open(name, attrs);
        for (attr, values) in animations {
            self.animate(attr, values);
        }
        self.close(name)
    }

    /// A looping `<animate>` of `attr` through `values`.
    pub fn animate(&mut self, attr: &str, values: &str) -> &mut Self {
        let dur = format!("{:.3}s", self.dur);
        self.leaf("animate", &[("attributeName", &attr), ("dur", &dur), ("repeatCount", &"indefinite"), ("values", &values)])
    }

    /// The document.
    pub fn finish(self) -> String {
        self.out
    }
}

/// Escapes text for XML/HTML, in text and in quoted attributes.
///
/// ```
/// assert_eq!(report::svg::xml_escape("<a b='c'>&\""), "&lt;a b=&apos;c&apos;&gt;&amp;&quot;");
/// ```
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}
