//! A piece of one line of text with its line and 1-based column: the small lexing both the FIS and the FCL
//! importers need (split at a character, trim, strip quotes, words), keeping positions for errors.

use crate::error::FuzzyError;
use crate::fll::lexer::{Tok, err, finite_number, number, tokens};

/// Text of line `line` starting at 1-based column `col`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span<'a> {
    pub text: &'a str,
    pub line: usize,
    pub col: usize,
}

impl<'a> Span<'a> {
    /// The whole of line `line`.
    pub fn line(text: &'a str, line: usize) -> Self {
        Self { text, line, col: 1 }
    }

    /// The text from byte `at` on.
    pub fn from(self, at: usize) -> Self {
        Self {
            text: &self.text[at..],
            line: self.line,
            col: self.col + self.text[..at].chars().count(),
        }
    }

    /// The text before byte `at`.
    pub fn until(self, at: usize) -> Self {
        Self {
            text: &self.text[..at],
            ..self
        }
    }

    /// Without leading and trailing white space.
    pub fn trim(self) -> Self {
        let lead = self.text.len() - self.text.trim_start().len();
        let s = self.from(lead);
        Self {
            text: s.text.trim_end(),
            ..s
        }
    }

    /// The parts before and after the first `c` (untrimmed), if there is one.
    pub fn split_once(self, c: char) -> Option<(Self, Self)> {
        let i = self.text.find(c)?;
        Some((self.until(i), self.from(i + c.len_utf8())))
    }

    /// Without one leading and one trailing `c`, where they are.
    pub fn strip(self, c: char) -> Self {
        let s = match self.text.strip_prefix(c) {
            Some(_) => self.from(c.len_utf8()),
            None => self,
        };
        match s.text.strip_suffix(c) {
            Some(t) => Self { text: t, ..s },
            None => s,
        }
    }

    /// Without a leading `c`, where there is one.
    pub fn strip_start(self, c: char) -> Self {
        if self.text.starts_with(c) {
            self.from(c.len_utf8())
        } else {
            self
        }
    }

    /// Inside `open ... close` (trimmed), or `None` when the text is not so delimited.
    pub fn inside(self, open: char, close: char) -> Option<Self> {
        let s = self.trim();
        let inner = s.text.strip_prefix(open)?.strip_suffix(close)?;
        Some(
            Self {
                text: inner,
                ..s.from(open.len_utf8())
            }
            .trim(),
        )
    }

    /// The white-space separated words, with their columns.
    pub fn words(self) -> Vec<Tok<'a>> {
        tokens(self.text, self.col - 1)
    }

    /// An error at the start of this text (reported as FLL; each importer retags it).
    pub fn error(self, message: impl Into<String>) -> FuzzyError {
        err(self.line, self.col, message)
    }

    /// The text as one number (`nan` and `inf` included).
    pub fn number(self) -> Result<f64, FuzzyError> {
        let s = self.trim();
        match s.words()[..] {
            [t] => number(s.line, t),
            _ => Err(s.error(format!("expected a number, found `{}`", s.text))),
        }
    }

    /// The text as one finite number.
    pub fn finite(self) -> Result<f64, FuzzyError> {
        let s = self.trim();
        match s.words()[..] {
            [t] => finite_number(s.line, t),
            _ => Err(s.error(format!("expected a number, found `{}`", s.text))),
        }
    }

    /// Every word as a number.
    pub fn numbers(self) -> Result<Vec<f64>, FuzzyError> {
        self.words()
            .into_iter()
            .map(|t| number(self.line, t))
            .collect()
    }
}
