//! The last step of a parameter search: keep its result only if it beats the starting point.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::policy_search::PairedGain;

/// What [`choose_final`] kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalChoice {
    /// The parameters kept: the optimiser's incumbent if adopted, the start otherwise.
    pub point: Vec<f64>,
    /// Whether the incumbent was adopted.
    pub adopted: bool,
    /// The incumbent's paired gain over the start on the confirmation scenarios.
    pub gain: PairedGain,
}

/// Chooses between an optimiser's `incumbent` and its `start`, both played on the same fresh
/// confirmation scenarios (`start_scores[k]` and `incumbent_scores[k]` on scenario `k`): the
/// incumbent is kept only if its paired gain exceeds `z` standard errors
/// ([`PairedGain::exceeds`]), so that a search whose result is noise returns its start.
///
/// The scenarios must be fresh: the incumbent was chosen because it scored well on the search's own
/// scenarios, and re-using them would count its luck as gain.
///
/// # Errors
/// Those of [`PairedGain::new`], and [`RlError::InvalidParameter`](crate::RlError::InvalidParameter)
/// for a negative or non-finite `z`.
pub fn choose_final(
    start: &[f64],
    incumbent: &[f64],
    start_scores: &[f64],
    incumbent_scores: &[f64],
    z: f64,
) -> Result<FinalChoice> {
    crate::error::check_range("z", z, 0.0, f64::MAX, "must be finite and >= 0")?;
    let gain = PairedGain::new(start_scores, incumbent_scores)?;
    let adopted = gain.exceeds(z);
    let point = if adopted { incumbent } else { start }.to_vec();
    Ok(FinalChoice {
        point,
        adopted,
        gain,
    })
}
