//! `rl`: seeded, deterministic reinforcement learning: tabular learners and generic learners over
//! features and parameters.
//!
//! - State activations: a crisp index or a sparse fuzzy list of `(index, weight)` summing to 1
//!   ([`Activation`]); the crate knows nothing of where the weights come from.
//! - Tables: [`QTable`] (states x actions, with visit counts) and [`VTable`].
//! - Update rules: TD(0) ([`td0_update`], paper eq. 5), Q-learning ([`q_learning_update`], eq. 6),
//!   SARSA(0), expected SARSA, double Q-learning, and fuzzy Q-learning after Glorennec & Jouffe
//!   ([`fuzzy_q_update`]).
//! - Longer credit assignment: semi-Markov decisions held for several steps ([`HoldReturn`],
//!   [`Transition::with_duration`], bootstrap with `gamma^k`), n-step returns ([`NStepBuffer`]) and
//!   Watkins's Q(lambda) with replacing eligibility traces ([`Traces::Watkins`]).
//! - Direct policy search on shared scenarios: [`select_paired`] picks among candidate policies by
//!   their paired gain over a reference, with a significance margin (PEGASUS-style common seeds).
//! - Potential-based shaping `F = gamma Phi(s') - Phi(s)` ([`potential_shaping`]).
//! - Action selection: greedy (ties to the lowest index), epsilon-greedy, Boltzmann (eq. 7, computed
//!   stably), all drawing from a caller-supplied `&mut R where R: Rng + ?Sized`.
//! - [`Schedule`]s for alpha, gamma, temperature and epsilon, serde-configurable.
//! - A [`Learner`] tying them together, and [`persist`] to save and load it in the checked, atomic
//!   file format of [`checked`] (also used by `strategies` for policies and checkpoints).
//! - A textbook environment to try them on: Sutton & Barto's [`CliffWalking`] (Example 6.6).
//! - Generic learners over continuous features and parameters, with no knowledge of the game:
//!   a [`TileCoder`] (Sutton & Barto section 9.5.4), SMDP Sarsa(lambda) with linear features over
//!   options ([`LinearSarsa`], truncation bootstrapped as [`OptionEnd::Truncated`]), and ask/tell
//!   black-box optimisers over a [`ParameterBox`] ([`Cem`], the noisy cross-entropy method;
//!   [`RandomSearch`], its baseline) with [`Budget`]s in trial-equivalents, a paired
//!   [`choose_final`], [`Race`]s on shared scenarios, an [`Intensifier`] (local search against an incumbent whose
//!   record grows) and the [`control_variate`] estimator.
//!
//! Same seed, same inputs, same bits: nothing here reads a clock, the OS entropy, or a hash map order.
//!
//! # Example
//! A two-state chain: action 1 in state 0 reaches the goal (reward 1, terminal), action 0 stays put.
//!
//! ```
//! use rand::SeedableRng;
//! use rand::rngs::Xoshiro256PlusPlus;
//! use rl::{Activation, Action, Exploration, Learner, LearnerConfig, Schedule, Transition};
//!
//! let config = LearnerConfig {
//!     states: 2,
//!     actions: 2,
//!     exploration: Exploration::EpsilonGreedy { epsilon: Schedule::constant(0.3) },
//!     alpha: Schedule::constant(0.5),
//!     gamma: Schedule::constant(0.9),
//!     ..LearnerConfig::default()
//! };
//! let mut learner = Learner::new(config)?;
//! let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
//! let start = Activation::crisp(0);
//! for _ in 0..200 {
//!     let action = learner.act(&start, &mut rng)?;
//!     let goal = action == Action::Crisp(1);
//!     let next = Activation::crisp(if goal { 1 } else { 0 });
//!     let reward = if goal { 1.0 } else { 0.0 };
//!     learner.learn(&Transition::new(start.clone(), action, reward, next, goal))?;
//!     if goal {
//!         learner.end_episode();
//!     }
//! }
//! assert_eq!(learner.greedy_action(&start)?, 1);
//! assert!((learner.q_table().get(0, 1)? - 1.0).abs() < 1e-6);
//!
//! // A fuzzy observation: the paper's crisp variant learns on the most-activated state.
//! let fuzzy = Activation::fuzzy(vec![(0, 0.7), (1, 0.3)])?;
//! assert_eq!(fuzzy.most_activated(), 0);
//! assert_eq!(learner.greedy_action(&fuzzy)?, 1);
//! # Ok::<(), rl::RlError>(())
//! ```
//!
//! # The paper's blocker: crisp and fuzzy variants
//! Both take the same fuzzy activation (5184 product rules, 5 heading actions). The crisp variant
//! ([`Algorithm::QLearning`], the paper's eq. 6) acts and learns on the most-activated state; fuzzy
//! Q-learning ([`Algorithm::FuzzyQ`]) gives every active state its own local action and credits each
//! with its weight.
//!
//! ```
//! use rand::SeedableRng;
//! use rand::rngs::Xoshiro256PlusPlus;
//! use rl::{Action, Activation, Algorithm, Learner, LearnerConfig, Transition};
//!
//! let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
//! let x = Activation::fuzzy(vec![(17, 0.6), (18, 0.3), (89, 0.1)])?;
//! let next = Activation::fuzzy(vec![(18, 0.8), (19, 0.2)])?;
//!
//! let mut paper = Learner::new(LearnerConfig::default())?;
//! let action = paper.act(&x, &mut rng)?; // Action::Crisp(a), chosen in state 17
//! paper.learn(&Transition::new(x.clone(), action, 1.0, next.clone(), false))?;
//! assert!(paper.q_table().total_visits() == 1);
//!
//! let config = LearnerConfig { algorithm: Algorithm::FuzzyQ, ..LearnerConfig::default() };
//! let mut fuzzy = Learner::new(config)?;
//! let action = fuzzy.act(&x, &mut rng)?; // Action::Local(u): u[k] chosen by the k-th active state
//! assert!(matches!(&action, Action::Local(u) if u.len() == 3));
//! let executed = action.dominant(&x, 5)?; // one discrete action: the weighted vote
//! let blend = action.action_weights(&x, 5)?; // or blend continuous outputs with these weights
//! assert!(executed < 5 && (blend.iter().sum::<f64>() - 1.0).abs() < 1e-12);
//! fuzzy.learn(&Transition::new(x, action, 1.0, next, false))?;
//! assert!(fuzzy.q_table().total_visits() == 3);
//! # Ok::<(), rl::RlError>(())
//! ```
#![warn(missing_docs)]

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

mod action;
mod activation;
mod budget;
mod cem;
pub mod checked;
mod cliff_walking;
mod control_variate;
mod double_q;
mod error;
mod exploration;
mod final_choice;
mod fuzzy_q;
mod gaussian;
mod intensify;
mod learner;
mod learner_config;
mod linear_sarsa;
mod n_step;
mod optimiser;
mod parameter_box;
pub mod persist;
pub mod policy_search;
mod q_learning;
mod q_table;
mod race;
mod random_search;
mod sarsa;
mod schedule;
pub mod selection;
mod semi_markov;
mod shaping;
mod stats;
mod td0;
mod tile_coding;
mod traces;
mod transition;
mod v_table;

pub use action::Action;
pub use activation::{Activation, ActivationIter, FuzzyActivation, WEIGHT_SUM_TOLERANCE};
pub use budget::{Budget, BudgetPoint, trial_equivalents};
pub use cem::{Cem, CemConfig};
pub use cliff_walking::{CliffWalking, GridStep};
pub use control_variate::{ControlVariateEstimate, control_variate};
pub use double_q::double_q_update;
pub use error::{Result, RlError};
pub use exploration::Exploration;
pub use final_choice::{FinalChoice, choose_final};
pub use fuzzy_q::{fuzzy_q_td_error, fuzzy_q_update, fuzzy_q_value, fuzzy_state_value};
pub use gaussian::standard_normal;
pub use intensify::{Intensifier, IntensifyConfig, Player, Proposal, Request, Verdict};
pub use learner::Learner;
pub use learner_config::{Algorithm, LearnerConfig, Traces};
pub use linear_sarsa::{
    LINEAR_SARSA_FILE, LinearSarsa, LinearSarsaConfig, MAX_LINEAR_WEIGHTS, OptionEnd, TraceRule,
};
pub use n_step::NStepBuffer;
pub use optimiser::AskTell;
pub use parameter_box::{BoundaryRule, ParameterBox};
pub use policy_search::{
    PairedGain, PairedSelection, chain_parents, confirmation_chain, select_paired,
    select_paired_nested,
};
pub use q_learning::{q_learning_td_error, q_learning_update};
pub use q_table::{MAX_TABLE_ENTRIES, QTable};
pub use race::{Race, RaceBound};
pub use random_search::RandomSearch;
pub use sarsa::{expected_sarsa_td_error, expected_sarsa_update, sarsa_td_error, sarsa_update};
pub use schedule::{Clock, Monotonicity, Schedule};
pub use selection::{
    MIN_TEMPERATURE, boltzmann_probabilities, greedy_index, select_boltzmann,
    select_epsilon_greedy, select_greedy,
};
pub use semi_markov::{HoldReturn, discount_over, discounted_sum};
pub use shaping::potential_shaping;
pub use stats::{LearnerStats, TdErrorStats};
pub use td0::td0_update;
pub use tile_coding::{MAX_TILE_FEATURES, TileCoder, TileDimension};
pub use traces::TRACE_CUTOFF;
pub use transition::Transition;
pub use v_table::VTable;
