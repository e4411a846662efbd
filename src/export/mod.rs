//! Writers: one per output format, over one typed result per command.
//!
//! A command computes a value that is [`Serialize`] (its JSON) and that
//! [`Tabular::table`] lays out as a [`Table`] of typed [`Cell`]s. Each
//! format writes that table its own way: aligned columns for a terminal
//! ([`text`]), RFC 4180 CSV ([`csv`]), a GitHub-flavoured Markdown table
//! ([`markdown`]), a booktabs `tabular` ([`latex`]); [`json`] writes the
//! value itself. CSV, Markdown and LaTeX carry the same values, every
//! number in its shortest exact form; the terminal table rounds them to
//! ten decimals.

pub mod csv;
pub mod json;
pub mod latex;
pub mod markdown;
pub mod text;

use std::io::{self, Write};

use crate::Limit;
use serde::Serialize;

use crate::cli::Format;

/// One value of a table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Words.
    Text(String),
    /// A measured or computed number.
    Number(f64),
    /// A whole number (counts, ranks).
    Count(u64),
    /// A limit: a number or unbounded.
    Limit(Limit),
    /// Yes or no.
    Flag(bool),
    /// Nothing known here.
    Missing,
}

impl Cell {
    /// A number, or missing.
    pub fn opt(x: Option<f64>) -> Cell {
        x.map_or(Cell::Missing, Cell::Number)
    }

    /// A whole number (an order), or missing.
    pub fn opt_count(n: Option<u32>) -> Cell {
        n.map_or(Cell::Missing, |n| Cell::Count(n.into()))
    }

    /// Text.
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }

    /// The cell as CSV, Markdown and LaTeX write it: numbers exact
    /// (shortest round trip), flags `true`/`false`, missing empty.
    pub fn exact(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Number(x) => exact(*x),
            Cell::Count(n) => n.to_string(),
            Cell::Limit(l) => l.value().map_or_else(|| "unbounded".into(), exact),
            Cell::Flag(b) => b.to_string(),
            Cell::Missing => String::new(),
        }
    }

    /// True for a number, a count, a limit or nothing: a cell of a
    /// right-aligned column.
    pub fn is_numeric(&self) -> bool {
        matches!(
            self,
            Cell::Number(_) | Cell::Count(_) | Cell::Limit(_) | Cell::Missing
        )
    }

    /// The cell as the terminal table writes it: numbers to ten decimals,
    /// flags `yes`/`no`, missing `-`.
    pub fn rounded(&self) -> String {
        match self {
            Cell::Number(x) => num(*x),
            Cell::Limit(l) => l.value().map_or_else(|| "unbounded".into(), num),
            Cell::Flag(b) => if *b { "yes" } else { "no" }.into(),
            Cell::Missing => "-".into(),
            other => other.exact(),
        }
    }
}

/// How a table reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One row per item under a header.
    Rows,
    /// One item: its quantities down the page (`quantity  value`), one
    /// header and one row in CSV.
    Record,
}

/// What a command prints as a table.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names (for a record: the quantities).
    pub columns: Vec<String>,
    /// Rows of cells, as wide as `columns` (a record has one).
    pub rows: Vec<Vec<Cell>>,
    /// How it reads.
    pub shape: Shape,
    /// Sentences before the table (terminal, Markdown, LaTeX as a comment; not CSV).
    pub before: Vec<String>,
    /// Sentences after it.
    pub after: Vec<String>,
}

impl Table {
    /// An empty table with these columns.
    pub fn rows<S: Into<String>>(columns: impl IntoIterator<Item = S>) -> Self {
        Table {
            columns: columns.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
            shape: Shape::Rows,
            before: Vec::new(),
            after: Vec::new(),
        }
    }

    /// A record of `(quantity, value)` pairs.
    pub fn record<S: Into<String>>(pairs: impl IntoIterator<Item = (S, Cell)>) -> Self {
        let (columns, row): (Vec<String>, Vec<Cell>) =
            pairs.into_iter().map(|(k, v)| (k.into(), v)).unzip();
        Table {
            columns,
            rows: vec![row],
            shape: Shape::Record,
            before: Vec::new(),
            after: Vec::new(),
        }
    }

    /// Adds a row.
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// The table as a grid of text, each cell written by `text`: its header,
    /// its rows, and which columns hold numbers only (right-aligned). A
    /// record reads down the page as `quantity | value`.
    pub fn grid(&self, text: fn(&Cell) -> String) -> (Vec<String>, Vec<Vec<String>>, Vec<bool>) {
        match self.shape {
            Shape::Rows => (
                self.columns.clone(),
                self.rows
                    .iter()
                    .map(|r| r.iter().map(text).collect())
                    .collect(),
                (0..self.columns.len())
                    .map(|i| self.rows.iter().all(|r| r[i].is_numeric()))
                    .collect(),
            ),
            Shape::Record => (
                vec!["quantity".into(), "value".into()],
                self.columns
                    .iter()
                    .zip(self.rows.first().into_iter().flatten())
                    .map(|(k, v)| vec![k.clone(), text(v)])
                    .collect(),
                vec![false, false],
            ),
        }
    }
}

/// A command's result: serialisable (JSON) and laid out as a table (every other format).
pub trait Tabular: Serialize {
    /// The table the result reads as: CSV, Markdown and LaTeX write it.
    fn table(&self) -> Table;

    /// The table for a terminal, where a result reads better with some
    /// cells joined (a matrix in one line); by default [`Tabular::table`].
    fn terminal(&self) -> Table {
        self.table()
    }
}

/// A result whose JSON is a value the library computed and whose table the
/// command lays out: `value` as JSON, `table` in every other format
/// (`terminal`, when given, for the terminal).
pub struct Laid<'a, T: Serialize + ?Sized> {
    /// What JSON writes.
    pub value: &'a T,
    /// What CSV, Markdown, LaTeX (and the terminal, by default) write.
    pub table: Table,
    /// The terminal's own table, if it differs.
    pub terminal: Option<Table>,
}

impl<T: Serialize + ?Sized> Serialize for Laid<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.value.serialize(s)
    }
}

impl<T: Serialize + ?Sized> Tabular for Laid<'_, T> {
    fn table(&self) -> Table {
        self.table.clone()
    }

    fn terminal(&self) -> Table {
        self.terminal.clone().unwrap_or_else(|| self.table.clone())
    }
}

/// Writes `result` in `format`.
pub fn write(result: &impl Tabular, format: Format, out: &mut impl Write) -> io::Result<()> {
    match format {
        Format::Json => json::write(out, result),
        Format::Table => text::write(out, &result.terminal()),
        Format::Csv => csv::write(out, &result.table()),
        Format::Markdown => markdown::write(out, &result.table()),
        Format::Latex => latex::write(out, &result.table()),
    }
}

/// A number for a terminal: ten decimals without trailing zeros for
/// ordinary magnitudes, scientific notation otherwise.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let s = format!("{x:.10}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.6e}")
    }
}

pub use crate::input::exact;
