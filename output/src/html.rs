//! A self-contained HTML page: headings, paragraphs, tables and inline SVG figures, no
//! script, no external resource (it opens offline, and in any browser).
//!
//! The markup is written well-formed (every element closed, attributes quoted, text
//! escaped), so an XML parser reads it too; the tests rely on that. Every figure is
//! `<figure class="plot" id="…" data-series="N">` around one `<svg>`, so a checker can count
//! plots and series in the DOM.

use std::fmt::Write as _;

/// Escape `&`, `<`, `>` and `"` for text and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// Characters allowed in an element id (others become `_`).
pub fn slug(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1500px;color:#222}\
h1{font-size:1.6em}h2{border-bottom:2px solid #ccc;margin-top:2em}h3{margin-top:1.5em}\
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}\
td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\
th{background:#eee}td.t,th.t{text-align:left}\
figure.plot{display:inline-block;margin:0.5em;vertical-align:top}\
figcaption{font-size:0.85em;color:#555;max-width:720px}nav{font-size:0.8em;line-height:1.6}\
.bad{background:#fdd}.ok{background:#dfd}nav a{margin-right:1em}";

/// An HTML document being built: body text and the number of figures so far.
#[derive(Clone, Debug, Default)]
pub struct Page {
    title: String,
    body: String,
    figures: usize,
}

impl Page {
    /// An empty page with `title`.
    pub fn new(title: &str) -> Self {
        Page {
            title: title.to_string(),
            ..Default::default()
        }
    }

    /// Number of figures added.
    pub fn figures(&self) -> usize {
        self.figures
    }

    /// A heading `<hN id=…>` (level 1–4).
    pub fn heading(&mut self, level: u8, id: &str, text: &str) {
        let l = level.clamp(1, 4);
        let _ = writeln!(
            self.body,
            "<h{l} id=\"{}\">{}</h{l}>",
            escape(&slug(id)),
            escape(text)
        );
    }

    /// A paragraph of plain text.
    pub fn paragraph(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }

    /// Raw, already well-formed markup (e.g. a navigation list built by the caller).
    pub fn raw(&mut self, markup: &str) {
        self.body.push_str(markup);
        self.body.push('\n');
    }

    /// A table: `header` cells, then `rows`; cells that do not parse as a number are
    /// left-aligned. `classes[r]`, when given, is the class of row r (`"ok"`, `"bad"`).
    pub fn table(&mut self, header: &[String], rows: &[Vec<String>], classes: Option<&[String]>) {
        let cell = |tag: &str, text: &str| {
            let numeric = text
                .split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<f64>().is_ok());
            let class = if numeric { "" } else { " class=\"t\"" };
            format!("<{tag}{class}>{}</{tag}>", escape(text))
        };
        self.body.push_str("<table>\n<tr>");
        for h in header {
            self.body.push_str(&cell("th", h));
        }
        self.body.push_str("</tr>\n");
        for (r, row) in rows.iter().enumerate() {
            match classes.and_then(|c| c.get(r)).filter(|c| !c.is_empty()) {
                Some(c) => {
                    let _ = write!(self.body, "<tr class=\"{}\">", escape(c));
                }
                None => self.body.push_str("<tr>"),
            }
            for c in row {
                self.body.push_str(&cell("td", c));
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
    }

    /// An inline SVG figure with a caption; `series` is recorded as `data-series`.
    pub fn figure(&mut self, id: &str, caption: &str, svg: &str, series: usize) {
        self.figures += 1;
        let _ = writeln!(
            self.body,
            "<figure class=\"plot\" id=\"{}\" data-series=\"{series}\">\n{svg}\n<figcaption>{}</figcaption>\n</figure>",
            escape(&slug(id)),
            escape(caption)
        );
    }

    /// The whole document.
    pub fn finish(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
             <meta name=\"brakefe-figures\" content=\"{}\"/>\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{}</body>\n</html>\n",
            self.figures,
            escape(&self.title),
            self.body
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_counts() {
        let mut p = Page::new("a < b");
        p.heading(2, "case 1", "T & σ");
        p.table(
            &["x".into()],
            &[vec!["1.5 K".into()], vec!["<b>".into()]],
            None,
        );
        p.figure("f", "c", "<svg></svg>", 2);
        let html = p.finish();
        assert!(html.contains("<title>a &lt; b</title>"));
        assert!(html.contains("id=\"case_1\">T &amp; σ</h2>"));
        assert!(html.contains("<td>1.5 K</td>") && html.contains("<td class=\"t\">&lt;b&gt;</td>"));
        assert!(html.contains("data-series=\"2\"") && html.contains("content=\"1\""));
    }
}
