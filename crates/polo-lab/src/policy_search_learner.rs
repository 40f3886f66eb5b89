//! Policy search over the rule table of a Takagi-Sugeno controller of the blocker's options: the
//! cross-entropy method (`cem-ts`), its uniform random-search baseline (`random-ts`) and the same CEM
//! restricted to state-independent policies (`cem-constant`); an intensifying local search
//! (`climb-ts`, [`rl::Intensifier`]), its uniform-proposal baseline (`raced-random-ts`) and its
//! state-independent version (`climb-constant`); all measured in trial-equivalents through
//! [`BlockerLearner`].
//!
//! The search (issue "The learner finds the blocker", item 3):
//! - the parameters are the controller's preference scores ([`TsMode::Preferences`], one per rule
//!   and option), searched in the controller's own box ([`TsOptionController::parameter_box`],
//!   fixed in advance) from the point that plays the interceptor exactly;
//! - every candidate of a generation plays the same training scenarios (common random numbers), new
//!   scenarios each generation, and the incumbent (CEM's mean) plays them too, so it is re-scored
//!   every generation;
//! - a generation is a race ([`rl::Race`]): rounds of a few shared scenarios, after each round the
//!   candidates shown worse by the empirical Bernstein bound are dropped, then the worse half by mean
//!   (successive halving), until no more survive than there are elites;
//! - every simulated control step is charged, and the budget ends with [`rl::choose_final`] between
//!   the incumbent and the interceptor on fresh training scenarios (its trials charged too).

use serde::{Deserialize, Serialize};
use strategies::BlockerBrain;
use strategies::blocker::options::{
    DecisionRecord, OptionsConfig, OptionsPolicy, PREFERENCE_RANGE, PartitionConfig, RulePartition,
    TsMode, TsOptionController,
};
use strategies::game::{GameConfig, run_trial};

use rl::{
    AskTell, Cem, CemConfig, FinalChoice, Intensifier, IntensifyConfig, ParameterBox, Player,
    Proposal, Race, RaceBound, RandomSearch, Verdict,
};

use crate::error::LabError;
use crate::learner::{BlockerLearner, trial_equivalents};
use crate::parallel::map_in_order;
use crate::training::training_trial_seed;

/// Training seeds below this bound are the search's scenarios; seeds from it up to the held-out base
/// (1 000 000) are the final choice's, so the final choice never replays a search scenario.
pub const CONFIRMATION_SEED_BASE: u64 = 500_000;

/// Mixed into the replica seed for the final choice's scenario stream.
const CONFIRMATION_STREAM: u64 = 0x5EED_C0F1_4A11_0001;

/// A budget limit for the optimisers' own [`rl::Budget`], never reached: the learner keeps its own
/// account of simulated steps and stops the search itself.
const OPTIMISER_BUDGET: f64 = 1e15;

/// Which optimiser proposes the candidates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SearchMethod {
    /// The noisy cross-entropy method ([`rl::Cem`]), its mean re-scored every generation.
    Cem,
    /// Uniform random search over the same box ([`rl::RandomSearch`]): the baseline of T2.
    Random,
    /// Local search against an incumbent whose record of shared scenarios grows ([`rl::Intensifier`]
    /// with [`rl::Proposal::Local`]): one rule's preferences moved at a time.
    Climb,
    /// Uniform proposals with [`SearchMethod::Climb`]'s incumbent and intensification
    /// ([`rl::Proposal::Uniform`]): the climb's random-search baseline.
    RacedRandom,
}

/// The intensification of [`SearchMethod::Climb`] and [`SearchMethod::RacedRandom`]
/// ([`rl::IntensifyConfig`] without its seed, which is the replica's).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntensifySettings {
    /// Scenarios of a challenger's first look; later looks double.
    pub first_look: usize,
    /// Scenarios the incumbent's record grows by before each challenger.
    pub incumbent_growth: usize,
    /// Largest record: the most scenarios a challenger plays.
    pub max_scenarios: usize,
    /// Standard errors of paired gain over the whole record a challenger needs to be kept.
    pub z: f64,
    /// A local step's standard deviation as a fraction of the preference range.
    pub step_fraction: f64,
    /// Whether a challenger's trial on a record scenario is taken from the incumbent's when the
    /// challenger replays the incumbent's decisions there ([`OptionsPolicy::replays`]): the same
    /// trial, not simulated and not charged. The search's verdicts are the same either way.
    pub replay_known: bool,
}

impl Default for IntensifySettings {
    /// [`rl::IntensifyConfig`]'s defaults: first looks of 16 scenarios, doubling to a record of at
    /// most 512 that grows by 8 per challenger, `z = 1`, steps of a quarter of the range (why: see
    /// [`PolicySearchSettings::climb_ts`]); trials always simulated.
    fn default() -> Self {
        let rl = IntensifyConfig::default();
        Self {
            first_look: rl.first_look,
            incumbent_growth: rl.incumbent_growth,
            max_scenarios: rl.max_scenarios,
            z: rl.z,
            step_fraction: IntensifyConfig::DEFAULT_STEP_FRACTION,
            replay_known: false,
        }
    }
}

/// The settings of a policy search, fixed before it runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicySearchSettings {
    /// The learner's name in tables and curves.
    pub name: String,
    /// The optimiser.
    pub method: SearchMethod,
    /// The options, the decision period (control steps of 0.1 s) and the uniform partition.
    pub options: OptionsConfig,
    /// When true, one preference per option shared by every rule: the policy ignores the state.
    pub state_independent: bool,
    /// Candidates sampled per generation (CEM's population, random search's batch), at least 2.
    pub population: usize,
    /// Fraction of the population CEM refits to, in (0, 1].
    pub elite_fraction: f64,
    /// Initial standard deviation of CEM per parameter, as a fraction of the box's width, in (0, 1].
    pub initial_std_fraction: f64,
    /// Shared training scenarios per race round, at least 1.
    pub round_trials: usize,
    /// Most race rounds per generation, at least 1.
    pub max_rounds: usize,
    /// Probability that the race drops the truly best candidate by its confidence test, in (0, 1).
    pub race_delta: f64,
    /// Fraction of each budget spent on the final choice (both blockers together), in [0, 0.5).
    pub confirm_fraction: f64,
    /// Fewest final-choice scenarios per blocker, at least 1.
    pub min_confirm_trials: usize,
    /// Standard errors the incumbent's paired gain must exceed to be adopted (`>= 0`).
    pub z: f64,
    /// Whether the budget ends with the final choice; false ships the incumbent as it is.
    pub final_choice: bool,
    /// The intensification of [`SearchMethod::Climb`] and [`SearchMethod::RacedRandom`] (unused by
    /// the others).
    pub intensify: IntensifySettings,
}

impl PolicySearchSettings {
    /// `cem-ts`: CEM over the preferences of 10 options in the 4 rules of two features (the
    /// defender-disk and disk-gate distances, two terms each): 40 parameters.
    ///
    /// Why these, fixed by reasoning before any run: the two distances decide what the interceptor's
    /// job is worth (whether the defender threatens the disk, how close the offence is to scoring);
    /// two terms each keep the dimension at 40, which CEM with a population of 12 can move in a few
    /// dozen generations, that is `10^3`-`10^4` trial-equivalents. The population, elites (a quarter),
    /// the initial spread (a quarter of the box) and the race's shape are the textbook defaults of
    /// the noisy CEM (Szita and Lorincz 2006) scaled to this budget; the final choice's `z = 1` is the
    /// project's selection default.
    pub fn cem_ts() -> Self {
        Self {
            name: "cem-ts".to_owned(),
            method: SearchMethod::Cem,
            options: OptionsConfig {
                partition: PartitionConfig {
                    terms: [2, 2, 0, 0, 0, 0, 0],
                },
                ..OptionsConfig::default()
            },
            state_independent: false,
            population: 12,
            elite_fraction: 0.25,
            initial_std_fraction: 0.25,
            round_trials: 6,
            max_rounds: 3,
            race_delta: 0.1,
            confirm_fraction: 0.1,
            min_confirm_trials: 20,
            z: 1.0,
            final_choice: true,
            intensify: IntensifySettings::default(),
        }
    }

    /// `random-ts`: uniform random search over [`Self::cem_ts`]'s box, with its batch size, race,
    /// budget and final choice.
    pub fn random_ts() -> Self {
        Self {
            name: "random-ts".to_owned(),
            method: SearchMethod::Random,
            ..Self::cem_ts()
        }
    }

    /// `cem-constant`: [`Self::cem_ts`]'s CEM over one preference per option shared by every rule,
    /// the best state-independent policy that learner finds (10 parameters).
    pub fn cem_constant() -> Self {
        Self {
            name: "cem-constant".to_owned(),
            state_independent: true,
            ..Self::cem_ts()
        }
    }

    /// `climb-ts`: a local search over [`Self::cem_ts`]'s box, one challenger at a time against an
    /// incumbent whose record of shared scenarios grows ([`rl::Intensifier`]), with the same final
    /// choice.
    ///
    /// Why, fixed by reasoning before any run: the random search's incumbent is the best single
    /// race score of hundreds of candidates scored on 6 to 18 scenarios, so what it keeps is mostly
    /// the luckiest; here every candidate kept has beaten the incumbent by one standard error on the
    /// incumbent's whole record (up to 512 shared scenarios, a paired standard error of about 0.03
    /// between blockers that part ways on 40% of seeds), and the many worse challengers go out at
    /// looks of 16, 32, ... scenarios. A step moves one rule's ten preferences by a quarter of their
    /// range (CEM's initial spread), so a challenger changes what is played mostly near one corner of
    /// the partition. The record's sizes are powers of two from 16 (a first look that resolves the
    /// options that lose by 0.3) to 512 (the final choice's size at `10^4`); it grows by 8 per
    /// challenger, reaching 512 after about 60 challengers.
    pub fn climb_ts() -> Self {
        Self {
            name: "climb-ts".to_owned(),
            method: SearchMethod::Climb,
            ..Self::cem_ts()
        }
    }

    /// `climb-replay-ts`: [`Self::climb_ts`] taking a challenger's trials from the incumbent's record
    /// wherever it would replay the incumbent's decisions
    /// ([`IntensifySettings::replay_known`]): the same search, which a budget carries further.
    pub fn climb_replay_ts() -> Self {
        let mut settings = Self {
            name: "climb-replay-ts".to_owned(),
            ..Self::climb_ts()
        };
        settings.intensify.replay_known = true;
        settings
    }

    /// `raced-random-ts`: [`Self::climb_ts`] with challengers drawn uniformly from the box: the
    /// climb's random-search baseline (T2), the same incumbent, looks and final choice.
    pub fn raced_random_ts() -> Self {
        Self {
            name: "raced-random-ts".to_owned(),
            method: SearchMethod::RacedRandom,
            ..Self::climb_ts()
        }
    }

    /// `climb-constant`: [`Self::climb_ts`] over one preference per option shared by every rule, the
    /// best state-independent policy that learner finds (T2).
    pub fn climb_constant() -> Self {
        Self {
            name: "climb-constant".to_owned(),
            state_independent: true,
            ..Self::climb_ts()
        }
    }

    /// The [`rl::IntensifyConfig`] of [`SearchMethod::Climb`] or [`SearchMethod::RacedRandom`]
    /// seeded by `seed`, or `None` for the batch methods.
    fn intensify_config(&self, seed: u64) -> Option<IntensifyConfig> {
        let proposal = match self.method {
            SearchMethod::Climb => Proposal::Local {
                group_size: self.options.options.len(),
                step_fraction: self.intensify.step_fraction,
            },
            SearchMethod::RacedRandom => Proposal::Uniform,
            SearchMethod::Cem | SearchMethod::Random => return None,
        };
        let i = self.intensify;
        Some(IntensifyConfig {
            first_look: i.first_look,
            incumbent_growth: i.incumbent_growth,
            max_scenarios: i.max_scenarios,
            z: i.z,
            proposal,
            seed,
        })
    }

    /// Checks every field's range.
    ///
    /// # Errors
    /// [`LabError::InvalidParameter`] or [`LabError::ZeroCount`] naming the first bad field, and the
    /// option settings' errors.
    pub fn validate(&self) -> Result<(), LabError> {
        self.options.validate()?;
        if self.population < 2 {
            return Err(LabError::parameter(
                "population",
                self.population as f64,
                "at least 2",
            ));
        }
        for (name, value) in [
            ("round_trials", self.round_trials),
            ("max_rounds", self.max_rounds),
            ("min_confirm_trials", self.min_confirm_trials),
        ] {
            if value == 0 {
                return Err(LabError::ZeroCount { name });
            }
        }
        let unit = |name, v: f64, lo_open: bool, hi_open: bool, expected| {
            let low_ok = if lo_open { v > 0.0 } else { v >= 0.0 };
            let high_ok = if hi_open { v < 1.0 } else { v <= 1.0 };
            if v.is_finite() && low_ok && high_ok {
                Ok(())
            } else {
                Err(LabError::parameter(name, v, expected))
            }
        };
        unit(
            "elite_fraction",
            self.elite_fraction,
            true,
            false,
            "in (0, 1]",
        )?;
        unit(
            "initial_std_fraction",
            self.initial_std_fraction,
            true,
            false,
            "in (0, 1]",
        )?;
        unit("race_delta", self.race_delta, true, true, "in (0, 1)")?;
        // Below one half, the final choice's reserve grows slower than the budget, which keeps the
        // search of a budget independent of the budgets asked before it (`confirm_reserve`).
        if !(self.confirm_fraction.is_finite() && (0.0..0.5).contains(&self.confirm_fraction)) {
            return Err(LabError::parameter(
                "confirm_fraction",
                self.confirm_fraction,
                "in [0, 0.5)",
            ));
        }
        if !(self.z.is_finite() && self.z >= 0.0) {
            return Err(LabError::parameter("z", self.z, "finite and >= 0"));
        }
        if let Some(config) = self.intensify_config(0) {
            config.validate()?;
        }
        Ok(())
    }

    /// Rules of the partition.
    fn rules(&self) -> Result<usize, LabError> {
        Ok(RulePartition::new(self.options.partition)?.rules())
    }

    /// Searched parameters: one per option, or one per rule and option.
    fn search_dimension(&self) -> Result<usize, LabError> {
        let options = self.options.options.len();
        Ok(if self.state_independent {
            options
        } else {
            options * self.rules()?
        })
    }
}

/// One generation of a search, as logged; for an intensifying search, one judged challenger.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// Generation index (0-based).
    pub generation: u64,
    /// Trial-equivalents the search had used after it.
    pub used: f64,
    /// Shared scenarios the incumbent played in it (0 for random search, which has none re-scored;
    /// the incumbent's record after the verdict for an intensifying search).
    pub incumbent_trials: usize,
    /// The incumbent's win rate on them (the offence's; `None` without an incumbent).
    pub incumbent_win_rate: Option<f64>,
    /// Candidates still racing after each round; for an intensifying search, the one entry is how
    /// many of the record's scenarios the challenger played.
    pub alive_after_round: Vec<usize>,
}

/// A policy search over the options controller, driven by budget (see the module docs).
pub struct PolicySearchLearner {
    settings: PolicySearchSettings,
    game: GameConfig,
    seed: u64,
    threads: usize,
    rules: usize,
    search: Search,
    start: Vec<f64>,
    search_steps: u64,
    search_trials: u64,
    next_search_trial: usize,
    shipped: Vec<f64>,
    final_choice: Option<FinalChoice>,
    confirm_steps: u64,
    /// The final choice's trials for the current budget: the interceptor's, then the incumbent's,
    /// on the first final-choice scenarios (extended, never replayed, while the budget lasts).
    confirm_played: [Vec<Played>; 2],
    confirm_trials_played: usize,
    history: Vec<GenerationRecord>,
    known: KnownTrials,
    replayed_trials: u64,
}

/// The decisions of the trials an intensifying search's incumbent and current challenger played on
/// the record's scenarios (index: scenario), kept when it replays known trials.
#[derive(Default)]
struct KnownTrials {
    incumbent: Vec<Vec<DecisionRecord>>,
    challenger: Vec<Vec<DecisionRecord>>,
}

/// The error of an intensifying step asked of a generational search (never reached: `run_step`
/// dispatches on the search).
const NOT_INTENSIFYING: LabError = LabError::Internal("a request asked of a generational search");

/// The optimiser behind a search.
enum Search {
    /// Generations of raced candidates (CEM, random search); `asks_incumbent` when the first
    /// candidate of each ask is the optimiser's incumbent (CEM's mean).
    Generations {
        optimiser: Box<dyn AskTell + Send>,
        asks_incumbent: bool,
    },
    /// One request at a time of an intensifying local or random search.
    Intensify(Box<Intensifier>),
}

impl Search {
    fn incumbent(&self) -> &[f64] {
        match self {
            Self::Generations { optimiser, .. } => optimiser.incumbent(),
            Self::Intensify(search) => search.incumbent(),
        }
    }
}

/// Outcome of one trial: whether the offence scored, and the control steps simulated.
#[derive(Clone, Copy, Debug)]
struct Played {
    won: bool,
    steps: u32,
}

impl PolicySearchLearner {
    /// A search with `settings` in `game`, seeded by the replica `seed` (the optimiser's stream and
    /// the scenario streams), evaluating on `threads` threads (the result does not depend on it).
    ///
    /// # Errors
    /// Invalid settings or game, and the optimisers' errors.
    pub fn new(
        settings: PolicySearchSettings,
        game: &GameConfig,
        seed: u64,
        threads: usize,
    ) -> Result<Self, LabError> {
        settings.validate()?;
        game.validate()?;
        let rules = settings.rules()?;
        let dimension = settings.search_dimension()?;
        let options = settings.options.options.len();
        let start = interceptor_pattern(options, dimension / options);
        let bounds = ParameterBox::new(
            vec![PREFERENCE_RANGE.0; dimension],
            vec![PREFERENCE_RANGE.1; dimension],
        )?;
        let search = match settings.intensify_config(seed) {
            Some(config) => {
                Search::Intensify(Box::new(Intensifier::new(bounds, start.clone(), config)?))
            }
            None => Self::generations(&settings, bounds, &start, seed)?,
        };
        let learner = Self {
            rules,
            game: game.clone(),
            seed,
            threads: threads.max(1),
            search,
            shipped: start.clone(),
            start,
            search_steps: 0,
            search_trials: 0,
            next_search_trial: 0,
            final_choice: None,
            confirm_steps: 0,
            confirm_played: [Vec::new(), Vec::new()],
            confirm_trials_played: 0,
            history: Vec::new(),
            known: KnownTrials::default(),
            replayed_trials: 0,
            settings,
        };
        // Fail now, not in the middle of a run, on a policy that does not fit the game.
        learner.policy_of(&learner.start)?.validate_for(game)?;
        Ok(learner)
    }

    /// The batch optimiser of CEM or random search.
    fn generations(
        settings: &PolicySearchSettings,
        bounds: ParameterBox,
        start: &[f64],
        seed: u64,
    ) -> Result<Search, LabError> {
        let dimension = start.len();
        let start = start.to_vec();
        let (optimiser, asks_incumbent): (Box<dyn AskTell + Send>, bool) = match settings.method {
            SearchMethod::Cem => {
                let width = PREFERENCE_RANGE.1 - PREFERENCE_RANGE.0;
                let std = vec![settings.initial_std_fraction * width; dimension];
                let config = CemConfig {
                    population: settings.population,
                    elite_fraction: settings.elite_fraction,
                    seed,
                    ..CemConfig::default()
                };
                let cem = Cem::new(config, bounds, start.clone(), &std, OPTIMISER_BUDGET)?;
                (Box::new(cem), true)
            }
            SearchMethod::Random => {
                let search = RandomSearch::new(
                    bounds,
                    start.clone(),
                    settings.population,
                    OPTIMISER_BUDGET,
                    seed,
                )?;
                (Box::new(search), false)
            }
            SearchMethod::Climb | SearchMethod::RacedRandom => {
                return Err(LabError::Internal(
                    "an intensifying method built as generations",
                ));
            }
        };
        Ok(Search::Generations {
            optimiser,
            asks_incumbent,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &PolicySearchSettings {
        &self.settings
    }

    /// The searched parameters that play the interceptor (the search's start).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The searched parameters of the policy shipped now.
    pub fn shipped_params(&self) -> &[f64] {
        &self.shipped
    }

    /// The optimiser's incumbent (before the final choice).
    pub fn incumbent(&self) -> &[f64] {
        self.search.incumbent()
    }

    /// The intensifying search (`None` for CEM and random search): its record, challengers and
    /// acceptances.
    pub fn intensifier(&self) -> Option<&Intensifier> {
        match &self.search {
            Search::Intensify(search) => Some(search),
            Search::Generations { .. } => None,
        }
    }

    /// The intensifying search, mutably, or an internal error for a generational one.
    fn intensifier_mut(&mut self) -> Result<&mut Intensifier, LabError> {
        match &mut self.search {
            Search::Intensify(search) => Ok(search),
            Search::Generations { .. } => Err(NOT_INTENSIFYING),
        }
    }

    /// The last final choice (`None` before the first budget, or without final choice).
    pub fn final_choice(&self) -> Option<&FinalChoice> {
        self.final_choice.as_ref()
    }

    /// Every generation so far.
    pub fn history(&self) -> &[GenerationRecord] {
        &self.history
    }

    /// Trials of an intensifying search taken from the incumbent's record instead of simulated
    /// ([`IntensifySettings::replay_known`]).
    pub fn replayed_trials(&self) -> u64 {
        self.replayed_trials
    }

    /// Trial-equivalents the search itself used (without the final choice).
    pub fn search_used(&self) -> f64 {
        trial_equivalents(self.search_steps)
    }

    /// The options policy shipped now.
    ///
    /// # Errors
    /// A controller that does not fit the settings (an internal error).
    pub fn policy(&self) -> Result<OptionsPolicy, LabError> {
        self.policy_of(&self.shipped)
    }

    /// The options policy of searched parameters `point`.
    fn policy_of(&self, point: &[f64]) -> Result<OptionsPolicy, LabError> {
        let params = if self.settings.state_independent {
            point
                .iter()
                .copied()
                .cycle()
                .take(point.len() * self.rules)
                .collect()
        } else {
            point.to_vec()
        };
        let options = self.settings.options.options.len();
        let mut policy = OptionsPolicy::interceptor(
            self.settings.options.clone(),
            TsMode::Preferences,
            &self.game,
        )?;
        policy.controller =
            TsOptionController::from_params(TsMode::Preferences, self.rules, options, params)?;
        Ok(policy)
    }

    /// Plays every policy on every seed (item `p * seeds + s`), on the learner's threads.
    fn play_all(
        &self,
        policies: &[OptionsPolicy],
        seeds: &[u64],
    ) -> Result<Vec<Vec<Played>>, LabError> {
        let items: Vec<(usize, u64)> = (0..policies.len())
            .flat_map(|p| seeds.iter().map(move |&s| (p, s)))
            .collect();
        let game = &self.game;
        let results = map_in_order(items, self.threads, "policy search", |_, (p, seed)| {
            play_trial(game, &policies[p], seed, false).map(|(played, _)| played)
        })?;
        let flat: Vec<Played> = results.into_iter().collect::<Result<_, _>>()?;
        Ok(flat
            .chunks(seeds.len().max(1))
            .map(<[Played]>::to_vec)
            .collect())
    }

    /// The next `n` search scenarios.
    fn next_search_seeds(&mut self, n: usize) -> Vec<u64> {
        let first = self.next_search_trial;
        self.next_search_trial += n;
        search_seeds(self.seed, first..first + n)
    }

    /// One step of the search: a generation of CEM or random search, or one request of an
    /// intensifying search.
    fn run_step(&mut self) -> Result<(), LabError> {
        if matches!(self.search, Search::Intensify(_)) {
            self.run_request()
        } else {
            self.run_generation()
        }
    }

    /// One request of the intensifying search: its point on its scenarios of the search stream, each
    /// simulated or, when the point replays the incumbent's decisions there, taken from its record.
    fn run_request(&mut self) -> Result<(), LabError> {
        let request = self.intensifier_mut()?.ask();
        let policy = self.policy_of(&request.point)?;
        let keep = self.settings.intensify.replay_known;
        let seeds = search_seeds(self.seed, request.first..request.end);
        let mut trials: Vec<Option<(bool, Vec<DecisionRecord>)>> = vec![None; seeds.len()];
        if keep && request.player == Player::Challenger {
            let record = self
                .intensifier()
                .ok_or(NOT_INTENSIFYING)?
                .incumbent_scores();
            for (i, k) in (request.first..request.end).enumerate() {
                let decisions = &self.known.incumbent[k];
                if policy.replays(decisions)? {
                    trials[i] = Some((record[k] == 1.0, decisions.clone()));
                }
            }
        }
        let unknown: Vec<usize> = (0..seeds.len()).filter(|&i| trials[i].is_none()).collect();
        let unknown_seeds: Vec<u64> = unknown.iter().map(|&i| seeds[i]).collect();
        let played = self.play_recorded(&policy, &unknown_seeds)?;
        self.search_steps += played.iter().map(|(p, _)| u64::from(p.steps)).sum::<u64>();
        self.search_trials += played.len() as u64;
        self.replayed_trials += (seeds.len() - played.len()) as u64;
        for (i, (p, decisions)) in unknown.into_iter().zip(played) {
            trials[i] = Some((p.won, decisions));
        }
        let trials: Vec<(bool, Vec<DecisionRecord>)> = trials.into_iter().flatten().collect();
        let scores: Vec<f64> = trials
            .iter()
            .map(|(won, _)| f64::from(u8::from(*won)))
            .collect();
        let verdict = self.intensifier_mut()?.tell(&scores)?;
        if keep {
            let decisions = trials.into_iter().map(|(_, d)| d);
            match request.player {
                Player::Incumbent => self.known.incumbent.extend(decisions),
                Player::Challenger => self.known.challenger.extend(decisions),
            }
            match verdict {
                Verdict::Accepted(_) => {
                    self.known.incumbent = std::mem::take(&mut self.known.challenger);
                }
                Verdict::Rejected => self.known.challenger.clear(),
                Verdict::Continues | Verdict::IncumbentGrew => {}
            }
        }
        if request.player == Player::Challenger && !matches!(verdict, Verdict::Continues) {
            let record = self
                .intensifier()
                .ok_or(NOT_INTENSIFYING)?
                .incumbent_scores();
            self.history.push(GenerationRecord {
                generation: self.history.len() as u64,
                used: trial_equivalents(self.search_steps),
                incumbent_trials: record.len(),
                incumbent_win_rate: Some(record.iter().sum::<f64>() / record.len().max(1) as f64),
                alive_after_round: vec![request.end],
            });
        }
        Ok(())
    }

    /// Plays `policy` on every seed on the learner's threads, with the decisions of each trial when
    /// the search keeps them.
    fn play_recorded(
        &self,
        policy: &OptionsPolicy,
        seeds: &[u64],
    ) -> Result<Vec<(Played, Vec<DecisionRecord>)>, LabError> {
        let game = &self.game;
        let keep = self.settings.intensify.replay_known;
        let results = map_in_order(seeds.to_vec(), self.threads, "policy search", |_, seed| {
            play_trial(game, policy, seed, keep)
        })?;
        results.into_iter().collect()
    }

    /// One generation: ask, race the candidates on shared scenarios, tell.
    fn run_generation(&mut self) -> Result<(), LabError> {
        let Search::Generations {
            optimiser,
            asks_incumbent,
        } = &mut self.search
        else {
            return Err(LabError::Internal(
                "a generation asked of an intensifying search",
            ));
        };
        let asks_incumbent = *asks_incumbent;
        let candidates = optimiser.ask()?;
        let policies: Vec<OptionsPolicy> = candidates
            .iter()
            .map(|c| self.policy_of(c))
            .collect::<Result<_, _>>()?;
        let raced_from = usize::from(asks_incumbent);
        let racing = candidates.len() - raced_from;
        let elites = CemConfig {
            population: racing,
            elite_fraction: self.settings.elite_fraction,
            ..CemConfig::default()
        }
        .elites();
        let mut race = Race::new(
            racing,
            0.0,
            1.0,
            self.settings.race_delta,
            RaceBound::Bernstein,
        )?;
        let mut rounds = vec![0_usize; candidates.len()];
        let mut wins = vec![0_usize; candidates.len()];
        let mut steps = 0_u64;
        let mut trials = 0_u64;
        let mut alive_after_round = Vec::new();
        for round in 0..self.settings.max_rounds {
            let alive: Vec<usize> = race.alive().iter().map(|&i| i + raced_from).collect();
            let players: Vec<usize> = (0..raced_from).chain(alive.iter().copied()).collect();
            let seeds = self.next_search_seeds(self.settings.round_trials);
            let chosen: Vec<OptionsPolicy> = players.iter().map(|&p| policies[p].clone()).collect();
            let played = self.play_all(&chosen, &seeds)?;
            let mut batch: Vec<Vec<f64>> = Vec::new();
            for (&p, results) in players.iter().zip(&played) {
                rounds[p] += 1;
                wins[p] += results.iter().filter(|r| r.won).count();
                steps += results.iter().map(|r| u64::from(r.steps)).sum::<u64>();
                trials += results.len() as u64;
                if p >= raced_from {
                    batch.push(results.iter().map(|r| f64::from(u8::from(r.won))).collect());
                }
            }
            let slices: Vec<&[f64]> = batch.iter().map(Vec::as_slice).collect();
            race.add_batch(&slices)?;
            let last = round + 1 == self.settings.max_rounds;
            if !last && race.alive().len() > elites {
                race.halve();
            }
            alive_after_round.push(race.alive().len());
            if race.alive().len() <= elites {
                break;
            }
        }
        // A candidate that survived more rounds ranks above any that went out earlier; within a
        // round count, by its win rate over every scenario it played.
        let scores: Vec<f64> = (0..candidates.len())
            .map(|i| {
                let played = rounds[i] * self.settings.round_trials;
                2.0 * rounds[i] as f64 + wins[i] as f64 / played.max(1) as f64
            })
            .collect();
        let costs: Vec<f64> = vec![0.0; candidates.len()];
        if let Search::Generations { optimiser, .. } = &mut self.search {
            optimiser.tell(&scores, &costs)?;
        }
        self.search_steps += steps;
        self.search_trials += trials;
        let incumbent_trials = if asks_incumbent {
            rounds[0] * self.settings.round_trials
        } else {
            0
        };
        self.history.push(GenerationRecord {
            generation: self.history.len() as u64,
            used: self.search_used(),
            incumbent_trials,
            incumbent_win_rate: (incumbent_trials > 0)
                .then(|| wins[0] as f64 / incumbent_trials as f64),
            alive_after_round,
        });
        Ok(())
    }

    /// Final-choice scenarios per blocker for a budget of `budget` trial-equivalents.
    fn confirm_trials(&self, budget: f64) -> usize {
        if !self.settings.final_choice {
            return 0;
        }
        let share = (self.settings.confirm_fraction * budget / 2.0).ceil() as usize;
        share.max(self.settings.min_confirm_trials)
    }

    /// Trial-equivalents kept for the final choice of a budget of `budget`: both blockers' trials,
    /// [`confirm_trials`](Self::confirm_trials) without its rounding, at the search's mean trial
    /// length so far (the step limit before any trial).
    ///
    /// It depends on the search's state only through the generations played, and it grows slower
    /// than the budget (`confirm_fraction < 0.5` and trials of at most 3000 steps, 5/3 of a
    /// trial-equivalent), so the generations a budget gets do not depend on the budgets asked
    /// before it.
    fn confirm_reserve(&self, budget: f64) -> f64 {
        if !self.settings.final_choice {
            return 0.0;
        }
        let mean_steps = if self.search_trials == 0 {
            f64::from(self.game.max_steps)
        } else {
            self.search_steps as f64 / self.search_trials as f64
        };
        let per_blocker = (self.settings.confirm_fraction * budget / 2.0)
            .max(self.settings.min_confirm_trials as f64);
        2.0 * per_blocker * mean_steps / crate::learner::STEPS_PER_TRIAL_EQUIVALENT
    }

    /// The final choice between the incumbent and the interceptor on the first `n` final-choice
    /// scenarios; those already played for this budget are not played again.
    fn choose(&mut self, n: usize) -> Result<(), LabError> {
        let incumbent = self.search.incumbent().to_vec();
        let played_so_far = self.confirm_played[0].len();
        if n > played_so_far {
            let policies = [self.policy_of(&self.start)?, self.policy_of(&incumbent)?];
            let seeds = final_choice_seeds(self.seed, n);
            let played = self.play_all(&policies, &seeds[played_so_far..])?;
            for (all, new) in self.confirm_played.iter_mut().zip(played) {
                all.extend(new);
            }
        }
        self.confirm_steps = self
            .confirm_played
            .iter()
            .flatten()
            .map(|r| u64::from(r.steps))
            .sum();
        let wins = |results: &[Played]| -> Vec<f64> {
            results.iter().map(|r| f64::from(u8::from(r.won))).collect()
        };
        let choice = rl::choose_final(
            &self.start,
            &incumbent,
            &wins(&self.confirm_played[0][..n]),
            &wins(&self.confirm_played[1][..n]),
            self.settings.z,
        )?;
        self.confirm_trials_played = n;
        self.shipped = choice.point.clone();
        self.final_choice = Some(choice);
        Ok(())
    }
}

/// One trial of `policy` from `seed`: its outcome and steps, and its decisions when `keep_decisions`.
fn play_trial(
    game: &GameConfig,
    policy: &OptionsPolicy,
    seed: u64,
    keep_decisions: bool,
) -> Result<(Played, Vec<DecisionRecord>), LabError> {
    let mut brain = policy.brain(game)?;
    let report = run_trial(game, &mut brain, seed, false)?;
    let decisions = if keep_decisions {
        brain.last_trial_decisions().to_vec()
    } else {
        Vec::new()
    };
    let played = Played {
        won: report.outcome.is_goal(),
        steps: report.steps,
    };
    Ok((played, decisions))
}

/// Search scenarios `trials` of the replica `seed`: training seeds below [`CONFIRMATION_SEED_BASE`].
pub fn search_seeds(seed: u64, trials: std::ops::Range<usize>) -> Vec<u64> {
    trials
        .map(|k| training_trial_seed(seed, k) % CONFIRMATION_SEED_BASE)
        .collect()
}

/// The first `n` final-choice scenarios of the replica `seed`: training seeds from
/// [`CONFIRMATION_SEED_BASE`] up to the held-out base, never a search scenario.
pub fn final_choice_seeds(seed: u64, n: usize) -> Vec<u64> {
    let span = crate::evaluation::HELD_OUT_SEED_BASE - CONFIRMATION_SEED_BASE;
    (0..n)
        .map(|k| CONFIRMATION_SEED_BASE + training_trial_seed(seed ^ CONFIRMATION_STREAM, k) % span)
        .collect()
}

/// The interceptor's preferences (1 for it, 0 for the others) repeated for `rules` rules.
fn interceptor_pattern(options: usize, rules: usize) -> Vec<f64> {
    (0..rules * options)
        .map(|i| {
            if i % options == strategies::blocker::options::INTERCEPTOR_OPTION {
                1.0
            } else {
                0.0
            }
        })
        .collect()
}

impl BlockerLearner for PolicySearchLearner {
    fn name(&self) -> String {
        self.settings.name.clone()
    }

    /// The search's trial-equivalents plus those of the final choices made for the last budget:
    /// the search is the same whatever budgets were asked before, so this is what a run given only
    /// the last budget uses.
    fn used(&self) -> f64 {
        trial_equivalents(self.search_steps + self.confirm_steps)
    }

    fn advance_to(&mut self, budget: f64) -> Result<(), LabError> {
        crate::learner::check_budget(budget)?;
        if self.used() >= budget {
            return Ok(());
        }
        // Generations while the search and the final choice's reserve fall short of the budget:
        // a rule of the generations played alone, so a budget gets the same search whatever was
        // asked before it.
        while self.search_used() + self.confirm_reserve(budget) < budget {
            self.run_step()?;
        }
        self.confirm_played = [Vec::new(), Vec::new()];
        self.confirm_steps = 0;
        let mut confirm = self.confirm_trials(budget);
        if confirm == 0 {
            // No final choice: the search used the whole budget (its reserve is 0).
            self.shipped = self.search.incumbent().to_vec();
            return Ok(());
        }
        loop {
            self.choose(confirm)?;
            let short = budget - self.used();
            if short <= 0.0 {
                return Ok(());
            }
            // The final choice's trials were shorter than reserved: more fresh final-choice
            // scenarios, at the length its trials have had, until the budget is used.
            let mean_pair_steps = self.confirm_steps as f64 / confirm as f64;
            let more = (short * crate::learner::STEPS_PER_TRIAL_EQUIVALENT
                / mean_pair_steps.max(1.0))
            .ceil()
            .max(1.0) as usize;
            confirm += more;
        }
    }

    fn brain(&self, game: &GameConfig) -> Result<Box<dyn BlockerBrain>, LabError> {
        Ok(self.policy()?.boxed_brain(game)?)
    }

    fn describe(&self) -> String {
        let choice = match &self.final_choice {
            Some(c) if c.adopted => format!(
                "adopted the search's incumbent (paired gain {:+.3}, SE {:.3}, over the interceptor on {} fresh training seeds)",
                c.gain.mean, c.gain.standard_error, self.confirm_trials_played
            ),
            Some(c) => format!(
                "kept the interceptor (incumbent's paired gain {:+.3}, SE {:.3}, on {} fresh training seeds)",
                c.gain.mean, c.gain.standard_error, self.confirm_trials_played
            ),
            None if self.shipped == self.start => {
                "the interceptor (nothing searched yet)".to_owned()
            }
            None => "the search's incumbent, unconfirmed".to_owned(),
        };
        let steps = match self.intensifier() {
            Some(search) => format!(
                "{} challengers, {} kept, {} trials replayed from the record",
                search.challengers(),
                search.accepted(),
                self.replayed_trials
            ),
            None => format!("{} generations", self.history.len()),
        };
        format!(
            "{} (learned by {:?} policy search, {}, {:.0} trial-equivalents): {}; {}",
            self.settings.name,
            self.settings.method,
            steps,
            self.used(),
            choice,
            self.policy()
                .map_or_else(|e| format!("invalid policy: {e}"), |p| p.summary())
        )
    }
}
