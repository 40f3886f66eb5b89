//! An options policy file: the option set, the decision period, the partition and the Takagi-Sugeno
//! rule table, saved and loaded through the workspace's checked format (`rl::checked`).

use std::path::Path;

use fuzzy::SparseActivation;
use polo_sim::World;
use rl::checked::{self, FileKind};
use serde::{Deserialize, Serialize};

use crate::blocker::options::config::OptionsConfig;
use crate::blocker::options::decision::{Choice, DecisionRecord};
use crate::blocker::options::options_brain::OptionsBlocker;
use crate::blocker::options::partition::RulePartition;
use crate::blocker::options::ts_controller::{TsMode, TsOptionController};
use crate::error::StrategyError;
use crate::frame::Vec2;
use crate::game::GameConfig;
use crate::player::BlockerBrain;

/// The kind of an options policy file (the largest rule table, 4^7 rules x 64 options, is 8 MiB; 64
/// MiB bounds what is read).
pub const OPTIONS_POLICY_FILE_KIND: FileKind = FileKind {
    magic: *b"FPOPTPOL",
    version: 1,
    max_len: 64 << 20,
    what: "options blocker policy",
};

/// How far (m) a policy's gate may lie from the game's before the policy is refused.
const GATE_TOLERANCE: f64 = 1e-9;

/// Everything an options blocker driven by a Takagi-Sugeno controller needs to play.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptionsPolicy {
    /// The options, the decision period and the partition.
    pub config: OptionsConfig,
    /// The rule table choosing among the options.
    pub controller: TsOptionController,
    /// Centre of the gate mouth the policy attacks (m, world frame).
    pub gate: Vec2,
}

impl OptionsPolicy {
    /// The policy under `config` whose controller, of `mode`, starts at the interceptor
    /// ([`TsOptionController::interceptor`]), for `game`'s gate.
    ///
    /// # Errors
    /// An invalid `config` or game.
    pub fn interceptor(
        config: OptionsConfig,
        mode: TsMode,
        game: &GameConfig,
    ) -> Result<Self, StrategyError> {
        config.validate()?;
        let rules = RulePartition::new(config.partition)?.rules();
        let controller = TsOptionController::interceptor(mode, rules, config.options.len())?;
        let policy = Self {
            controller,
            gate: game_gate(game)?,
            config,
        };
        policy.validate()?;
        Ok(policy)
    }

    /// Checks the settings, the controller and that the controller fits the partition and the set.
    ///
    /// # Errors
    /// The errors of [`OptionsConfig::validate`] and [`TsOptionController::validate`], a shape mismatch
    /// ([`StrategyError::WrongLength`]) or a non-finite gate.
    pub fn validate(&self) -> Result<(), StrategyError> {
        use crate::blocker::options::chooser::OptionChooser;
        self.config.validate()?;
        self.controller.validate()?;
        let rules = RulePartition::new(self.config.partition)?.rules();
        self.controller
            .check_fit(rules, self.config.options.len())?;
        if !self.gate.is_finite() {
            return Err(StrategyError::non_finite("options policy gate", self.gate));
        }
        Ok(())
    }

    /// [`OptionsPolicy::validate`], then checks that the policy attacks the gate of `game`.
    ///
    /// # Errors
    /// As [`OptionsPolicy::validate`], and [`StrategyError::GateMismatch`].
    pub fn validate_for(&self, game: &GameConfig) -> Result<(), StrategyError> {
        self.validate()?;
        let gate = game_gate(game)?;
        if (self.gate - gate)
            .abs()
            .cmpgt(Vec2::splat(GATE_TOLERANCE))
            .any()
        {
            return Err(StrategyError::GateMismatch {
                policy: self.gate,
                game: gate,
            });
        }
        Ok(())
    }

    /// The blocker playing this policy in `game`.
    ///
    /// # Errors
    /// As [`OptionsPolicy::validate_for`].
    pub fn brain(&self, game: &GameConfig) -> Result<OptionsBlocker, StrategyError> {
        self.validate_for(game)?;
        OptionsBlocker::new(self.config.clone(), Box::new(self.controller.clone()), game)
    }

    /// True when this policy takes, at every decision of `decisions` (a trial an options blocker
    /// played, [`OptionsBlocker::last_trial_decisions`]), the choice recorded there from the features
    /// recorded there.
    ///
    /// The trial of an options blocker is then a function of its choices alone: decisions come every
    /// [`OptionsConfig::decision_steps`] whatever is chosen, the Takagi-Sugeno controller decides from
    /// the features only, and no option draws from the blocker's random stream. So a policy that
    /// replays a trial's decisions (under the same options settings) plays, from the same seed in the
    /// same game, exactly that trial, which a search need not simulate again.
    ///
    /// # Errors
    /// A decision's features the partition refuses, or a controller that does not fit.
    pub fn replays(&self, decisions: &[DecisionRecord]) -> Result<bool, StrategyError> {
        let partition = RulePartition::new(self.config.partition)?;
        for record in decisions {
            let activation = partition.activate(&record.features)?;
            if self.controller.decide(&activation, &self.config.options)? != record.choice {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// [`OptionsPolicy::brain`] boxed, for `polo_lab::evaluation::play_brains` and the main job.
    ///
    /// # Errors
    /// As [`OptionsPolicy::brain`].
    pub fn boxed_brain(&self, game: &GameConfig) -> Result<Box<dyn BlockerBrain>, StrategyError> {
        Ok(Box::new(self.brain(game)?))
    }

    /// One line for people, for example "options policy: 10 options every 10 steps, 4 rules,
    /// preferences; at the rule centres: block 0.45 +0 x3, push x1".
    pub fn summary(&self) -> String {
        let mode = match self.controller.mode() {
            TsMode::Preferences => "preferences",
            TsMode::BlockPoint => "blocking-point standoff and shift",
        };
        let mut line = format!(
            "options policy: {} options every {} steps, {} rules, {mode}",
            self.config.options.len(),
            self.config.decision_steps,
            self.controller.rules()
        );
        if let Ok(choices) = self.rule_centre_choices() {
            let mut counts: Vec<(String, usize)> = Vec::new();
            for choice in choices {
                let name = choice.play.name();
                match counts.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => *count += 1,
                    None => counts.push((name, 1)),
                }
            }
            let listed: Vec<String> = counts.iter().map(|(n, c)| format!("{n} x{c}")).collect();
            line.push_str(&format!("; at the rule centres: {}", listed.join(", ")));
        }
        line
    }

    /// What the policy plays at each rule's centre (where that rule alone fires), rule by rule.
    ///
    /// # Errors
    /// A controller that does not fit the option set.
    pub fn rule_centre_choices(&self) -> Result<Vec<Choice>, StrategyError> {
        (0..self.controller.rules())
            .map(|rule| {
                let mut alone = SparseActivation::new();
                alone.push(rule, 1.0);
                self.controller.decide(&alone, &self.config.options)
            })
            .collect()
    }

    /// The policy as the bytes of an options policy file (checksummed header, then the payload).
    ///
    /// # Errors
    /// An encoding error.
    pub fn to_bytes(&self) -> Result<Vec<u8>, StrategyError> {
        Ok(checked::encode(&OPTIONS_POLICY_FILE_KIND, self)?)
    }

    /// A policy from the bytes of an options policy file, checked.
    ///
    /// # Errors
    /// Typed errors for truncated, corrupt or wrong-version bytes, and for invalid contents.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StrategyError> {
        let policy: Self = checked::decode(&OPTIONS_POLICY_FILE_KIND, bytes)?;
        policy.validate()?;
        Ok(policy)
    }

    /// Writes the policy atomically (temp file + rename) with a checksummed header.
    ///
    /// # Errors
    /// An I/O or encoding error.
    pub fn save(&self, path: &Path) -> Result<(), StrategyError> {
        Ok(checked::write(path, &OPTIONS_POLICY_FILE_KIND, self)?)
    }

    /// Reads a policy written by [`OptionsPolicy::save`] (at most [`OPTIONS_POLICY_FILE_KIND`]'s
    /// size).
    ///
    /// # Errors
    /// Typed errors for missing, too large, truncated, corrupt or wrong-version files and for invalid
    /// contents, each naming the file.
    pub fn load(path: &Path) -> Result<Self, StrategyError> {
        let kind = &OPTIONS_POLICY_FILE_KIND;
        let bytes = checked::read_bounded(path, kind.max_len, kind.what)?;
        Self::from_bytes(&bytes).map_err(|e| e.in_file(path))
    }
}

/// The gate mouth centre of `game`'s tank (m, world frame).
fn game_gate(game: &GameConfig) -> Result<Vec2, StrategyError> {
    Ok(World::new(game.world.clone())?.gate_mouth_center())
}
