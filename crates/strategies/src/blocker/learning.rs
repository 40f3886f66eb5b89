//! The learning blocker: encodes each observation, lets the learner choose (Boltzmann, eq. 7), holds the
//! decision, computes its own reward from the true states and learns.
//!
//! How a held decision becomes a transition is [`Credit`]:
//! - [`Credit::Decision`]: the rewards of the hold are summed and gamma discounts once per decision (a
//!   decision is one step of the MDP);
//! - [`Credit::SemiMarkov`]: gamma is per control step; the hold's rewards are discounted step by step
//!   and the learner bootstraps with `gamma^k` after `k` steps (`rl::HoldReturn`).
//!
//! Either way the approach shaping is added per transition as `d Phi(s') - Phi(s)` with the transition's
//! own bootstrap discount `d`, and the transitions pass through an `rl::NStepBuffer` (n = 1: unchanged).

use std::str::FromStr;

use fuzzy::SparseActivation;
use polo_sim::{FishCommand, Observation};
use rand::rngs::Xoshiro256PlusPlus;
use rl::{Action, Activation, HoldReturn, Learner, NStepBuffer, Transition, potential_shaping};
use serde::{Deserialize, Serialize};

use crate::blocker::brains::{Hold, command_toward_shifted, observation_inputs};
use crate::blocker::heading::{BLOCKER_ACTIONS, HeadingAction, HeadingActionConfig};
use crate::blocker::policy::RuleBuilding;
use crate::blocker::state::StateEncoder;
use crate::blocker::support::{SupportMode, Supporter};
use crate::error::StrategyError;
use crate::frame::Vec2;
use crate::player::{BlockerBrain, StepFeedback, TrialEnd};
use crate::reward::{RewardConfig, RewardTracker};

/// Which learning rule the learning blocker uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Variant {
    /// The paper's variant: crisp Q-learning (eq. 6) on the most-activated joint state; the executed
    /// heading change is the chosen action's.
    #[default]
    Paper,
    /// Fuzzy Q-learning over all active joint states (Glorennec & Jouffe): each active state picks a local
    /// action; the executed heading change is their activation-weighted mean.
    FuzzyQ,
}

impl Variant {
    /// Lower-case name: `"paper"` or `"fuzzyq"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::FuzzyQ => "fuzzyq",
        }
    }
}

impl FromStr for Variant {
    type Err = StrategyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "paper" | "crisp" => Ok(Self::Paper),
            "fuzzyq" | "fuzzy-q" | "fuzzy" => Ok(Self::FuzzyQ),
            other => Err(StrategyError::UnknownChoice {
                what: "learning variant",
                given: other.to_owned(),
                expected: "paper or fuzzyq",
            }),
        }
    }
}

/// How the rewards of a held decision are credited (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Credit {
    /// One MDP step per decision: rewards summed over the hold, gamma applied once per decision.
    #[default]
    Decision,
    /// Semi-Markov: gamma per control step, rewards discounted within the hold, bootstrap `gamma^k`.
    SemiMarkov,
}

impl Credit {
    /// Lower-case name, as parsed by `FromStr`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Decision => "decision",
            Self::SemiMarkov => "smdp",
        }
    }
}

impl FromStr for Credit {
    type Err = StrategyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "decision" => Ok(Self::Decision),
            "smdp" | "semi-markov" => Ok(Self::SemiMarkov),
            other => Err(StrategyError::UnknownChoice {
                what: "credit",
                given: other.to_owned(),
                expected: "decision or smdp",
            }),
        }
    }
}

/// What a learning brain needs besides the learner and the encoder.
#[derive(Clone, Debug, PartialEq)]
pub struct LearningSetup {
    /// How heading changes become gait commands (and how long a decision is held).
    pub heading: HeadingActionConfig,
    /// Centre of the gate the offence attacks (m, world frame).
    pub gate: Vec2,
    /// Crisp (paper) or fuzzy Q-learning.
    pub variant: Variant,
    /// How a held decision is credited.
    pub credit: Credit,
    /// Decisions per return (1 = one-step).
    pub n_step: usize,
    /// The reward.
    pub reward: RewardConfig,
    /// When set, an exploiting decision (the learner chose its greedy action) plays the action these
    /// rules give the state instead (crisp variant only), so training plays the controller that rule
    /// building will make. Exploratory decisions, and decisions in a state not visited yet (which has
    /// no rule), play as drawn. `None`: the paper's behaviour.
    pub act_through: Option<RuleBuilding>,
    /// The support mode training plays (see [`crate::blocker::support`]), `None`: never push. While
    /// the blocker pushes it makes no decisions and learns nothing: the decision held when a push
    /// starts ends there, bootstrapping from the state the push starts in.
    pub support: Option<SupportMode>,
    /// Shift (m) of the blocking point toward the disk's side
    /// ([`crate::blocker::Policy::block_lateral`]) the heading actions turn from; 0: the
    /// interceptor's point.
    pub block_lateral: f64,
}

/// The rewards one trial gave the learner.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrialRewards {
    /// Everything the learner received: the reward terms plus the approach shaping.
    pub total: f64,
    /// The paper's four terms only (Fig. 14 without shaping).
    pub paper: f64,
}

/// A decision being held: its state, action, heading change, and the reward gathered so far.
struct Decision {
    state: Activation,
    action: Action,
    change: f64,
    reward: HoldReturn,
    start_potential: f64,
}

/// The learning blocker; it borrows the learner for one trial.
pub struct LearningBlocker<'a> {
    learner: &'a mut Learner,
    encoder: &'a StateEncoder,
    setup: &'a LearningSetup,
    rewards: RewardTracker,
    returns: NStepBuffer,
    scratch: SparseActivation,
    hold: Hold<Decision>,
    supporter: Option<Supporter>,
    current: TrialRewards,
    last: TrialRewards,
}

impl<'a> LearningBlocker<'a> {
    /// A learning blocker for one trial.
    ///
    /// # Errors
    /// `n_step == 0`, or invalid heading or reward settings.
    pub fn new(
        learner: &'a mut Learner,
        encoder: &'a StateEncoder,
        setup: &'a LearningSetup,
    ) -> Result<Self, StrategyError> {
        setup.heading.validate()?;
        setup.reward.validate()?;
        let supporter = setup
            .support
            .as_ref()
            .map(|mode| Supporter::new(mode, setup.gate))
            .transpose()?;
        Ok(Self {
            learner,
            encoder,
            setup,
            rewards: RewardTracker::new(setup.reward.clone()),
            returns: NStepBuffer::new(setup.n_step)?,
            scratch: SparseActivation::new(),
            hold: Hold::default(),
            supporter,
            current: TrialRewards::default(),
            last: TrialRewards::default(),
        })
    }

    /// The rewards of the last finished trial.
    pub fn last_trial_rewards(&self) -> TrialRewards {
        self.last
    }

    fn activation(&mut self, obs: &Observation) -> Result<Activation, StrategyError> {
        let inputs = observation_inputs(self.encoder, obs, self.setup.gate)?;
        self.encoder.activate_into(&inputs, &mut self.scratch);
        match self.setup.variant {
            Variant::Paper => {
                let (state, _) = self.scratch.argmax().ok_or(StrategyError::Internal(
                    "a finite blocker state activates no cell",
                ))?;
                Ok(Activation::crisp(state))
            }
            Variant::FuzzyQ => Ok(Activation::fuzzy(self.scratch.iter().collect())?),
        }
    }

    fn decide(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<Decision, StrategyError> {
        let state = self.activation(obs)?;
        let chosen = self.learner.act(&state, rng)?;
        let action = self.through_rules(&state, chosen)?;
        let weights = action.action_weights(&state, BLOCKER_ACTIONS)?;
        let change = HeadingAction::ALL
            .iter()
            .zip(&weights)
            .map(|(a, w)| w * a.heading_change())
            .sum();
        Ok(Decision {
            state,
            action,
            change,
            reward: HoldReturn::new(),
            start_potential: 0.0,
        })
    }

    /// The action played for `chosen`: itself, or with [`LearningSetup::act_through`] and a greedy
    /// choice, the rule of the state.
    fn through_rules(&self, state: &Activation, chosen: Action) -> Result<Action, StrategyError> {
        let (Some(rules), Action::Crisp(a)) = (self.setup.act_through, &chosen) else {
            return Ok(chosen);
        };
        let s = state.most_activated();
        let table = self.learner.q_table();
        if *a != table.greedy(s)? {
            return Ok(chosen);
        }
        let rule = rules.rule(table, s)?;
        Ok(Action::Crisp(rule.map_or(*a, usize::from)))
    }

    /// The discount of one control step inside a hold: gamma itself when credit is semi-Markov, 1 when
    /// the decision is one MDP step.
    fn step_discount(&self) -> f64 {
        match self.setup.credit {
            Credit::Decision => 1.0,
            Credit::SemiMarkov => self.learner.gamma_now(),
        }
    }

    /// The transition's duration as the learner counts it: 1 per decision, or the steps held.
    fn duration(&self, decision: &Decision) -> u32 {
        match self.setup.credit {
            Credit::Decision => 1,
            Credit::SemiMarkov => decision.reward.steps().max(1),
        }
    }

    /// Whether the support mode pushes at `obs` (the next step's observation).
    fn pushes_at(&self, obs: &Observation) -> bool {
        self.supporter.as_ref().is_some_and(|s| s.pushes(obs))
    }

    /// Learns from a decision whose hold ended at `step`: at its full length, at the trial's end,
    /// or `interrupted` by a push (the n-step returns then end there too, bootstrapping).
    fn close_decision(
        &mut self,
        decision: Decision,
        step: &StepFeedback<'_>,
        interrupted: bool,
    ) -> Result<(), StrategyError> {
        let terminal = step.end == Some(TrialEnd::Goal);
        let next_state = self.activation(&step.after.observed)?;
        let gamma = self.learner.gamma_now();
        let duration = self.duration(&decision);
        let discount = rl::discount_over(gamma, duration)?;
        let shaping = potential_shaping(
            discount,
            decision.start_potential,
            self.rewards.potential(step.after),
            terminal,
        )?;
        self.current.total += shaping;
        let reward = decision.reward.reward() + shaping;
        if let Some(t) = self.returns.push(
            decision.state,
            decision.action,
            reward,
            duration,
            &next_state,
            gamma,
        )? {
            self.learn(&t)?;
        }
        if step.end.is_some() || interrupted {
            for t in self.returns.flush(&next_state, terminal, gamma)? {
                self.learn(&t)?;
            }
        }
        Ok(())
    }

    fn learn(&mut self, t: &Transition) -> Result<(), StrategyError> {
        self.learner.learn(t)?;
        Ok(())
    }
}

impl BlockerBrain for LearningBlocker<'_> {
    fn act(
        &mut self,
        obs: &Observation,
        rng: &mut Xoshiro256PlusPlus,
    ) -> Result<FishCommand, StrategyError> {
        if let Some(push) = Supporter::push_of(&mut self.supporter, obs)? {
            // `feedback` ends the held decision before a push; nothing is held here.
            self.hold = Hold::default();
            return Ok(push);
        }
        if self.hold.is_empty() {
            let decision = self.decide(obs, rng)?;
            self.hold.start(decision);
        }
        let change = self.hold.current().map_or(0.0, |d| d.change);
        Ok(command_toward_shifted(
            &self.setup.heading,
            obs,
            change,
            self.setup.block_lateral,
        ))
    }

    fn feedback(&mut self, step: &StepFeedback<'_>) -> Result<(), StrategyError> {
        let terms = self.rewards.step(step.before, step.after, step.outcome);
        self.current.total += terms.total();
        self.current.paper += terms.paper_total();
        let gamma = self.step_discount();
        let first_step = self.hold.steps() == 0;
        let start_potential = first_step.then(|| self.rewards.potential(step.before));
        let Some(decision) = self.hold.current_mut() else {
            return Ok(());
        };
        if let Some(p) = start_potential {
            decision.start_potential = p;
        }
        decision.reward.push(terms.total(), gamma)?;
        let interrupted = step.end.is_none() && self.pushes_at(&step.after.observed);
        if let Some(decision) = self.hold.count_step(
            self.setup.heading.hold_steps,
            step.end.is_some() || interrupted,
        ) {
            self.close_decision(decision, step, interrupted)?;
        }
        Ok(())
    }

    fn end_trial(&mut self) {
        self.hold = Hold::default();
        self.returns.clear();
        self.rewards.reset();
        if let Some(supporter) = &mut self.supporter {
            supporter.reset();
        }
        self.last = std::mem::take(&mut self.current);
        self.learner.end_episode();
    }
}
