//! The lessons' small safe markup: plain text in paragraphs (a blank line
//! between them), with `*emphasis*`, `**strong**` and `` `code` ``. Nothing
//! else has a meaning: `<`, `&` and every other character are text, so the
//! page shows a lesson by making text nodes, never by parsing HTML. A marker
//! without its closing twin on the same paragraph is text too.

use serde::Serialize;

/// One run of text and how it is shown.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "style", content = "text", rename_all = "snake_case")]
pub enum Span {
    /// Plain text.
    Plain(String),
    /// `*emphasis*`.
    Em(String),
    /// `**strong**`.
    Strong(String),
    /// `` `code` ``.
    Code(String),
}

/// A paragraph: its spans in order.
pub type Paragraph = Vec<Span>;

/// Parses `text` into paragraphs (blank lines split them; line breaks inside
/// one are spaces).
pub fn parse(text: &str) -> Vec<Paragraph> {
    let mut out = vec![];
    let mut lines: Vec<&str> = vec![];
    for line in text.lines().chain(std::iter::once("")) {
        if line.trim().is_empty() {
            if !lines.is_empty() {
                out.push(spans(&lines.join(" ")));
                lines.clear();
            }
        } else {
            lines.push(line.trim());
        }
    }
    out
}

/// The spans of one paragraph's text.
fn spans(text: &str) -> Paragraph {
    let mut out: Paragraph = vec![];
    let mut plain = String::new();
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        let marked = match c {
            '`' => closed(rest, "`").map(|(inner, n)| (Span::Code(inner.to_string()), n)),
            '*' if rest.starts_with("**") => closed(rest, "**").map(|(inner, n)| (Span::Strong(inner.to_string()), n)),
            '*' => closed(rest, "*").map(|(inner, n)| (Span::Em(inner.to_string()), n)),
            _ => None,
        };
        match marked {
            Some((span, n)) => {
                if !plain.is_empty() {
                    out.push(Span::Plain(std::mem::take(&mut plain)));
                }
                out.push(span);
                rest = &rest[n..];
            }
            None => {
                plain.push(c);
                rest = &rest[c.len_utf8()..];
            }
        }
    }
    if !plain.is_empty() {
        out.push(Span::Plain(plain));
    }
    out
}

/// When `text` starts with `mark`, a non-empty inner text and `mark` again:
/// the inner text and the bytes the whole takes.
fn closed<'a>(text: &'a str, mark: &str) -> Option<(&'a str, usize)> {
    let body = &text[mark.len()..];
    let end = body.find(mark)?;
    let inner = &body[..end];
    let padded = inner.starts_with(char::is_whitespace) || inner.ends_with(char::is_whitespace);
    (!inner.trim().is_empty() && !padded).then_some((inner, mark.len() * 2 + end))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Span {
        Span::Plain(s.into())
    }

    #[test]
    fn markers_and_paragraphs() {
        let got = parse("A *spring* and a **damper**,\npulling to `x_d`.\n\nNext.");
        assert_eq!(
            got,
            vec![
                vec![
                    p("A "),
                    Span::Em("spring".into()),
                    p(" and a "),
                    Span::Strong("damper".into()),
                    p(", pulling to "),
                    Span::Code("x_d".into()),
                    p(".")
                ],
                vec![p("Next.")]
            ]
        );
    }

    #[test]
    fn html_and_lone_markers_are_text() {
        let got = parse("<b>bold</b> & 2 * 3 = 6, a `tick");
        assert_eq!(got, vec![vec![p("<b>bold</b> & 2 * 3 = 6, a `tick")]]);
        assert_eq!(parse("**"), vec![vec![p("**")]]);
        assert_eq!(parse("* not emphasis *"), vec![vec![p("* not emphasis *")]]);
        assert_eq!(parse("*a *"), vec![vec![p("*a *")]], "as `* a*`: padded markers are text");
    }
}
