//! A small XML document writer over quick-xml: elements with attributes, comments, text.
//! quick-xml escapes every attribute value and text (`&`, `<`, `>`, `'`, `"`), so a
//! scenario's names reach the file intact whatever characters they hold.
//!
//! Lines are indented by depth up to [`MAX_INDENT`] levels only: the chain of n links nests
//! n bodies in MJCF, and a fully indented file would grow as n².

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use crate::export_error::ExportError;

/// Deepest indentation written, in levels of two spaces.
pub(crate) const MAX_INDENT: usize = 16;

/// An XML document being written into memory.
pub(crate) struct XmlDocument {
    writer: Writer<Vec<u8>>,
    depth: usize,
    format: &'static str,
}

impl XmlDocument {
    /// A document with its XML declaration; `format` names it in errors (`MJCF`, `URDF`).
    pub(crate) fn new(format: &'static str) -> Result<Self, ExportError> {
        let mut doc = Self { writer: Writer::new(Vec::new()), depth: 0, format };
        doc.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        Ok(doc)
    }

    /// Opens `<tag a="v" …>`; a matching [`Self::close`] must follow.
    pub(crate) fn open(&mut self, tag: &str, attributes: &[(&str, &str)]) -> Result<(), ExportError> {
        self.newline()?;
        self.event(Event::Start(element(tag, attributes)))?;
        self.depth += 1;
        Ok(())
    }

    /// Closes the innermost element, `</tag>`.
    pub(crate) fn close(&mut self, tag: &str) -> Result<(), ExportError> {
        self.depth -= 1;
        self.newline()?;
        self.event(Event::End(BytesEnd::new(tag)))
    }

    /// An empty element `<tag a="v" …/>`.
    pub(crate) fn leaf(&mut self, tag: &str, attributes: &[(&str, &str)]) -> Result<(), ExportError> {
        self.newline()?;
        self.event(Event::Empty(element(tag, attributes)))
    }

    /// `<tag>text</tag>`, the text escaped.
    pub(crate) fn text_leaf(&mut self, tag: &str, text: &str) -> Result<(), ExportError> {
        self.newline()?;
        self.event(Event::Start(BytesStart::new(tag)))?;
        self.event(Event::Text(BytesText::new(text)))?;
        self.event(Event::End(BytesEnd::new(tag)))
    }

    /// `<!-- text -->`. A comment cannot escape anything, so `--` (which would end it) is
    /// written `- -`; the export's comments are its own words and numbers, never names.
    pub(crate) fn comment(&mut self, text: &str) -> Result<(), ExportError> {
        let mut safe = text.to_string();
        while safe.contains("--") {
            safe = safe.replace("--", "- -");
        }
        self.newline()?;
        self.event(Event::Comment(BytesText::from_escaped(format!(" {safe} "))))
    }

    /// The finished document.
    pub(crate) fn finish(mut self) -> Result<String, ExportError> {
        self.event(Event::Text(BytesText::from_escaped("\n")))?;
        let bytes = self.writer.into_inner();
        // Every piece written was a &str or escaped from one.
        Ok(String::from_utf8(bytes).expect("the XML writer writes UTF-8"))
    }

    fn newline(&mut self) -> Result<(), ExportError> {
        let indent = "  ".repeat(self.depth.min(MAX_INDENT));
        self.event(Event::Text(BytesText::from_escaped(format!("\n{indent}"))))
    }

    fn event(&mut self, event: Event<'_>) -> Result<(), ExportError> {
        let format = self.format;
        self.writer.write_event(event).map_err(|source| ExportError::Xml { format, source })
    }
}

/// A start or empty tag with its attributes, each value escaped by quick-xml.
fn element<'a>(tag: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(tag);
    for &(key, value) in attributes {
        e.push_attribute((key, value));
    }
    e
}
