//! The end of training: which policy the run adopts, chosen by paired play on training scenarios.
//!
//! Q-learning gives a rule set; whether that rule set, and the support mode
//! ([`strategies::blocker::support`]), make a better blocker than the interceptor is measured rather than
//! assumed. The reference is FORWARD everywhere without support, which is the hand-coded interceptor
//! through the same controller. The candidates are the learned rules, and FORWARD or the learned rules
//! with each support distance and lateral shift of the blocking point. Every policy plays the same
//! scenarios (trial seeds after the run's last one, never learned from), and
//! [`rl::select_paired_nested`] adopts the candidate with the best paired gain among those above `z`
//! standard errors (the learned rules with a support mode also above FORWARD with the same support
//! mode, [`PolicySearch::nested`]), or none: the blocker then stays the interceptor. A second look
//! ([`PolicySearch::confirm`]) re-plays the finalist, the candidates it refines and the interceptor
//! on fresh scenarios and chooses again on all of them, against the first look's winner's curse and
//! its near misses. This is
//! conservative rule building at the level of the whole policy, and a direct policy search (PEGASUS,
//! Ng and Jordan 2000) over the one choice value learning could not make. Temporal-difference learning
//! of the support choice with the win as reward did not find it: a trial holds hundreds of decisions
//! and one binary outcome, and pushing changes the win rate by a few points.

use rl::{PairedGain, select_paired_nested};
use serde::{Deserialize, Serialize};

use crate::error::{LabError, check_each};
use crate::parallel::map_in_order;
use crate::played::PlayedPolicies;
use strategies::blocker::brains::ControllerBlocker;
use strategies::blocker::policy::{MAX_BLOCK_LATERAL, Policy};
use strategies::blocker::support::SupportMode;
use strategies::game::{GameConfig, run_trial};

/// One policy the selection can adopt.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// True: the learned rules; false: FORWARD in every state (the interceptor's steering).
    pub learned_rules: bool,
    /// The support distance (m), or `None`: never push.
    pub push_beyond: Option<f64>,
    /// Shift (m) of the blocking point toward the disk's side ([`Policy::block_lateral`]).
    pub block_lateral: f64,
}

impl Candidate {
    /// The reference: FORWARD everywhere, never pushing (the hand-coded interceptor).
    pub const INTERCEPTOR: Self = Self {
        learned_rules: false,
        push_beyond: None,
        block_lateral: 0.0,
    };

    /// The policy this candidate makes of `learned` in `game`.
    pub fn apply(&self, learned: &Policy, game: &GameConfig) -> Result<Policy, LabError> {
        let mut policy = if self.learned_rules {
            learned.clone()
        } else {
            learned.forward_everywhere()
        };
        policy.support = self
            .push_beyond
            .map(|r| SupportMode::for_game(r, game))
            .transpose()?;
        policy.block_lateral = self.block_lateral;
        policy.validate()?;
        Ok(policy)
    }
}

impl std::fmt::Display for Candidate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.learned_rules {
            "learned rules"
        } else {
            "FORWARD"
        })?;
        match self.push_beyond {
            Some(r) => write!(f, ", push beyond {r} m")?,
            None => f.write_str(", never push")?,
        }
        if self.block_lateral != 0.0 {
            write!(f, ", lateral {:+} m", self.block_lateral)?;
        }
        Ok(())
    }
}

fn interceptor_point() -> Vec<f64> {
    vec![0.0]
}

/// Settings of the selection run at the end of training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicySearch {
    /// Support distances (m) tried, each with every lateral shift, with FORWARD and with the learned
    /// rules. Default 0.8 and 0.6 m: with the 0.1 m shift, the two best support distances of the
    /// interceptor's family on the tuning seeds (+0.040 and +0.034 of win rate; 1.0 m: -0.005,
    /// docs/blocker.md); nearer than about 0.5 m the defender charges the disk and the blocker must
    /// block.
    pub radii: Vec<f64>,
    /// Lateral shifts (m) of the blocking point toward the disk's side
    /// ([`Policy::block_lateral`]) tried with each support distance, each at most 1 m in magnitude.
    /// Default 0.1 m: on the tuning seeds it added about +0.02 of win rate to pushing at 0.6 and
    /// 0.8 m, and alone it is the best steering change of the interceptor's family (+0.017). A run
    /// configuration written without this field reads as 0 (the interceptor's point).
    #[serde(default = "interceptor_point")]
    pub laterals: Vec<f64>,
    /// Training scenarios every policy plays, in [1, [`crate::evaluation::MAX_TRIALS`]]. Default
    /// 400: the paired difference of two policies then has a standard error of about 0.03 of win
    /// rate.
    pub scenarios: usize,
    /// A candidate is adopted only if its paired gain over the interceptor exceeds `z` standard errors,
    /// >= 0. Default 1.0: the gain must be above its own noise (one-sided, about 84 % confidence).
    pub z: f64,
    /// Fraction of the run's trials, in (0, 1), after which a first selection runs on the rules
    /// learned so far; the remaining trials play its adopted support distance and lateral shift
    /// while learning, so the rest of training plays the policy the run is heading for. The
    /// end-of-training selection still decides the policy. `None`: only the end-of-training
    /// selection (a run configuration written without this field reads so).
    #[serde(default)]
    pub midway: Option<f64>,
    /// True: a candidate with the learned rules and a support distance is adopted only if it also
    /// beats the FORWARD candidate with the same distance and shift by `z` standard errors
    /// ([`rl::select_paired_nested`]), so learned departures from FORWARD must show their own gain
    /// rather than ride on the support mode's. False: every candidate is compared with the
    /// interceptor only. Default true: with the default preset's temperature some replicas keep
    /// departures, and without this check the selection adopted them in 4 of the 5 of 10 reporting
    /// replicas that kept them, 3 of which then lost win rate against FORWARD with the same support
    /// mode (docs/blocker.md, "Refinements must beat their parent"). A run configuration written
    /// without this field reads as false.
    #[serde(default)]
    pub nested: bool,
    /// Fresh scenarios (the trial seeds after the first `scenarios`) on which the finalist of the
    /// first look ([`rl::confirmation_chain`]: the adopted candidate, else the one with the best
    /// positive gain), the candidates it refines and the interceptor play again; the choice is then
    /// made once more, with the same rule, on all `scenarios + confirm` scenarios. 0: no second
    /// look. Default 400: the first look's choice is the luckiest of up to five noisy estimates, and a
    /// gain of +0.04 (the support mode's on the tuning seeds) clears one standard error on 400
    /// scenarios only about two times in three; the second look plays two or three policies, where
    /// the first plays up to six (docs/blocker.md, "A second look"). A run configuration written
    /// without this field reads as 0.
    #[serde(default)]
    pub confirm: usize,
    /// Most fresh scenarios the second look may play, in rounds of `confirm`: while the choice on
    /// all scenarios so far adopts nothing and a finalist's gain is still positive, the finalists and
    /// the interceptor play the next `confirm` training seeds and the rule chooses again (a race
    /// that stops when it is decided, Maron and Moore 1993). At most `confirm` (0 included), it
    /// allows one round. Default 1600 (2000 scenarios with the first look):
    /// the standard error of a paired gain falls from about 0.023 on 800 scenarios to 0.015 on 2000,
    /// so a real gain of +0.04 clears one standard error with a chance of about 0.95 instead of
    /// 0.77; a replica that stays undecided plays two or three policies on up to 1200 more seeds,
    /// and a decided one none (docs/blocker.md, "Rounds until decided"). A run configuration written
    /// without this field reads as 0.
    #[serde(default)]
    pub confirm_max: usize,
}

impl Default for PolicySearch {
    fn default() -> Self {
        Self {
            radii: vec![0.8, 0.6],
            laterals: vec![0.1],
            scenarios: 400,
            z: 1.0,
            midway: None,
            nested: true,
            confirm: 400,
            confirm_max: 1600,
        }
    }
}

impl PolicySearch {
    /// Checks the distances (each finite and > 0 m), the lateral shifts (at least one, each finite
    /// and at most 1 m in magnitude), the scenario counts and `z`.
    pub fn validate(&self) -> Result<(), LabError> {
        let named: Vec<(&'static str, f64)> =
            self.radii.iter().map(|&r| ("search radius", r)).collect();
        check_each(&named, |r| r > 0.0, "finite and > 0 m")?;
        if self.laterals.is_empty() {
            return Err(LabError::Empty {
                what: "the search's lateral shifts",
            });
        }
        let named: Vec<(&'static str, f64)> = self
            .laterals
            .iter()
            .map(|&l| ("search lateral", l))
            .collect();
        check_each(
            &named,
            |l| l.abs() <= MAX_BLOCK_LATERAL,
            "finite and at most 1 m in magnitude",
        )?;
        if self.scenarios == 0 {
            return Err(LabError::ZeroCount {
                name: "search scenarios",
            });
        }
        if self.scenarios as u64 > crate::evaluation::MAX_TRIALS {
            return Err(LabError::TooManyTrials {
                what: "policy selection",
                trials: self.scenarios as u64,
                max: crate::evaluation::MAX_TRIALS,
            });
        }
        for (what, trials) in [
            ("policy selection's second look", self.confirm),
            ("policy selection's second look at most", self.confirm_max),
        ] {
            if trials as u64 > crate::evaluation::MAX_TRIALS {
                return Err(LabError::TooManyTrials {
                    what,
                    trials: trials as u64,
                    max: crate::evaluation::MAX_TRIALS,
                });
            }
        }
        if !(self.z.is_finite() && self.z >= 0.0) {
            return Err(LabError::parameter("search z", self.z, "finite and >= 0"));
        }
        if let Some(f) = self.midway
            && !(f > 0.0 && f < 1.0)
        {
            return Err(LabError::parameter(
                "search midway",
                f,
                "a fraction of the trials in (0, 1)",
            ));
        }
        Ok(())
    }

    /// The most fresh scenarios the second look plays: `confirm_max`, or `confirm` when that is
    /// larger (one round); 0 when `confirm` is 0 (no second look).
    pub fn second_look_limit(&self) -> usize {
        if self.confirm == 0 {
            0
        } else {
            self.confirm_max.max(self.confirm)
        }
    }

    /// The number of trials after which the midway selection of a run of `trials` trials runs, if
    /// it has one that falls strictly inside the run.
    pub fn midway_trial(&self, trials: usize) -> Option<usize> {
        let f = self.midway?;
        let k = (f * trials as f64).round() as usize;
        (k > 0 && k < trials).then_some(k)
    }

    /// The candidates in order: the learned rules, then FORWARD and the learned rules with each
    /// distance and each lateral shift.
    pub fn candidates(&self) -> Vec<Candidate> {
        let mut all = vec![Candidate {
            learned_rules: true,
            push_beyond: None,
            block_lateral: 0.0,
        }];
        for &r in &self.radii {
            for &block_lateral in &self.laterals {
                for learned_rules in [false, true] {
                    all.push(Candidate {
                        learned_rules,
                        push_beyond: Some(r),
                        block_lateral,
                    });
                }
            }
        }
        all
    }

    /// For each of [`Self::candidates`], the candidate it refines when [`Self::nested`] is on: the
    /// learned rules with a support distance and shift refine FORWARD with the same distance and
    /// shift; the others (and every candidate when `nested` is off) refine none.
    pub fn parents(&self) -> Vec<Option<usize>> {
        let candidates = self.candidates();
        candidates
            .iter()
            .map(|c| {
                if !(self.nested && c.learned_rules && c.push_beyond.is_some()) {
                    return None;
                }
                candidates.iter().position(|f| {
                    !f.learned_rules
                        && f.push_beyond == c.push_beyond
                        && f.block_lateral == c.block_lateral
                })
            })
            .collect()
    }
}

/// What the selection measured and adopted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicySelection {
    /// The candidates, in search order.
    pub candidates: Vec<Candidate>,
    /// Scenarios every policy played.
    pub scenarios: usize,
    /// Wins of the reference (the interceptor) on the scenarios.
    pub reference_wins: usize,
    /// Wins of each candidate on the same scenarios.
    pub wins: Vec<usize>,
    /// Paired gain in win rate of each candidate over the reference.
    pub gains: Vec<PairedGain>,
    /// Index of the adopted candidate; `None` keeps the reference.
    pub chosen: Option<usize>,
    /// The second look on fresh scenarios ([`PolicySearch::confirm`]), when there was one and a
    /// finalist to confirm. `chosen` is then its choice.
    #[serde(default)]
    pub confirmation: Option<Confirmation>,
}

/// The second look of a policy selection: the finalists re-played on fresh scenarios, and the
/// choice made again on all of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Confirmation {
    /// The candidate the first look adopted (`None`: the reference).
    pub first_choice: Option<usize>,
    /// Fresh scenarios every finalist and the reference played, over all rounds.
    pub scenarios: usize,
    /// Rounds of fresh scenarios played ([`PolicySearch::confirm_max`]); a record written without
    /// this field reads as 1.
    #[serde(default = "one_round")]
    pub rounds: usize,
    /// The finalists, as indices into [`PolicySelection::candidates`]: the first look's finalist,
    /// then each candidate the one before it refines.
    pub finalists: Vec<usize>,
    /// Wins of the reference on the fresh scenarios.
    pub reference_wins: usize,
    /// Wins of each finalist on the fresh scenarios.
    pub wins: Vec<usize>,
    /// Paired gain of each finalist over the reference on the first and the fresh scenarios
    /// together, the evidence of the final choice.
    pub gains: Vec<PairedGain>,
}

fn one_round() -> usize {
    1
}

impl PolicySelection {
    /// The adopted candidate ([`Candidate::INTERCEPTOR`] when none was).
    pub fn adopted(&self) -> Candidate {
        self.chosen
            .and_then(|i| self.candidates.get(i).copied())
            .unwrap_or(Candidate::INTERCEPTOR)
    }
}

impl std::fmt::Display for PolicySelection {
    /// One line: the reference's win rate, each candidate's paired gain with its standard error, and
    /// the choice.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.scenarios.max(1) as f64;
        write!(
            f,
            "policy selection on {} scenarios: interceptor {:.3}",
            self.scenarios,
            self.reference_wins as f64 / n
        )?;
        for (c, gain) in self.candidates.iter().zip(&self.gains) {
            write!(f, "; {c} {:+.3} (se {:.3})", gain.mean, gain.standard_error)?;
        }
        if let Some(second) = &self.confirmation {
            let first = second
                .first_choice
                .and_then(|i| self.candidates.get(i).copied())
                .unwrap_or(Candidate::INTERCEPTOR);
            write!(
                f,
                "; first look adopted: {first}; second look, {} fresh scenarios in {} round{} \
                 (gains on all {})",
                second.scenarios,
                second.rounds,
                if second.rounds == 1 { "" } else { "s" },
                self.scenarios + second.scenarios
            )?;
            for (k, (&i, gain)) in second.finalists.iter().zip(&second.gains).enumerate() {
                if let Some(c) = self.candidates.get(i) {
                    let sep = if k == 0 { ":" } else { "," };
                    write!(
                        f,
                        "{sep} {c} {:+.3} (se {:.3})",
                        gain.mean, gain.standard_error
                    )?;
                }
            }
        }
        write!(f, "; adopted: {}", self.adopted())
    }
}

/// Plays the interceptor and every candidate of `search` made of `learned` on `scenario_seeds`, on
/// `threads` threads (the result does not depend on the count), and adopts the candidate
/// [`rl::select_paired_nested`] chooses with [`PolicySearch::parents`]. When `fresh_seeds` is not
/// empty, the finalists ([`rl::confirmation_chain`]) and the interceptor also play them, in rounds of
/// [`PolicySearch::confirm`] seeds (all at once when that is 0), and after each round the choice is
/// made again on the first and every fresh seed so far ([`PolicySelection::confirmation`]); the next
/// round is played only while that choice adopts nothing and a finalist's gain is positive.
///
/// # Errors
/// Invalid settings or policy, no scenarios, or any error of the game.
pub fn select_policy(
    search: &PolicySearch,
    game: &GameConfig,
    learned: &Policy,
    scenario_seeds: &[u64],
    fresh_seeds: &[u64],
    threads: usize,
) -> Result<PolicySelection, LabError> {
    let mut played = SelectionCache::default();
    select_policy_cached(
        search,
        game,
        learned,
        [scenario_seeds, fresh_seeds],
        threads,
        &mut played,
    )
}

/// Wins (1 or 0 per scenario) of the policies a run's selections played, on the first scenario seeds
/// and on each round of fresh ones, so a second selection of the same run (midway, then at the end)
/// plays each policy once.
#[derive(Clone, Debug, Default)]
pub(crate) struct SelectionCache {
    first: PlayedPolicies<Vec<f64>>,
    fresh: Vec<PlayedPolicies<Vec<f64>>>,
}

impl SelectionCache {
    /// The cache of fresh round `k`.
    fn fresh_round(&mut self, k: usize) -> &mut PlayedPolicies<Vec<f64>> {
        if self.fresh.len() <= k {
            self.fresh.resize_with(k + 1, PlayedPolicies::default);
        }
        &mut self.fresh[k]
    }
}

/// [`select_policy`] on `[scenario_seeds, fresh_seeds]` that takes the wins of policies in `played`
/// (when they were played on the same seeds) instead of playing them again, and adds the policies it
/// plays.
pub(crate) fn select_policy_cached(
    search: &PolicySearch,
    game: &GameConfig,
    learned: &Policy,
    [scenario_seeds, fresh_seeds]: [&[u64]; 2],
    threads: usize,
    played: &mut SelectionCache,
) -> Result<PolicySelection, LabError> {
    search.validate()?;
    if scenario_seeds.is_empty() {
        return Err(LabError::ZeroCount {
            name: "search scenarios",
        });
    }
    let candidates = search.candidates();
    let policies = std::iter::once(&Candidate::INTERCEPTOR)
        .chain(&candidates)
        .map(|c| c.apply(learned, game))
        .collect::<Result<Vec<Policy>, _>>()?;
    let all: Vec<&Policy> = policies.iter().collect();
    let first = play_wins(game, &all, scenario_seeds, threads, &mut played.first)?;
    let parents = search.parents();
    let picked = select_paired_nested(&first[0], &slices(&first[1..]), &parents, search.z)?;
    let count = |scores: &[f64]| scores.iter().filter(|&&w| w > 0.5).count();
    let mut selection = PolicySelection {
        candidates,
        scenarios: scenario_seeds.len(),
        reference_wins: count(&first[0]),
        wins: first[1..].iter().map(|s| count(s)).collect(),
        gains: picked.gains.clone(),
        chosen: picked.chosen,
        confirmation: None,
    };
    let finalists = rl::confirmation_chain(&picked, &parents)?;
    if fresh_seeds.is_empty() || finalists.is_empty() {
        return Ok(selection);
    }
    // The interceptor is policy 0 and candidate `i` policy `i + 1`.
    let rows: Vec<usize> = std::iter::once(0)
        .chain(finalists.iter().map(|&i| i + 1))
        .collect();
    let replayed: Vec<&Policy> = rows.iter().map(|&p| &policies[p]).collect();
    let round = if search.confirm > 0 {
        search.confirm
    } else {
        fresh_seeds.len()
    };
    let chain_parents = rl::chain_parents(finalists.len());
    let mut pooled: Vec<Vec<f64>> = rows.iter().map(|&p| first[p].clone()).collect();
    let mut rounds = 0;
    let second = loop {
        let seeds = &fresh_seeds[rounds * round..fresh_seeds.len().min((rounds + 1) * round)];
        let wins = play_wins(game, &replayed, seeds, threads, played.fresh_round(rounds))?;
        for (all, new) in pooled.iter_mut().zip(wins) {
            all.extend(new);
        }
        rounds += 1;
        let second =
            select_paired_nested(&pooled[0], &slices(&pooled[1..]), &chain_parents, search.z)?;
        let undecided = second.chosen.is_none() && second.gains.iter().any(|g| g.mean > 0.0);
        if !undecided || rounds * round >= fresh_seeds.len() {
            break second;
        }
    };
    let fresh: Vec<&[f64]> = pooled.iter().map(|s| &s[scenario_seeds.len()..]).collect();
    selection.chosen = second.chosen.map(|k| finalists[k]);
    selection.confirmation = Some(Confirmation {
        first_choice: picked.chosen,
        scenarios: fresh[0].len(),
        rounds,
        reference_wins: count(fresh[0]),
        wins: fresh[1..].iter().map(|s| count(s)).collect(),
        finalists,
        gains: second.gains,
    });
    Ok(selection)
}

fn slices(scores: &[Vec<f64>]) -> Vec<&[f64]> {
    scores.iter().map(Vec::as_slice).collect()
}

/// The wins (1 or 0 per seed) of each of `policies` on `seeds`. Equal policies (the learned rules are
/// often FORWARD everywhere) and those already in `played` play no trial again.
fn play_wins(
    game: &GameConfig,
    policies: &[&Policy],
    seeds: &[u64],
    threads: usize,
    played: &mut PlayedPolicies<Vec<f64>>,
) -> Result<Vec<Vec<f64>>, LabError> {
    played.keep_for(seeds.iter().copied());
    let mut new: Vec<&Policy> = Vec::new();
    for &p in policies {
        if played.get(p).is_none() && !new.contains(&p) {
            new.push(p);
        }
    }
    let jobs: Vec<(usize, u64)> = (0..new.len())
        .flat_map(|p| seeds.iter().map(move |&s| (p, s)))
        .collect();
    let wins = map_in_order(jobs, threads, "policy selection", |_, (p, seed)| {
        let mut brain = ControllerBlocker::new(new[p])?;
        let won = run_trial(game, &mut brain, seed, false)?.outcome.is_goal();
        Ok::<_, LabError>(f64::from(u8::from(won)))
    })?
    .into_iter()
    .collect::<Result<Vec<f64>, _>>()?;
    for (policy, wins) in new.iter().zip(wins.chunks(seeds.len())) {
        played.insert((*policy).clone(), wins.to_vec());
    }
    Ok(policies
        .iter()
        .map(|p| played.get(p).cloned().unwrap_or_default())
        .collect())
}
