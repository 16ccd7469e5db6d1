//! A small element tree with line numbers, read with quick-xml: well-formedness with positions,
//! and the locations that urdf-rs's messages lack.

/// Deepest element nesting accepted (URDF needs five levels; the limit keeps hostile input from
/// exhausting the stack of recursive readers).
const MAX_DEPTH: usize = 64;

/// An XML element: name, attributes in document order, child elements, and the line it starts on.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) attrs: Vec<(String, String)>,
    pub(crate) children: Vec<Element>,
    pub(crate) line: usize,
}

impl Element {
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    pub(crate) fn children_named<'a>(
        &'a self,
        name: &'a str,
    ) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub(crate) fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Sets attribute `name` to `value` (added at the end when absent).
    pub(crate) fn set_attr(&mut self, name: &str, value: &str) {
        match self.attrs.iter_mut().find(|(k, _)| k == name) {
            Some((_, v)) => value.clone_into(v),
            None => self.attrs.push((name.to_owned(), value.to_owned())),
        }
    }

    /// Appends this element as XML to `out`: attributes escaped, children nested, no text
    /// content (URDF has none that matters). Recursion is bounded by the reader's nesting limit.
    pub(crate) fn write_xml(&self, out: &mut String) {
        out.push('<');
        out.push_str(&self.name);
        for (k, v) in &self.attrs {
            out.push(' ');
            out.push_str(k);
            out.push_str("=\"");
            for c in v.chars() {
                match c {
                    '&' => out.push_str("&amp;"),
                    '<' => out.push_str("&lt;"),
                    '>' => out.push_str("&gt;"),
                    '"' => out.push_str("&quot;"),
                    '\n' => out.push_str("&#10;"),
                    '\t' => out.push_str("&#9;"),
                    '\r' => out.push_str("&#13;"),
                    c => out.push(c),
                }
            }
            out.push('"');
        }
        if self.children.is_empty() {
            out.push_str("/>");
            return;
        }
        out.push('>');
        for c in &self.children {
            c.write_xml(out);
        }
        out.push_str("</");
        out.push_str(&self.name);
        out.push('>');
    }

    /// Appends this element as XML to `out` with only its children named in `names` (and all of
    /// theirs).
    pub(crate) fn write_xml_of(&self, out: &mut String, names: &[&str]) {
        let shallow = Element {
            name: self.name.clone(),
            attrs: self.attrs.clone(),
            children: Vec::new(),
            line: self.line,
        };
        let mut open = String::new();
        shallow.write_xml(&mut open);
        // `<robot …/>` → `<robot …>`, then the children and the closing tag.
        out.push_str(open.trim_end_matches("/>"));
        out.push('>');
        for c in self.children.iter().filter(|c| names.contains(&c.name.as_str())) {
            c.write_xml(out);
        }
        out.push_str("</");
        out.push_str(&self.name);
        out.push('>');
    }

    /// `true` if this element or a descendant still needs xacro: an `xacro:` element or a
    /// `${…}` / `$(…)` substitution. (A bare `xmlns:xacro` declaration is left behind in files
    /// xacro has already expanded, and is fine.)
    pub(crate) fn uses_xacro(&self) -> bool {
        self.name.starts_with("xacro:")
            || self
                .attrs
                .iter()
                .any(|(k, v)| k.starts_with("xacro:") || v.contains("${") || v.contains("$("))
            || self.children.iter().any(Element::uses_xacro)
    }
}

/// A well-formedness error with its 1-based position.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct XmlError {
    pub(crate) line: usize,
    pub(crate) column: usize,
    pub(crate) message: String,
}

/// Byte offset → (line, column), both 1-based.
struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1));
        Lines { starts }
    }

    fn at(&self, offset: usize) -> (usize, usize) {
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line.saturating_sub(1)];
        (line.max(1), offset - start + 1)
    }
}

fn element(e: &quick_xml::events::BytesStart<'_>, line: usize) -> Result<Element, String> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes().with_checks(true) {
        let a = a.map_err(|err| format!("in <{name}>: {err}"))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value =
            a.unescape_value().map_err(|err| format!("in <{name}> attribute {key}: {err}"))?;
        attrs.push((key, value.into_owned()));
    }
    Ok(Element { name, attrs, children: Vec::new(), line })
}

/// Parses `text` into its root element.
pub(crate) fn parse(text: &str) -> Result<Element, XmlError> {
    use quick_xml::events::Event;
    let lines = Lines::new(text);
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let fail = |offset: usize, message: String| {
        let (line, column) = lines.at(offset);
        XmlError { line, column, message }
    };
    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let at = usize::try_from(reader.error_position()).unwrap_or(start);
            fail(at, e.to_string())
        })?;
        let line = lines.at(start.min(text.len())).0;
        let finished = match event {
            Event::Start(e) => {
                if stack.len() >= MAX_DEPTH {
                    return Err(fail(
                        start,
                        format!("elements are nested deeper than {MAX_DEPTH} levels"),
                    ));
                }
                stack.push(element(&e, line).map_err(|m| fail(start, m))?);
                None
            }
            Event::Empty(e) => Some(element(&e, line).map_err(|m| fail(start, m))?),
            Event::End(_) => stack.pop(),
            Event::Text(t) => {
                let content = String::from_utf8_lossy(t.as_ref()).into_owned();
                if stack.is_empty() && !content.trim().is_empty() {
                    return Err(fail(start, "text outside the root element".to_owned()));
                }
                None
            }
            Event::Eof => break,
            _ => None,
        };
        if let Some(done) = finished {
            match stack.last_mut() {
                Some(parent) => parent.children.push(done),
                None if root.is_none() => root = Some(done),
                None => {
                    return Err(fail(
                        start,
                        format!("a second root element <{}> after the first", done.name),
                    ));
                }
            }
        }
    }
    if let Some(open) = stack.last() {
        let (line, column) = (open.line, 1);
        return Err(XmlError {
            line,
            column,
            message: format!("element <{}> is never closed", open.name),
        });
    }
    root.ok_or_else(|| fail(0, "the document has no root element".to_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_know_their_lines() {
        let root = parse("<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\">\n    <parent link=\"a\"/>\n  </joint>\n</robot>\n").unwrap();
        assert_eq!(root.name, "robot");
        assert_eq!(root.attr("name"), Some("r"));
        assert_eq!(root.children[0].line, 2);
        assert_eq!(root.children[1].line, 3);
        assert_eq!(root.children[1].child("parent").map(|p| p.line), Some(4));
    }

    #[test]
    fn written_elements_read_back_the_same() {
        let text = "<robot name=\"a&amp;b\">\n  <link name='x\"y'><visual><geometry><box size=\"1 2 3\"/></geometry></visual></link>\n</robot>";
        let root = parse(text).unwrap();
        let mut out = String::new();
        root.write_xml(&mut out);
        assert_eq!(
            out,
            "<robot name=\"a&amp;b\"><link name=\"x&quot;y\"><visual><geometry><box size=\"1 2 3\"/></geometry></visual></link></robot>"
        );
        let again = parse(&out).unwrap();
        assert_eq!(again.attr("name"), Some("a&b"));
        assert_eq!(again.children[0].attr("name"), Some("x\"y"));
        let mut twice = String::new();
        again.write_xml(&mut twice);
        assert_eq!(twice, out);
    }

    #[test]
    fn malformed_documents_are_located() {
        let e = parse("<robot>\n  <link name=\"a\">\n</robot>").unwrap_err();
        assert_eq!(e.line, 3, "{e:?}");
        let e = parse("<robot>\n <link name=\"a\" name=\"b\"/>\n</robot>").unwrap_err();
        assert_eq!(e.line, 2, "{e:?}");
        assert!(parse("").is_err());
        assert!(parse("<a/><b/>").unwrap_err().message.contains("second root"));
        let e = parse("<robot>\n<link>").unwrap_err();
        assert!(e.message.contains("never closed"), "{e:?}");
        let deep = "<a>".repeat(100) + &"</a>".repeat(100);
        assert!(parse(&deep).unwrap_err().message.contains("nested deeper"));
    }
}
