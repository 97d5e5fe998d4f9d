//! Splitting bulk-data lines into cards: small field (8 columns), large field (`*`, 16
//! columns), free field (commas), tabs (expanded to 8-column stops, as pyNastran does),
//! continuation by explicit `+`/`*` markers or a blank field 1, and `$` comments.

use super::number::parse_field;
use crate::card::{Card, Field};
use crate::error::ErrorClass;
use crate::source::Source;

/// A problem found while reading, with its location.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadIssue {
    /// Where.
    pub source: Source,
    /// Card name if known.
    pub card: Option<String>,
    /// What is wrong and what to do.
    pub message: String,
    /// The kind of problem (stable, for tests and tools).
    pub class: ErrorClass,
}

impl ReadIssue {
    /// A located problem of a class.
    pub fn new(class: ErrorClass, source: Source, card: Option<String>, message: impl Into<String>) -> Self {
        ReadIssue {
            source,
            card,
            message: message.into(),
            class,
        }
    }
}

impl std::fmt::Display for ReadIssue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.card {
            Some(c) => write!(f, "{}: {c}: {}", self.source, self.message),
            None => write!(f, "{}: {}", self.source, self.message),
        }
    }
}

/// One physical line split into its name/marker field and data fields.
struct Line {
    head: String,
    data: Vec<String>,
    large: bool,
    /// The continuation marker in field 10 (small or large field), if any.
    marker: Option<String>,
}

fn expand_tabs(s: &str) -> String {
    if s.is_ascii() && !s.contains('\t') {
        // The common case: the first 96 characters, as the loop below keeps them.
        return s[..s.len().min(96)].to_string();
    }
    // Only the first 80 columns hold fields: stop there, so that a line of a million tabs
    // costs no more than a short one.
    let mut out = String::with_capacity(s.len().min(96));
    let mut col = 0usize;
    for ch in s.chars() {
        if col >= 96 {
            break;
        }
        if ch == '\t' {
            let n = 8 - col % 8;
            out.extend(std::iter::repeat_n(' ', n));
            col += n;
        } else {
            out.push(ch);
            col += 1;
        }
    }
    out
}

fn columns(s: &str, start: usize, width: usize) -> String {
    if s.is_ascii() {
        // Characters are bytes: slice instead of collecting.
        let end = (start + width).min(s.len());
        return s.get(start.min(end)..end).unwrap_or("").trim().to_string();
    }
    s.chars().skip(start).take(width).collect::<String>().trim().to_string()
}

fn split_line(raw: &str) -> Line {
    let line = match raw.find('$') {
        Some(p) => &raw[..p],
        None => raw,
    };
    let line = line.trim_end_matches(['\r', '\n']);
    if line.contains(',') {
        let mut parts = line.split(',').map(|p| p.trim().to_string());
        let head = parts.next().unwrap_or_default();
        let large = head.ends_with('*') || head.starts_with('*');
        let per = if large { 4 } else { 8 };
        let data: Vec<String> = parts.by_ref().take(per).collect();
        let marker = parts.next().filter(|m| m.starts_with(['+', '*']));
        return Line {
            head,
            data,
            large,
            marker,
        };
    }
    let line = expand_tabs(line);
    let head = columns(&line, 0, 8);
    // A large-field card's name ends with `*` (`GRID*`); its continuation lines start with
    // `*` (a bare `*` or a marker such as `*C000001`).
    let large = head.ends_with('*') || head.starts_with('*');
    let data = if large {
        (0..4).map(|k| columns(&line, 8 + 16 * k, 16)).collect()
    } else {
        (0..8).map(|k| columns(&line, 8 + 8 * k, 8)).collect()
    };
    let marker = Some(columns(&line, 72, 8)).filter(|m| m.starts_with(['+', '*']) && m.len() > 1);
    Line {
        head,
        data,
        large,
        marker,
    }
}

/// A card's name with its id when field 1 is an integer (`GRID 7`), for messages.
fn card_label(name: &str, first: Option<&str>) -> String {
    match first
        .map(str::trim)
        .filter(|f| !f.is_empty() && f.bytes().all(|b| b.is_ascii_digit() || b == b'-'))
    {
        Some(id) => format!("{name} {id}"),
        None => name.to_string(),
    }
}

/// Whether a line is a continuation of the previous card.
fn is_continuation(head: &str) -> bool {
    head.is_empty() || head.starts_with('+') || head.starts_with('*')
}

/// A card under construction.
struct Pending {
    name: String,
    fields: Vec<(String, u32)>,
    source: Source,
    /// The continuation marker that the last line ended with.
    marker: Option<(String, u32)>,
}

/// Turns bulk-data lines into cards, collecting problems.
pub struct CardLexer {
    file: std::sync::Arc<str>,
    pending: Option<Pending>,
    /// Cards finished so far.
    pub cards: Vec<Card>,
    /// Problems found.
    pub issues: Vec<ReadIssue>,
}

impl CardLexer {
    /// A lexer for one file.
    pub fn new(file: std::sync::Arc<str>) -> Self {
        CardLexer {
            file,
            pending: None,
            cards: Vec::new(),
            issues: Vec::new(),
        }
    }

    /// Feed one line (1-based number). Blank and comment lines are skipped.
    pub fn line(&mut self, raw: &str, line_no: u32) {
        let stripped = match raw.find('$') {
            Some(p) => &raw[..p],
            None => raw,
        };
        if stripped.trim().is_empty() {
            return;
        }
        let l = split_line(raw);
        let src = Source {
            file: self.file.clone(),
            line: line_no,
        };
        if is_continuation(&l.head) {
            match self.pending.as_mut() {
                Some(p) => {
                    p.fields.extend(l.data.into_iter().map(|d| (d, line_no)));
                    p.marker = l.marker.map(|m| (m, line_no));
                }
                None => self.issues.push(ReadIssue::new(
                    ErrorClass::Syntax,
                    src,
                    None,
                    "a continuation line with no card before it; start the card with its name in field 1",
                )),
            }
            return;
        }
        self.finish();
        let name = l.head.trim_end_matches('*').to_ascii_uppercase();
        if !name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            || !name.chars().all(|c| c.is_ascii_alphanumeric())
        {
            let shown: String = l.head.chars().map(|c| if c.is_control() { '?' } else { c }).collect();
            self.issues.push(ReadIssue::new(
                ErrorClass::Syntax,
                src,
                None,
                format!("'{shown}' is not a card name (field 1 must start with a letter)"),
            ));
            return;
        }
        let _ = l.large;
        self.pending = Some(Pending {
            name,
            fields: l.data.into_iter().map(|d| (d, line_no)).collect(),
            source: src,
            marker: l.marker.map(|m| (m, line_no)),
        });
    }

    /// Close the card under construction.
    pub fn finish(&mut self) {
        let Some(p) = self.pending.take() else { return };
        let mut fields = Vec::with_capacity(p.fields.len());
        let mut ok = true;
        if let Some((marker, line)) = &p.marker {
            // Field 10 promises a continuation that never came: the card was cut short.
            ok = false;
            self.issues.push(ReadIssue::new(
                ErrorClass::Syntax,
                Source {
                    file: self.file.clone(),
                    line: *line,
                },
                Some(p.name.clone()),
                format!(
                    "{} ends with the continuation marker '{marker}' but no continuation line follows (a truncated card?); add the continuation or remove the marker",
                    card_label(&p.name, p.fields.first().map(|f| f.0.as_str()))
                ),
            ));
        }
        for (i, (text, line)) in p.fields.iter().enumerate() {
            match parse_field(text) {
                Ok(f) => fields.push(f),
                Err(m) => {
                    ok = false;
                    self.issues.push(ReadIssue::new(
                        ErrorClass::Number,
                        Source {
                            file: self.file.clone(),
                            line: *line,
                        },
                        Some(p.name.clone()),
                        format!("field {}: {m}", i + 1),
                    ));
                }
            }
        }
        while matches!(fields.last(), Some(Field::Blank)) {
            fields.pop();
        }
        if ok {
            self.cards.push(Card {
                name: p.name,
                fields,
                source: p.source,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lex(text: &str) -> (Vec<Card>, Vec<ReadIssue>) {
        let mut l = CardLexer::new("t.bdf".into());
        for (i, line) in text.lines().enumerate() {
            l.line(line, i as u32 + 1);
        }
        l.finish();
        (l.cards, l.issues)
    }

    /// The same GRID in small, large, free field and with tabs reads to the same card.
    #[test]
    fn formats_agree() {
        let small = "GRID    11      0       25.03   60.     2.      0\n";
        let large =
            "GRID*   11              0               25.03           60.             *C1\n*C1     2.              0\n";
        let free = "GRID,11,0,25.03,60.,2.,0\n";
        let tabs = "GRID\t11\t0\t25.03\t60.\t2.\t0\n";
        let cards: Vec<Card> = [small, large, free, tabs].iter().map(|t| lex(t).0.remove(0)).collect();
        for c in &cards[1..] {
            assert_eq!(c.fields, cards[0].fields, "{c:?}");
        }
        assert_eq!(cards[0].field(3), &Field::Real(25.03));
    }

    /// Continuations: explicit markers and blank field 1; comments anywhere.
    #[test]
    fn continuations_and_comments() {
        let text = "$ header\nCBAR    1       2       3       4       0.      1.      0.              +C1\n+C1     1       2 $ pins\n        ,\nPROD    5       6       .5\n";
        let (cards, issues) = lex(text);
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(cards.len(), 2);
        assert_eq!(cards[0].field(9), &Field::Int(1));
        assert_eq!(cards[0].field(10), &Field::Int(2));
        assert_eq!(cards[0].source.line, 2);
        assert_eq!(cards[1].field(3), &Field::Real(0.5));
    }

    /// A bad field is reported with its line and the card.
    #[test]
    fn bad_field_located() {
        let (_, issues) = lex("GRID    1               1.0x    2.\n");
        assert_eq!(issues.len(), 1);
        assert_eq!(issues[0].source.line, 1);
        assert!(issues[0].to_string().contains("GRID: field 3"), "{}", issues[0]);
    }
}
