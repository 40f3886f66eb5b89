//! FLL lexing: lines into `key: value` statements, words with their columns, numbers and booleans.

use crate::error::FuzzyError;

use super::{KEYWORDS, is_identifier};

/// A word of a line with its 1-based column.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tok<'a> {
    pub text: &'a str,
    pub col: usize,
}

pub(crate) fn err(line: usize, column: usize, message: impl Into<String>) -> FuzzyError {
    FuzzyError::Fll {
        line,
        column,
        message: message.into(),
    }
}

pub(crate) fn tokens(s: &str, offset: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    // Byte and column of the word being read; columns count characters as they go (counting each
    // word's prefix again would take quadratic time on a long line).
    let mut start = None;
    for (n, (i, c)) in s.char_indices().enumerate() {
        if c.is_whitespace() {
            if let Some((b, col)) = start.take() {
                out.push(Tok {
                    text: &s[b..i],
                    col,
                });
            }
        } else if start.is_none() {
            start = Some((i, offset + n + 1));
        }
    }
    if let Some((b, col)) = start {
        out.push(Tok { text: &s[b..], col });
    }
    out
}

pub(crate) fn number(line: usize, t: Tok<'_>) -> Result<f64, FuzzyError> {
    let v = match t.text {
        "nan" | "NaN" => f64::NAN,
        "inf" | "+inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        s => s
            .parse::<f64>()
            .map_err(|_| err(line, t.col, format!("expected a number, found `{s}`")))?,
    };
    Ok(v)
}

/// A defuzzifier's resolution: a whole number of samples in [1, 1e9].
pub(crate) fn resolution_number(line: usize, t: Tok<'_>) -> Result<usize, FuzzyError> {
    let r = finite_number(line, t)?;
    if r < 1.0 || r.fract() != 0.0 || r > 1e9 {
        return Err(err(
            line,
            t.col,
            format!("resolution must be a positive integer, found `{}`", t.text),
        ));
    }
    Ok(r as usize)
}

pub(crate) fn finite_number(line: usize, t: Tok<'_>) -> Result<f64, FuzzyError> {
    let v = number(line, t)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(
            line,
            t.col,
            format!("expected a finite number, found `{}`", t.text),
        ))
    }
}

pub(crate) fn boolean(line: usize, t: Tok<'_>) -> Result<bool, FuzzyError> {
    match t.text {
        "true" => Ok(true),
        "false" => Ok(false),
        s => Err(err(
            line,
            t.col,
            format!("expected `true` or `false`, found `{s}`"),
        )),
    }
}

/// Where a statement came from, for errors reported after parsing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pos {
    pub line: usize,
    pub col: usize,
}

pub(crate) fn identifier(line: usize, value: &[Tok<'_>], what: &str) -> Result<String, FuzzyError> {
    match value {
        [t] if is_identifier(t.text) && !KEYWORDS.contains(&t.text) => Ok(t.text.to_owned()),
        [t, ..] => Err(err(
            line,
            t.col,
            format!("`{}` is not a valid {what} name", t.text),
        )),
        [] => Err(err(line, 1, format!("{what} needs a name"))),
    }
}

pub(crate) fn exactly<'a, const N: usize>(
    line: usize,
    key: &str,
    value: &[Tok<'a>],
    end: usize,
) -> Result<[Tok<'a>; N], FuzzyError> {
    <[Tok<'a>; N]>::try_from(value).map_err(|_| {
        let col = value.get(N).or(value.last()).map_or(end, |t| t.col);
        err(
            line,
            col,
            format!("`{key}` expects {N} value(s), found {}", value.len()),
        )
    })
}

/// Checks an `enabled:` statement: only enabled variables and blocks are supported.
pub(crate) fn require_enabled(
    line: usize,
    key: &str,
    value: &[Tok<'_>],
    end: usize,
    message: &str,
) -> Result<(), FuzzyError> {
    let [t] = exactly::<1>(line, key, value, end)?;
    if boolean(line, t)? {
        Ok(())
    } else {
        Err(err(line, t.col, message))
    }
}

/// One `key: value` line: the key, the value's words and text, and where each starts.
#[derive(Debug, Clone)]
pub(crate) struct Statement<'a> {
    /// The key, trimmed.
    pub key: &'a str,
    /// Line and column of the key.
    pub pos: Pos,
    /// The value's words.
    pub value: Vec<Tok<'a>>,
    /// The value, trimmed.
    pub rest: &'a str,
    /// 1-based column where `rest` starts.
    pub rest_col: usize,
    /// The comment after `#`, trimmed.
    pub comment: &'a str,
}

/// Splits line `line` (1-based) into a statement; `None` for blank and comment-only lines.
pub(crate) fn statement(line: usize, raw: &str) -> Option<Result<Statement<'_>, FuzzyError>> {
    let (content, comment) = match raw.find('#') {
        Some(h) => (&raw[..h], raw[h + 1..].trim()),
        None => (raw, ""),
    };
    if content.trim().is_empty() {
        return None;
    }
    let key_col = content.len() - content.trim_start().len() + 1;
    let Some(colon) = content.find(':') else {
        return Some(Err(err(
            line,
            key_col,
            format!("expected `key: value`, found `{}`", content.trim()),
        )));
    };
    let value_str = &content[colon + 1..];
    let value_offset = content[..colon + 1].chars().count();
    Some(Ok(Statement {
        key: content[..colon].trim(),
        pos: Pos { line, col: key_col },
        value: tokens(value_str, value_offset),
        rest: value_str.trim(),
        rest_col: value_offset + value_str.len() - value_str.trim_start().len() + 1,
        comment,
    }))
}
