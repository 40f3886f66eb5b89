//! Which options blocker plays, named the way [`BlockerKind`](crate::blocker::BlockerKind) names the
//! other blockers, so a command line or the main job can pick one.

use std::str::FromStr;

use crate::blocker::options::chooser::FixedOption;
use crate::blocker::options::config::OptionsConfig;
use crate::blocker::options::options_brain::OptionsBlocker;
use crate::blocker::options::options_policy::OptionsPolicy;
use crate::error::StrategyError;
use crate::game::GameConfig;
use crate::player::BlockerBrain;

/// An options blocker to play.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OptionsKind {
    /// Always the option at this index of the default option set (`option:N`; `option:0` is the
    /// interceptor).
    Fixed(usize),
    /// The Takagi-Sugeno controller of an [`OptionsPolicy`] (`options-policy`).
    Policy,
}

impl OptionsKind {
    /// Whether this kind plays an options policy (and so needs one).
    pub fn needs_policy(self) -> bool {
        self == Self::Policy
    }

    /// The name `FromStr` parses.
    pub fn name(self) -> String {
        match self {
            Self::Fixed(index) => format!("option:{index}"),
            Self::Policy => "options-policy".to_owned(),
        }
    }

    /// A fresh brain of this kind for `game`; [`OptionsKind::Policy`] plays `policy`.
    ///
    /// # Errors
    /// [`StrategyError::PolicyMissing`] without a policy for [`OptionsKind::Policy`], an option index
    /// outside the default set, and the errors of [`OptionsPolicy::brain`].
    pub fn brain(
        self,
        policy: Option<&OptionsPolicy>,
        game: &GameConfig,
    ) -> Result<Box<dyn BlockerBrain>, StrategyError> {
        match self {
            Self::Fixed(index) => Ok(Box::new(OptionsBlocker::new(
                OptionsConfig::default(),
                Box::new(FixedOption(index)),
                game,
            )?)),
            Self::Policy => policy
                .ok_or(StrategyError::PolicyMissing {
                    kind: "options-policy",
                })?
                .boxed_brain(game),
        }
    }
}

impl std::fmt::Display for OptionsKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

impl FromStr for OptionsKind {
    type Err = StrategyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let text = s.trim().to_ascii_lowercase();
        let bad = || StrategyError::UnknownChoice {
            what: "options blocker",
            given: s.trim().to_owned(),
            expected: "option:N (an index of the default option set) or options-policy",
        };
        if text == "options-policy" {
            return Ok(Self::Policy);
        }
        let index = text
            .strip_prefix("option:")
            .and_then(|n| n.trim().parse::<usize>().ok())
            .ok_or_else(bad)?;
        Ok(Self::Fixed(index))
    }
}
