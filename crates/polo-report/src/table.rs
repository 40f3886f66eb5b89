//! A plain table of text cells rendered as Markdown, CSV or aligned terminal text.

use super::ReportError;

/// A table with a header row; every row has one cell per header.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Table {
    /// Column titles.
    pub headers: Vec<String>,
    /// Data rows, each as long as `headers`.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with these column titles.
    pub fn new<S: Into<String>>(headers: impl IntoIterator<Item = S>) -> Self {
        Self {
            headers: headers.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row; errors unless it has exactly one cell per column.
    pub fn push_row<S: Into<String>>(
        &mut self,
        cells: impl IntoIterator<Item = S>,
    ) -> Result<(), ReportError> {
        let row: Vec<String> = cells.into_iter().map(Into::into).collect();
        if row.len() != self.headers.len() {
            return Err(ReportError::InvalidInput(format!(
                "table row has {} cells, the table has {} columns",
                row.len(),
                self.headers.len()
            )));
        }
        self.rows.push(row);
        Ok(())
    }

    /// GitHub-flavoured Markdown; `|` inside cells is escaped and line breaks become spaces.
    pub fn to_markdown(&self) -> String {
        let cell = |text: &str| text.replace('|', "\\|").replace(['\r', '\n'], " ");
        let mut out = String::new();
        out.push_str("| ");
        out.push_str(
            &self
                .headers
                .iter()
                .map(|h| cell(h))
                .collect::<Vec<_>>()
                .join(" | "),
        );
        out.push_str(" |\n|");
        out.push_str(&"---|".repeat(self.headers.len()));
        out.push('\n');
        for row in &self.rows {
            out.push_str("| ");
            out.push_str(&row.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | "));
            out.push_str(" |\n");
        }
        out
    }

    /// RFC 4180 CSV with `\n` line ends; cells holding `,`, `"` or line breaks are quoted.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        for row in std::iter::once(&self.headers).chain(&self.rows) {
            out.push_str(
                &row.iter()
                    .map(|c| csv_field(c))
                    .collect::<Vec<_>>()
                    .join(","),
            );
            out.push('\n');
        }
        out
    }

    /// Columns padded to a common width, for printing on a terminal.
    pub fn to_text(&self) -> String {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|col| {
                std::iter::once(&self.headers)
                    .chain(&self.rows)
                    .map(|row| row[col].chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |row: &[String]| {
            row.iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:<w$}"))
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let mut out = line(&self.headers);
        out.push('\n');
        out.push_str(
            &widths
                .iter()
                .map(|w| "-".repeat(*w))
                .collect::<Vec<_>>()
                .join("  "),
        );
        out.push('\n');
        for row in &self.rows {
            out.push_str(&line(row));
            out.push('\n');
        }
        out
    }
}

/// One CSV field, quoted when needed.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut table = Table::new(["blocker", "win rate", "note"]);
        table.push_row(["learned", "0.61", "a|b"]).unwrap();
        table.push_row(["none", "0.20", "say \"hi\", ok"]).unwrap();
        table
    }

    #[test]
    fn markdown_layout() {
        let md = sample().to_markdown();
        let lines: Vec<&str> = md.lines().collect();
        assert_eq!(lines[0], "| blocker | win rate | note |");
        assert_eq!(lines[1], "|---|---|---|");
        assert_eq!(lines[2], "| learned | 0.61 | a\\|b |");
        assert_eq!(lines.len(), 4);
    }

    #[test]
    fn csv_quotes_when_needed() {
        let csv = sample().to_csv();
        assert_eq!(
            csv,
            "blocker,win rate,note\nlearned,0.61,a|b\nnone,0.20,\"say \"\"hi\"\", ok\"\n"
        );
    }

    #[test]
    fn text_columns_align() {
        let text = sample().to_text();
        let lines: Vec<&str> = text.lines().collect();
        let col = lines[0].find("win rate").unwrap();
        assert_eq!(lines[2].find("0.61").unwrap(), col);
        assert_eq!(lines[3].find("0.20").unwrap(), col);
    }

    #[test]
    fn ragged_row_is_rejected() {
        let mut table = Table::new(["a", "b"]);
        assert!(table.push_row(["only one"]).is_err());
        assert!(table.rows.is_empty());
    }
}
