//! A learned blocker policy: the greedy action of every joint state plus the settings needed to replay it.

use std::path::Path;

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rl::QTable;
use serde::{Deserialize, Serialize};

use rl::checked::{self, FileKind};

use crate::blocker::heading::{BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig};
use crate::blocker::state::{JOINT_STATES, StateConfig, StateEncoder};
use crate::blocker::support::SupportMode;
use crate::error::StrategyError;
use crate::frame::Vec2;
use crate::game::GameConfig;

/// The kind of a saved policy file (a policy is about 10 kB; 64 MiB bounds what is read).
pub const POLICY_FILE_KIND: FileKind = FileKind {
    magic: *b"FPBLKPOL",
    version: 3,
    max_len: 64 << 20,
    what: "blocker policy",
};

/// Policy files of version 1 (before the support mode), still read: they never push.
const POLICY_FILE_KIND_V1: FileKind = FileKind {
    version: 1,
    ..POLICY_FILE_KIND
};

/// Policy files of version 2 (before the blocking point's lateral shift), still read: they block at
/// the interceptor's point.
const POLICY_FILE_KIND_V2: FileKind = FileKind {
    version: 2,
    ..POLICY_FILE_KIND
};

/// The payload of a version-1 policy file.
#[derive(Deserialize)]
struct PolicyV1 {
    greedy: Vec<Option<u8>>,
    state: StateConfig,
    heading: HeadingActionConfig,
    gate: Vec2,
}

impl From<PolicyV1> for Policy {
    fn from(old: PolicyV1) -> Self {
        Self {
            greedy: old.greedy,
            state: old.state,
            heading: old.heading,
            gate: old.gate,
            support: None,
            block_lateral: 0.0,
        }
    }
}

/// The payload of a version-2 policy file.
#[derive(Deserialize)]
struct PolicyV2 {
    greedy: Vec<Option<u8>>,
    state: StateConfig,
    heading: HeadingActionConfig,
    gate: Vec2,
    support: Option<SupportMode>,
}

impl From<PolicyV2> for Policy {
    fn from(old: PolicyV2) -> Self {
        Self {
            greedy: old.greedy,
            state: old.state,
            heading: old.heading,
            gate: old.gate,
            support: old.support,
            block_lateral: 0.0,
        }
    }
}

/// Decodes a policy payload of the current version, or of versions 1 and 2.
fn decode_any_version(bytes: &[u8]) -> Result<Policy, StrategyError> {
    match checked::decode::<Policy>(&POLICY_FILE_KIND, bytes) {
        Err(rl::RlError::WrongVersion { found: 1, .. }) => {
            Ok(checked::decode::<PolicyV1>(&POLICY_FILE_KIND_V1, bytes)?.into())
        }
        Err(rl::RlError::WrongVersion { found: 2, .. }) => {
            Ok(checked::decode::<PolicyV2>(&POLICY_FILE_KIND_V2, bytes)?.into())
        }
        other => Ok(other?),
    }
}

/// Largest lateral shift (m) of the blocking point a policy may hold: more than two body lengths
/// from the defender's path is no longer blocking it.
pub const MAX_BLOCK_LATERAL: f64 = 1.0;

/// How far (m) a policy's gate may lie from the game's before the policy is refused.
const GATE_TOLERANCE: f64 = 1e-9;

/// How the learned table becomes the controller's rules (end of the paper's section IV-B).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum RuleBuilding {
    /// The paper's: every visited state gets its greedy action.
    #[default]
    Greedy,
    /// A visited state departs from FORWARD only where the evidence says so: its greedy action `a` was
    /// tried at least `min_visits` times, FORWARD too, and `Q(s, a) - Q(s, FORWARD) > margin`; otherwise
    /// its rule is FORWARD. With `ActionReference::BlockingPoint` FORWARD is the hand-coded interceptor,
    /// so noise in rarely visited states cannot pull the controller away from it.
    Conservative {
        /// Visits both the greedy action and FORWARD need, >= 1.
        min_visits: u64,
        /// Value gap (reward units) the greedy action must beat FORWARD by, >= 0.
        margin: f64,
    },
}

impl std::str::FromStr for RuleBuilding {
    type Err = StrategyError;

    /// `greedy`, or `conservative:MIN_VISITS:MARGIN` (checked).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let bad = || StrategyError::UnknownChoice {
            what: "rules",
            given: text.to_owned(),
            expected: "greedy or conservative:MIN_VISITS:MARGIN",
        };
        let text = text.trim();
        if text.eq_ignore_ascii_case("greedy") {
            return Ok(Self::Greedy);
        }
        let mut parts = text.split(':');
        let (Some(kind), Some(visits), Some(margin), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            return Err(bad());
        };
        if !kind.eq_ignore_ascii_case("conservative") {
            return Err(bad());
        }
        let rules = Self::Conservative {
            min_visits: visits.trim().parse().map_err(|_| bad())?,
            margin: margin.trim().parse().map_err(|_| bad())?,
        };
        rules.validate()?;
        Ok(rules)
    }
}

impl RuleBuilding {
    /// Checks the thresholds.
    pub fn validate(&self) -> Result<(), StrategyError> {
        if let Self::Conservative { min_visits, margin } = *self {
            if min_visits == 0 {
                return Err(StrategyError::ZeroCount { name: "min_visits" });
            }
            if !(margin.is_finite() && margin >= 0.0) {
                return Err(StrategyError::parameter(
                    "margin",
                    margin,
                    "finite and >= 0",
                ));
            }
        }
        Ok(())
    }

    /// The rule of one state of `q`: `None` for a state never visited.
    pub fn rule(&self, q: &QTable, state: usize) -> Result<Option<u8>, StrategyError> {
        if q.state_visits(state)? == 0 {
            return Ok(None);
        }
        let greedy = q.greedy(state)?;
        let forward = HeadingAction::Forward.index();
        let action = match *self {
            Self::Greedy => greedy,
            Self::Conservative { min_visits, margin } => {
                let tried = q.visits(state, greedy)? >= min_visits
                    && q.visits(state, forward)? >= min_visits;
                let gap = q.get(state, greedy)? - q.get(state, forward)?;
                if greedy != forward && tried && gap > margin {
                    greedy
                } else {
                    forward
                }
            }
        };
        Ok(Some(action as u8))
    }
}

/// What a blocker learned, ready to drive the Mamdani controller (see
/// [`BlockerController`](crate::blocker::BlockerController)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Policy {
    /// Greedy action (0..5, see [`HeadingAction`]) of each of the 5184
    /// joint states; `None` for states never visited while learning (no rule).
    pub greedy: Vec<Option<u8>>,
    /// The state encoding the table was learned with.
    pub state: StateConfig,
    /// How heading changes become gait commands.
    pub heading: HeadingActionConfig,
    /// Centre of the gate the offence attacks (m, world frame): the disk frame's x axis points at it.
    pub gate: Vec2,
    /// The learned support mode (push the disk while the defender is far from it), or `None`: the
    /// blocker always blocks.
    pub support: Option<SupportMode>,
    /// Shift (m) of the point the heading actions turn from, perpendicular to the defender's heading
    /// toward the side the disk is on (negative: away from it), chosen by `polo-lab`'s policy
    /// selection. 0: the interceptor's blocking point. Used with
    /// [`ActionReference::BlockingPoint`](crate::blocker::ActionReference::BlockingPoint) only.
    pub block_lateral: f64,
}

impl Policy {
    /// Checks the table's length and actions and the settings (state encoding and heading actions).
    pub fn validate(&self) -> Result<(), StrategyError> {
        if self.greedy.len() != JOINT_STATES {
            return Err(StrategyError::WrongLength {
                what: "the policy's greedy table",
                got: self.greedy.len(),
                expected: JOINT_STATES,
            });
        }
        if let Some(a) = self
            .greedy
            .iter()
            .flatten()
            .find(|&&a| usize::from(a) >= BLOCKER_ACTIONS)
        {
            return Err(StrategyError::ActionOutOfRange {
                what: "policy action",
                action: usize::from(*a),
                count: BLOCKER_ACTIONS,
            });
        }
        if !self.gate.is_finite() {
            return Err(StrategyError::non_finite("policy gate", self.gate));
        }
        StateEncoder::new(self.state.clone())?;
        if let Some(support) = &self.support {
            support.validate()?;
        }
        if !(self.block_lateral.is_finite() && self.block_lateral.abs() <= MAX_BLOCK_LATERAL) {
            return Err(StrategyError::parameter(
                "policy block_lateral",
                self.block_lateral,
                "finite and at most 1 m in magnitude",
            ));
        }
        self.heading.validate()
    }

    /// [`Policy::validate`], then checks that the policy was learned for the tank and gate of `game`:
    /// a policy learned with another tank length or a mirrored gate would steer against the wrong goal.
    pub fn validate_for(&self, game: &GameConfig) -> Result<(), StrategyError> {
        self.validate()?;
        let gate = crate::gate::gate_centre(game);
        if !(self.gate - gate)
            .abs()
            .cmple(Vec2::splat(GATE_TOLERANCE))
            .all()
        {
            return Err(StrategyError::GateMismatch {
                policy: self.gate,
                game: gate,
            });
        }
        if let Some(support) = &self.support {
            support.validate_for(game)?;
        }
        Ok(())
    }

    /// Number of states that have a rule.
    pub fn rules(&self) -> usize {
        self.greedy.iter().flatten().count()
    }

    /// The rules of a learned table, one per visited state, built by `rules`.
    pub fn from_table(
        q: &QTable,
        rules: RuleBuilding,
        state: StateConfig,
        heading: HeadingActionConfig,
        gate: Vec2,
    ) -> Result<Self, StrategyError> {
        rules.validate()?;
        if q.states() != JOINT_STATES || q.actions() != BLOCKER_ACTIONS {
            return Err(StrategyError::TableShape {
                states: q.states(),
                actions: q.actions(),
                expected_states: JOINT_STATES,
                expected_actions: BLOCKER_ACTIONS,
            });
        }
        let greedy = (0..JOINT_STATES)
            .map(|s| rules.rule(q, s))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            greedy,
            state,
            heading,
            gate,
            support: None,
            block_lateral: 0.0,
        })
    }

    /// One line for people: the rule count, the rules departing from FORWARD, the support mode and the
    /// blocking point's shift, for example "5184 rules, 0 departing from FORWARD, pushes beyond 0.8 m,
    /// blocks 0.1 m toward the disk's side".
    pub fn summary(&self) -> String {
        let support = self.support.map_or_else(
            || "never pushes".to_owned(),
            |s| format!("pushes beyond {} m", s.beyond),
        );
        let shift = if self.block_lateral == 0.0 {
            String::new()
        } else {
            format!(", blocks {} m toward the disk's side", self.block_lateral)
        };
        format!(
            "{} rules, {} departing from FORWARD, {support}{shift}",
            self.rules(),
            self.departures()
        )
    }

    /// Which learner made what this policy plays, in words, as the main job's first line says it.
    ///
    /// A policy file of the Q-learner holds its learned rules and what the end-of-training selection
    /// added from its hand-listed candidates (a support distance, a lateral shift of the blocking point).
    /// Rules that all say FORWARD are the interceptor's: nothing learned is played then, and a support mode
    /// or shift is a *selected* hand-written candidate, never a learned one.
    pub fn made_by(&self) -> String {
        let hand_listed = self.support.is_some() || self.block_lateral != 0.0;
        match (self.departures(), hand_listed) {
            (0, false) => {
                "the hand-coded interceptor: the Q-learner kept no rule departing from FORWARD"
                    .to_owned()
            }
            (0, true) => format!(
                "selected, not learned: a hand-listed candidate of the end-of-training selection (FORWARD everywhere, {}); the Q-learner kept no rule",
                self.hand_listed_part()
            ),
            (n, false) => format!("learned: Q-learning kept {n} rules departing from FORWARD"),
            (n, true) => format!(
                "learned and selected: Q-learning kept {n} rules departing from FORWARD, with the hand-listed {} chosen by the end-of-training selection",
                self.hand_listed_part()
            ),
        }
    }

    fn hand_listed_part(&self) -> String {
        let mut parts = Vec::new();
        if let Some(s) = self.support {
            parts.push(format!("pushes beyond {} m", s.beyond));
        }
        if self.block_lateral != 0.0 {
            parts.push(format!(
                "blocks {} m toward the disk's side",
                self.block_lateral
            ));
        }
        parts.join(", ")
    }

    /// Number of rules whose action is not FORWARD.
    pub fn departures(&self) -> usize {
        let forward = HeadingAction::Forward.index() as u8;
        self.greedy
            .iter()
            .flatten()
            .filter(|&&a| a != forward)
            .count()
    }

    /// Control: the same settings with FORWARD in every one of the 5184 states, no support mode and the
    /// interceptor's blocking point: nothing learned is left, so this is the hand-coded interceptor
    /// through the same controller.
    pub fn forward_everywhere(&self) -> Self {
        Self {
            greedy: vec![Some(HeadingAction::Forward.index() as u8); JOINT_STATES],
            support: None,
            block_lateral: 0.0,
            ..self.clone()
        }
    }

    /// Control: the same rules with their actions permuted among them (Fisher-Yates, seeded), so the
    /// action frequencies are the learned ones but their placement is random; no support mode, the
    /// interceptor's blocking point.
    pub fn shuffled(&self, seed: u64) -> Self {
        let mut actions: Vec<u8> = self.greedy.iter().flatten().copied().collect();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        for i in (1..actions.len()).rev() {
            actions.swap(i, rng.random_range(0..=i));
        }
        let mut next = actions.into_iter();
        let greedy = self
            .greedy
            .iter()
            .map(|rule| rule.and_then(|_| next.next()))
            .collect();
        Self {
            greedy,
            support: None,
            block_lateral: 0.0,
            ..self.clone()
        }
    }

    /// The policy as the bytes of a policy file (checksummed header, then the payload).
    pub fn to_bytes(&self) -> Result<Vec<u8>, StrategyError> {
        Ok(checked::encode(&POLICY_FILE_KIND, self)?)
    }

    /// A policy from the bytes of a policy file, checked as [`Policy::load`] checks a file.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, StrategyError> {
        let policy = decode_any_version(bytes)?;
        policy.validate()?;
        Ok(policy)
    }

    /// Writes the policy atomically (temp file + rename) with a checksummed header.
    pub fn save(&self, path: &Path) -> Result<(), StrategyError> {
        Ok(checked::write(path, &POLICY_FILE_KIND, self)?)
    }

    /// Reads a policy written by [`Policy::save`] (at most [`POLICY_FILE_KIND`]'s size); typed errors
    /// for missing, too large, truncated, corrupt or wrong-version files and for invalid contents,
    /// each naming the file.
    pub fn load(path: &Path) -> Result<Self, StrategyError> {
        let bytes = checked::read_bounded(path, POLICY_FILE_KIND.max_len, POLICY_FILE_KIND.what)?;
        let policy = decode_any_version(&bytes).map_err(|e| e.in_file(path))?;
        policy.validate().map_err(|e| e.in_file(path))?;
        Ok(policy)
    }

    /// [`Policy::load`], then [`Policy::validate_for`] `game`: the policy can drive the blocker of
    /// that game.
    pub fn load_for(path: &Path, game: &GameConfig) -> Result<Self, StrategyError> {
        let policy = Self::load(path)?;
        policy.validate_for(game).map_err(|e| e.in_file(path))?;
        Ok(policy)
    }
}
