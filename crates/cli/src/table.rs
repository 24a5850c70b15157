//! Rows of formatted fields in one text buffer: a run's solution rows (`solution.csv`, the
//! snapshots, the VTU files) without a `String` a field.
//!
//! A 10⁶-particle planar run has 9·10⁶ fields. As a `Vec<Vec<String>>` they were 10⁷ heap
//! blocks, each string grown while it was formatted, each freed when the outcome was dropped:
//! most of the seconds after the last step. Here every value is written once, with its
//! `Display` (the text `to_string` gives), at the end of one buffer.

use core::fmt::{Display, Write};
use core::ops::Index;

/// Rows of `width` fields, row-major, in one buffer.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Table {
    text: String,
    /// The end of every field in `text`, row-major.
    ends: Vec<usize>,
    width: usize,
}

impl Table {
    /// An empty table of `width` fields a row, with room for about `rows` rows of short
    /// numbers.
    pub fn with_capacity(width: usize, rows: usize) -> Self {
        Self {
            text: String::with_capacity(rows * width * 20),
            ends: Vec::with_capacity(rows * width),
            width,
        }
    }

    /// Appends `value`'s `Display` text as the next field.
    pub fn push<V: Display + ?Sized>(&mut self, value: &V) {
        write!(self.text, "{value}").expect("formatting into a String");
        self.ends.push(self.text.len());
    }

    /// Fields a row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Complete rows.
    pub fn len(&self) -> usize {
        self.ends.len().checked_div(self.width).unwrap_or(0)
    }

    /// No complete row.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` (panics if there is none, as a slice index does).
    pub fn row(&self, i: usize) -> Row<'_> {
        assert!(i < self.len(), "row {i} of a table of {} rows", self.len());
        Row {
            table: self,
            first: i * self.width,
        }
    }

    /// The rows in order.
    pub fn iter(&self) -> Rows<'_> {
        Rows {
            table: self,
            next: 0,
        }
    }

    /// This table with `columns` appended to every row (`columns[c][i]` ends row i).
    pub fn with_columns(&self, columns: &[&[String]]) -> Table {
        let mut out = Table::with_capacity(self.width + columns.len(), self.len());
        out.text.reserve(self.text.len());
        for (i, row) in self.iter().enumerate() {
            for field in row {
                out.push(field);
            }
            for column in columns {
                out.push(column[i].as_str());
            }
        }
        out
    }

    fn field(&self, k: usize) -> &str {
        let start = if k == 0 { 0 } else { self.ends[k - 1] };
        &self.text[start..self.ends[k]]
    }
}

impl<'a> IntoIterator for &'a Table {
    type Item = Row<'a>;
    type IntoIter = Rows<'a>;
    fn into_iter(self) -> Rows<'a> {
        self.iter()
    }
}

/// The rows of a [`Table`], in order.
#[derive(Debug, Clone)]
pub struct Rows<'a> {
    table: &'a Table,
    next: usize,
}

impl<'a> Iterator for Rows<'a> {
    type Item = Row<'a>;
    fn next(&mut self) -> Option<Row<'a>> {
        (self.next < self.table.len()).then(|| {
            self.next += 1;
            self.table.row(self.next - 1)
        })
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.table.len() - self.next;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Rows<'_> {}

/// The same fields, row for row, as rows of strings.
impl PartialEq<Vec<Vec<String>>> for Table {
    fn eq(&self, other: &Vec<Vec<String>>) -> bool {
        self.len() == other.len()
            && (self.iter().zip(other)).all(|(row, strings)| {
                row.len() == strings.len() && row.into_iter().eq(strings.iter().map(String::as_str))
            })
    }
}

/// One row of a [`Table`]: its fields by index (`row[k]`) or in order.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    table: &'a Table,
    first: usize,
}

impl<'a> Row<'a> {
    /// Field `k` (panics past the row's width).
    pub fn get(&self, k: usize) -> &'a str {
        assert!(
            k < self.table.width,
            "field {k} of a row of {}",
            self.table.width
        );
        self.table.field(self.first + k)
    }

    /// Fields in the row.
    pub fn len(&self) -> usize {
        self.table.width
    }

    /// No field.
    pub fn is_empty(&self) -> bool {
        self.table.width == 0
    }
}

impl Index<usize> for Row<'_> {
    type Output = str;
    fn index(&self, k: usize) -> &str {
        self.get(k)
    }
}

impl<'a> IntoIterator for Row<'a> {
    type Item = &'a str;
    type IntoIter = Fields<'a>;
    fn into_iter(self) -> Fields<'a> {
        Fields { row: self, next: 0 }
    }
}

/// The fields of a [`Row`], in order.
#[derive(Debug, Clone)]
pub struct Fields<'a> {
    row: Row<'a>,
    next: usize,
}

impl<'a> Iterator for Fields<'a> {
    type Item = &'a str;
    fn next(&mut self) -> Option<&'a str> {
        (self.next < self.row.len()).then(|| {
            self.next += 1;
            self.row.get(self.next - 1)
        })
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.row.len() - self.next;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Fields<'_> {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_their_to_string_in_rows() {
        let values = [0.1f64, -0.0, 1e-7, 2.5e17, f64::NAN, 3.0];
        let mut table = Table::with_capacity(3, 2);
        for v in &values {
            table.push(v);
        }
        assert_eq!((table.len(), table.width()), (2, 3));
        let strings: Vec<Vec<String>> = values
            .chunks(3)
            .map(|r| r.iter().map(|v| v.to_string()).collect())
            .collect();
        assert!(table == strings);
        assert_eq!(&table.row(1)[0], "250000000000000000");
        // f64's Display: shortest round-trip digits, never an exponent.
        assert_eq!(
            table.row(0).into_iter().collect::<Vec<_>>(),
            ["0.1", "-0", "0.0000001"]
        );
        assert_eq!(&table.row(1)[1], "NaN");
        let mut other = strings.clone();
        other[1][2] = "3.5".to_owned();
        assert!(table != other);
    }

    #[test]
    fn appended_columns_end_each_row() {
        let mut table = Table::with_capacity(2, 2);
        for v in ["a", "b", "c", "d"] {
            table.push(v);
        }
        let (e, f) = (
            ["e".to_owned(), "f".to_owned()],
            ["g".to_owned(), "h".to_owned()],
        );
        let wide = table.with_columns(&[&e, &f]);
        let expected = vec![
            vec!["a".to_owned(), "b".into(), "e".into(), "g".into()],
            vec!["c".to_owned(), "d".into(), "f".into(), "h".into()],
        ];
        assert!(wide == expected);
        assert!(Table::default().is_empty());
    }

    #[test]
    #[should_panic(expected = "row 2 of a table of 2 rows")]
    fn a_row_past_the_end_panics() {
        let mut table = Table::with_capacity(1, 2);
        table.push("x");
        table.push("y");
        let _ = table.row(2);
    }
}
