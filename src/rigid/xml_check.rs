//! Where a URDF's XML is not well formed.
//!
//! `urdf-rs` reads through `xml-rs`, whose message for XML that is not well formed ("Elements not
//! properly nested", "Unexpected end of stream") does not always say where. [`locate_xml_error`]
//! walks the text once with a stack of open elements and names the first line at which it
//! breaks the rules of XML 1.0 (W3C 2008, sections 2.2 "Characters", 3 "Logical structures"):
//! an end tag that closes another element than the one open, an element never closed, a tag
//! or attribute value not terminated, an attribute without a quoted value or given twice, a
//! `<` or a character XML forbids, an `&` that starts no reference, text outside the root.

/// The first place where `text` is not well-formed XML, as "line N: what"; `None` when the walk
/// finds nothing wrong (the parser's own message then stands alone).
pub fn locate_xml_error(text: &str) -> Option<String> {
    Walker::new(text).run().err()
}

/// The first place where well-formed `text` breaks the structure `urdf-rs` reads (Open
/// Robotics, URDF XML specification, wiki.ros.org/urdf/XML): an element given twice where one
/// is allowed, a required element or attribute missing, a joint type or geometry that is not
/// one of URDF's; as "line N: what". `None` when nothing is found or the XML is not well formed.
pub fn locate_urdf_structure_error(text: &str) -> Option<String> {
    let mut w = Walker::new(text);
    w.walk().ok()?;
    super::urdf_structure::check(&w.elements_view())
}

/// An element of the walked text.
struct Element<'a> {
    name: &'a str,
    line: usize,
    parent: Option<usize>,
    attributes: Vec<(&'a str, &'a str)>,
}

/// A cursor over the text that knows its line.
struct Walker<'a> {
    text: &'a str,
    pos: usize,
    /// Open elements: name and the line of their start tag.
    open: Vec<(&'a str, usize)>,
    /// Indices into `elements` of the open elements.
    open_ids: Vec<usize>,
    /// Every element met, in document order.
    elements: Vec<Element<'a>>,
    /// Whether the root element has been closed.
    root_done: bool,
    /// The last byte whose line was asked and that line: the walk asks in increasing order,
    /// so each newline is counted once.
    line_mark: std::cell::Cell<(usize, usize)>,
}

/// Characters XML 1.0 allows (section 2.2): tab, newline, carriage return, and from U+0020 on,
/// except the surrogates (never in a Rust `str`) and U+FFFE, U+FFFF.
fn allowed(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{FFFE}' && c != '\u{FFFF}')
}

fn name_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | ':')
}

impl<'a> Walker<'a> {
    fn new(text: &'a str) -> Self {
        Walker {
            text,
            pos: 0,
            open: Vec::new(),
            open_ids: Vec::new(),
            elements: Vec::new(),
            root_done: false,
            line_mark: std::cell::Cell::new((0, 1)),
        }
    }

    /// 1-based line of byte `at`.
    fn line(&self, at: usize) -> usize {
        let newlines = |a: usize, b: usize| self.text[a..b].bytes().filter(|&c| c == b'\n').count();
        let (mark, line) = self.line_mark.get();
        let line = match at >= mark {
            true => line + newlines(mark, at),
            false => 1 + newlines(0, at),
        };
        self.line_mark.set((at, line));
        line
    }

    fn fail<T>(&self, at: usize, what: String) -> Result<T, String> {
        Err(format!("line {}: {what}", self.line(at)))
    }

    fn rest(&self) -> &'a str {
        &self.text[self.pos..]
    }

    fn run(mut self) -> Result<(), String> {
        self.walk()
    }

    /// The elements met as plain data: name, line, parent and attributes.
    fn elements_view(&self) -> Vec<super::urdf_structure::Node<'a>> {
        self.elements
            .iter()
            .map(|e| super::urdf_structure::Node {
                name: e.name,
                line: e.line,
                parent: e.parent,
                attributes: e.attributes.clone(),
            })
            .collect()
    }

    fn walk(&mut self) -> Result<(), String> {
        while self.pos < self.text.len() {
            match self.rest().find('<') {
                Some(k) => {
                    self.text_run(self.pos, self.pos + k)?;
                    self.pos += k;
                    self.markup()?;
                }
                None => {
                    self.text_run(self.pos, self.text.len())?;
                    self.pos = self.text.len();
                }
            }
        }
        if let Some(&(name, line)) = self.open.last() {
            return Err(format!(
                "line {line}: <{name}> is never closed (the file ends first)"
            ));
        }
        if !self.root_done {
            return Err("line 1: no root element".into());
        }
        Ok(())
    }

    /// Character data between markup: allowed characters, references, nothing but white space
    /// outside the root element.
    fn text_run(&self, from: usize, to: usize) -> Result<(), String> {
        let s = &self.text[from..to];
        for (k, c) in s.char_indices() {
            if !allowed(c) {
                return self.fail(
                    from + k,
                    format!("character U+{:04X} is not allowed in XML", c as u32),
                );
            }
            if self.open.is_empty() && !c.is_whitespace() {
                let place = if self.root_done { "after" } else { "before" };
                return self.fail(from + k, format!("text {place} the root element"));
            }
            if c == '&' {
                self.reference(from + k)?;
            }
        }
        Ok(())
    }

    /// `&name;`, `&#123;` or `&#x1F;` at byte `at`.
    fn reference(&self, at: usize) -> Result<(), String> {
        let s = &self.text[at + 1..];
        let body = s.find(';').map(|e| &s[..e]);
        let ok = body.is_some_and(|b| {
            if let Some(hex) = b.strip_prefix("#x") {
                !hex.is_empty() && hex.chars().all(|c| c.is_ascii_hexdigit())
            } else if let Some(dec) = b.strip_prefix('#') {
                !dec.is_empty() && dec.chars().all(|c| c.is_ascii_digit())
            } else {
                matches!(b, "lt" | "gt" | "amp" | "apos" | "quot")
            }
        });
        match ok {
            true => Ok(()),
            false => self.fail(at, "`&` starts no character or entity reference".into()),
        }
    }

    /// Markup at `self.pos` (a `<`): comment, processing instruction, CDATA, declaration, end
    /// tag or start tag.
    fn markup(&mut self) -> Result<(), String> {
        let at = self.pos;
        let rest = self.rest();
        let skip = |open: &str, close: &str, what: &str| match rest[open.len()..].find(close) {
            Some(e) => Ok(open.len() + e + close.len()),
            None => self.fail(at, format!("{what} is never closed with `{close}`")),
        };
        let len = if rest.starts_with("<!--") {
            skip("<!--", "-->", "comment")?
        } else if rest.starts_with("<?") {
            skip("<?", "?>", "processing instruction")?
        } else if rest.starts_with("<![CDATA[") {
            if self.open.is_empty() {
                return self.fail(at, "CDATA outside the root element".into());
            }
            skip("<![CDATA[", "]]>", "CDATA section")?
        } else if rest.starts_with("<!") {
            skip("<!", ">", "declaration")?
        } else if rest.starts_with("</") {
            return self.end_tag();
        } else {
            return self.start_tag();
        };
        if let Some((k, c)) = self.text[at..at + len]
            .char_indices()
            .find(|&(_, c)| !allowed(c))
        {
            return self.fail(
                at + k,
                format!("character U+{:04X} is not allowed in XML", c as u32),
            );
        }
        self.pos += len;
        Ok(())
    }

    /// A name at the cursor (empty when none starts there: a name does not start with a digit,
    /// `-` or `.`); the cursor moves past it.
    fn name(&mut self) -> &'a str {
        let rest = self.rest();
        if rest.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.') {
            return "";
        }
        let n = rest.find(|c: char| !name_char(c)).unwrap_or(rest.len());
        self.pos += n;
        &rest[..n]
    }

    fn skip_space(&mut self) {
        let rest = self.rest();
        self.pos += rest.len() - rest.trim_start().len();
    }

    fn end_tag(&mut self) -> Result<(), String> {
        let at = self.pos;
        self.pos += 2;
        let name = self.name();
        self.skip_space();
        if !self.rest().starts_with('>') {
            return self.fail(at, format!("end tag </{name}> is not closed with `>`"));
        }
        self.pos += 1;
        self.open_ids.pop();
        match self.open.pop() {
            Some((open, _)) if open == name => {
                self.root_done = self.open.is_empty();
                Ok(())
            }
            Some((open, line)) => self.fail(
                at,
                format!("</{name}> closes <{open}>, opened at line {line}"),
            ),
            None => self.fail(at, format!("</{name}> closes no open element")),
        }
    }

    fn start_tag(&mut self) -> Result<(), String> {
        let at = self.pos;
        self.pos += 1;
        let name = self.name();
        if name.is_empty() {
            return self.fail(at, "`<` starts no tag (write `&lt;` in text)".into());
        }
        if self.root_done {
            return self.fail(at, format!("<{name}> after the root element"));
        }
        let mut seen: Vec<(&str, &str)> = Vec::new();
        loop {
            let before = self.pos;
            self.skip_space();
            let rest = self.rest();
            let empty = rest.starts_with("/>");
            if empty || rest.starts_with('>') {
                self.pos += if empty { 2 } else { 1 };
                let line = self.line(at);
                self.elements.push(Element {
                    name,
                    line,
                    parent: self.open_ids.last().copied(),
                    attributes: seen,
                });
                if empty {
                    self.root_done = self.open.is_empty();
                } else {
                    self.open.push((name, line));
                    self.open_ids.push(self.elements.len() - 1);
                }
                return Ok(());
            }
            if rest.is_empty() || rest.starts_with('<') {
                return self.fail(at, format!("tag <{name}> is not closed with `>`"));
            }
            if self.pos == before {
                let c = rest.chars().next().unwrap_or(' ');
                return self.fail(
                    self.pos,
                    format!("<{name}>: `{c}` where an attribute or `>` was expected"),
                );
            }
            self.attribute(name, &mut seen)?;
        }
    }

    /// `key="value"` (or single quotes) inside the start tag of `element`.
    fn attribute(
        &mut self,
        element: &str,
        seen: &mut Vec<(&'a str, &'a str)>,
    ) -> Result<(), String> {
        let at = self.pos;
        let key = self.name();
        if key.is_empty() {
            let c = self.rest().chars().next().unwrap_or(' ');
            return self.fail(
                at,
                format!("<{element}>: `{c}` where an attribute name was expected"),
            );
        }
        if seen.iter().any(|(k, _)| *k == key) {
            return self.fail(at, format!("<{element}>: attribute `{key}` given twice"));
        }
        self.skip_space();
        if !self.rest().starts_with('=') {
            return self.fail(at, format!("<{element}>: attribute `{key}` has no value"));
        }
        self.pos += 1;
        self.skip_space();
        let quote = match self.rest().chars().next() {
            Some(q @ ('"' | '\'')) => q,
            _ => {
                return self.fail(
                    at,
                    format!("<{element}>: the value of `{key}` is not in quotes"),
                )
            }
        };
        self.pos += 1;
        let start = self.pos;
        let Some(len) = self.rest().find(quote) else {
            return self.fail(
                at,
                format!("<{element}>: the value of `{key}` is never closed with {quote}"),
            );
        };
        let value = &self.text[start..start + len];
        for (k, c) in value.char_indices() {
            if !allowed(c) {
                return self.fail(
                    start + k,
                    format!(
                        "<{element}>: character U+{:04X} in the value of `{key}` is not allowed in XML",
                        c as u32
                    ),
                );
            }
            if c == '<' {
                return self.fail(
                    start + k,
                    format!("<{element}>: `<` in the value of `{key}` (write `&lt;`)"),
                );
            }
            if c == '&' {
                self.reference(start + k)?;
            }
        }
        self.pos = start + len + 1;
        seen.push((key, value));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::locate_xml_error as at;

    #[test]
    /// The shipped satellites pass both walks (well-formedness and URDF structure).
    fn well_formed_urdf_passes() {
        let ok = "<?xml version=\"1.0\"?>\n<!-- c -->\n<robot name='r'>\n  <link name=\"a\"/>\n  \
                  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/></joint>\n</robot>\n";
        assert_eq!(at(ok), None);
        for p in [
            "satellites/generic_satellite.urdf",
            "satellites/microsat.urdf",
        ] {
            let text = std::fs::read_to_string(p).unwrap();
            assert_eq!(at(&text), None, "{p}");
            assert_eq!(super::locate_urdf_structure_error(&text), None, "{p}");
        }
    }

    #[test]
    fn each_break_is_named_with_its_line() {
        let cases = [
            (
                "<robot>\n<link>\n</joint>\n</robot>",
                "line 3: </joint> closes <link>, opened at line 2",
            ),
            (
                "<robot>\n<link name=\"a\">\n",
                "line 2: <link> is never closed",
            ),
            (
                "<robot>\n<link name=\"a/>\n</robot>",
                "line 2: <link>: the value of `name` is",
            ),
            (
                "<robot>\n<link name=a/>\n</robot>",
                "line 2: <link>: the value of `name` is not in quotes",
            ),
            (
                "<robot>\n<link name=\"a\" name=\"b\"/>\n</robot>",
                "given twice",
            ),
            (
                "<robot>\n<link name=\"a\u{0}\"/>\n</robot>",
                "line 2: <link>: character U+0000",
            ),
            (
                "<robot>\n<link\n</robot>",
                "line 2: tag <link> is not closed",
            ),
            (
                "<robot/>\n</robot>",
                "line 2: </robot> closes no open element",
            ),
            (
                "<robot/>\n<robot/>",
                "line 2: <robot> after the root element",
            ),
            ("<robot>\n a & b\n</robot>", "line 2: `&` starts no"),
            (
                "<robot>\n<link name=\"a\" 7/>\n</robot>",
                "line 2: <link>: `7` where an attribute",
            ),
        ];
        for (text, want) in cases {
            let got = at(text).unwrap_or_default();
            assert!(
                got.starts_with(want) || got.contains(want),
                "{text:?}: {got}"
            );
        }
    }
}
