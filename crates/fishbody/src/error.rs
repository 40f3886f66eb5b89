//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong when building robot descriptions, body waves and gait tables.
///
/// Every constructor in this crate validates its input and returns one of these variants instead of
/// panicking or producing silent `NaN`s.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FishbodyError {
    /// A parameter is `NaN` or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Name of the offending parameter.
        what: &'static str,
        /// The value received.
        value: f64,
    },
    /// A length, mass, frequency or other strictly positive quantity is zero or negative.
    #[error("{what} must be positive, got {value}")]
    NonPositive {
        /// Name of the offending parameter.
        what: &'static str,
        /// The value received.
        value: f64,
    },
    /// A quantity is outside the range it is allowed to take (for example a negative frequency).
    #[error("{what} must lie in [{min}, {max}], got {value}")]
    OutOfRange {
        /// Name of the offending parameter.
        what: &'static str,
        /// The value received.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// The tail has no links.
    #[error("the oscillating tail needs at least one link")]
    NoLinks,
    /// The body-wave resolution M is below 2 (one row cannot describe an oscillation).
    #[error("the body wave needs at least 2 rows per period, got {rows}")]
    TooFewRows {
        /// The requested number of rows M.
        rows: usize,
    },
    /// Fewer than 2 speed levels (level 0 is 0 Hz and the last is f_max, so at least two are needed).
    #[error("a gait table needs at least 2 speed levels, got {levels}")]
    TooFewSpeedLevels {
        /// The requested number of speed levels.
        levels: usize,
    },
    /// The number of turn levels is zero or even (an odd count puts "straight" exactly in the middle).
    #[error("a gait table needs an odd number of turn levels (at least 1), got {levels}")]
    InvalidTurnLevels {
        /// The requested number of turn levels.
        levels: usize,
    },
    /// The gait table would hold more than [`crate::MAX_TABLE_ANGLES`] joint angles.
    #[error(
        "a gait table of {turn_levels} turn levels x {rows} rows x {links} links exceeds {} joint angles",
        crate::MAX_TABLE_ANGLES
    )]
    TableTooLarge {
        /// The requested number of turn levels.
        turn_levels: usize,
        /// The requested number of rows per period.
        rows: usize,
        /// Number of links of the robot.
        links: usize,
    },
    /// There is not exactly one deflection weight per link.
    #[error("expected one deflection weight per link ({links} links), got {weights} weights")]
    WeightCountMismatch {
        /// Number of links of the robot.
        links: usize,
        /// Number of weights received.
        weights: usize,
    },
    /// The links together are longer than the oscillating part of the body they must cover.
    #[error("the links total {total} m, longer than the oscillating part ({oscillating_length} m)")]
    LinksTooLong {
        /// Sum of the link lengths (m).
        total: f64,
        /// Length of the oscillating part (m).
        oscillating_length: f64,
    },
    /// The oscillating part is longer than the whole body.
    #[error(
        "the oscillating part ({oscillating_length} m) is longer than the body ({body_length} m)"
    )]
    OscillatingPartTooLong {
        /// Length of the oscillating part (m).
        oscillating_length: f64,
        /// Body length (m).
        body_length: f64,
    },
    /// No joint position on the body curve puts a link at its length from the previous joint.
    #[error("link {link} cannot be fitted on the body curve at phase {phase} cycles")]
    LinkNotFitted {
        /// Index of the link, 0 = front.
        link: usize,
        /// Phase of the curve in cycles.
        phase: f64,
    },
    /// A joint would have to turn by half a revolution or more: the tail would fold onto itself.
    #[error(
        "joint {link} would need {angle} rad (beyond +/-pi) in row {row}: the tail folds onto itself"
    )]
    TailFolds {
        /// Index of the joint, 0 = front.
        link: usize,
        /// Row of the gait.
        row: usize,
        /// The angle it would need (rad).
        angle: f64,
    },
    /// A speed or turn level beyond the table.
    #[error("{what} {level} is out of range (the table has {levels})")]
    LevelOutOfRange {
        /// Which kind of level.
        what: &'static str,
        /// The level received.
        level: usize,
        /// Number of levels in the table.
        levels: usize,
    },
    /// An output buffer is shorter than the values to be written.
    #[error("output buffer holds {got} values, {needed} needed")]
    OutputTooShort {
        /// Values to be written.
        needed: usize,
        /// Length of the buffer.
        got: usize,
    },
    /// A deserialised gait table is inconsistent with its own description.
    #[error("corrupt gait table: {reason}")]
    CorruptTable {
        /// What is inconsistent.
        reason: &'static str,
    },
}

/// Checks that `value` is finite.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, FishbodyError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FishbodyError::NonFinite { what, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, FishbodyError> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(FishbodyError::NonPositive { what, value })
    }
}

/// Checks that `value` is finite and within `[min, max]`.
pub(crate) fn in_range(
    what: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, FishbodyError> {
    finite(what, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(FishbodyError::OutOfRange {
            what,
            value,
            min,
            max,
        })
    }
}
