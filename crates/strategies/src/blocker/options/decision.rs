//! One decision of an options blocker, as an SMDP learner needs it.

use crate::blocker::options::features::OptionFeatures;
use crate::blocker::options::option::BlockerOption;

/// What an option chooser decided: the option's index in the set and the behaviour played.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// Index of the option in the [`OptionSet`](super::OptionSet).
    pub option: usize,
    /// The behaviour played until the next decision: the set's option, or for a continuous controller
    /// the interceptor's BLOCK with the controller's own standoff and shift.
    pub play: BlockerOption,
}

/// One decision of a trial: when it was taken, from what, what it chose and how long it ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecisionRecord {
    /// Control steps played in the trial before the decision (0 for the first).
    pub step: u32,
    /// The features the decision was taken from.
    pub features: OptionFeatures,
    /// What was chosen.
    pub choice: Choice,
    /// Control steps the decision ran (the hold, or fewer when the trial ended first).
    pub duration: u32,
}
