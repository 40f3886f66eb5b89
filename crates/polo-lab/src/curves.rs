//! Learning curves (issue "The learner finds the blocker", item 5): each learner's paired gain over
//! the interceptor against the budget in trial-equivalents, on a log axis, over replicas, on the
//! first tuning seeds, with today's shipped policy's gain as a horizontal line.
//!
//! At each budget of [`CurveSettings::budgets`] the learner of each replica is advanced
//! ([`BlockerLearner::advance_to`]) and its current brain plays the first
//! [`CurveSettings::tuning_trials`] tuning seeds; the interceptor plays them once, and every gain is
//! paired with those results. Replicas and budgets run in order and every evaluation is seeded, so
//! the curves do not depend on the thread count.

use std::sync::Mutex;

use serde::{Deserialize, Serialize};
use strategies::BlockerBrain;
use strategies::blocker::{BlockerKind, Policy};
use strategies::game::GameConfig;

use crate::error::LabError;
use crate::evaluation::{
    MAX_TRIALS, PairedComparison, TUNING_SEEDS, TrialResult, Z_95, play, play_brains,
};
use crate::learner::BlockerLearner;

/// Makes the learner of a name for a replica seed (see [`crate::ladder::learner_by_name`]).
pub type LearnerFactory<'a> = dyn Fn(&str, u64) -> Result<Box<dyn BlockerLearner>, LabError> + 'a;

/// The budgets of a log axis: 1, 3 times each power of ten from `10^3` up to `max_budget`
/// (trial-equivalents).
///
/// # Errors
/// [`LabError::InvalidParameter`] unless `max_budget` is finite and at least `10^3`.
pub fn log_budgets(max_budget: f64) -> Result<Vec<f64>, LabError> {
    if !(max_budget.is_finite() && max_budget >= 1e3) {
        return Err(LabError::parameter(
            "max budget",
            max_budget,
            "finite and at least 1000 trial-equivalents",
        ));
    }
    let mut budgets = Vec::new();
    let mut decade = 1e3;
    while decade <= max_budget {
        budgets.push(decade);
        if 3.0 * decade <= max_budget {
            budgets.push(3.0 * decade);
        }
        decade *= 10.0;
    }
    Ok(budgets)
}

/// What a curve study runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurveSettings {
    /// Learner names (see [`crate::ladder::learner_by_name`]), in order.
    pub learners: Vec<String>,
    /// Replica seeds (training seeds of each learner's run), in order, distinct.
    pub replica_seeds: Vec<u64>,
    /// Budgets (trial-equivalents), increasing, each finite and > 0.
    pub budgets: Vec<f64>,
    /// Tuning seeds each checkpoint plays (the first of [`TUNING_SEEDS`] onwards), at least 1.
    pub tuning_trials: u64,
    /// Worker threads (the curves do not depend on it).
    pub threads: usize,
}

impl CurveSettings {
    /// Checks the lists and counts.
    ///
    /// # Errors
    /// [`LabError::Empty`] for an empty list, [`LabError::DuplicateSeed`], [`LabError::InvalidParameter`]
    /// for a bad or non-increasing budget, [`LabError::ZeroCount`] or [`LabError::TooManyTrials`] for
    /// the tuning trials.
    pub fn validate(&self) -> Result<(), LabError> {
        if self.learners.is_empty() {
            return Err(LabError::Empty {
                what: "the curves' learners",
            });
        }
        if self.replica_seeds.is_empty() {
            return Err(LabError::Empty {
                what: "the curves' replica seeds",
            });
        }
        if self.budgets.is_empty() {
            return Err(LabError::Empty {
                what: "the curves' budgets",
            });
        }
        for (i, &seed) in self.replica_seeds.iter().enumerate() {
            if self.replica_seeds[..i].contains(&seed) {
                return Err(LabError::DuplicateSeed { seed });
            }
        }
        let mut previous = 0.0;
        for &b in &self.budgets {
            if !(b.is_finite() && b > previous) {
                return Err(LabError::parameter(
                    "curve budget",
                    b,
                    "finite, > 0 and above the previous budget",
                ));
            }
            previous = b;
        }
        if self.tuning_trials == 0 {
            return Err(LabError::ZeroCount {
                name: "tuning trials",
            });
        }
        if self.tuning_trials > MAX_TRIALS {
            return Err(LabError::TooManyTrials {
                what: "curve checkpoint",
                trials: self.tuning_trials,
                max: MAX_TRIALS,
            });
        }
        Ok(())
    }

    /// The tuning seeds every checkpoint plays.
    pub fn tuning_seeds(&self) -> std::ops::Range<u64> {
        TUNING_SEEDS.start..TUNING_SEEDS.start + self.tuning_trials
    }
}

/// One checkpoint of one replica of one learner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// The learner's name.
    pub learner: String,
    /// The replica's seed.
    pub replica_seed: u64,
    /// The budget asked (trial-equivalents).
    pub budget: f64,
    /// The trial-equivalents the learner had used (at least the budget).
    pub used: f64,
    /// The offence's win rate with the learner's brain on the tuning seeds.
    pub win_rate: f64,
    /// Its win rate minus the interceptor's, paired over the tuning seeds.
    pub gain: f64,
    /// Standard error of the paired gain.
    pub standard_error: f64,
    /// Seeds won with the learner's brain only.
    pub learner_only: u64,
    /// Seeds won with the interceptor only.
    pub interceptor_only: u64,
    /// The learner's own description of its policy.
    pub describe: String,
}

/// One learner at one budget over its replicas.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurveSummary {
    /// The learner's name.
    pub learner: String,
    /// The budget asked (trial-equivalents).
    pub budget: f64,
    /// Replicas.
    pub replicas: usize,
    /// Mean trial-equivalents used.
    pub mean_used: f64,
    /// Mean paired gain over the replicas.
    pub mean_gain: f64,
    /// Lowest replica's gain.
    pub min_gain: f64,
    /// Highest replica's gain.
    pub max_gain: f64,
    /// Sample standard deviation of the replicas' gains (0 for one replica).
    pub sd_gain: f64,
}

/// A horizontal reference line: a fixed policy's paired gain over the interceptor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceLine {
    /// What it is.
    pub name: String,
    /// Offence win rate with it.
    pub win_rate: f64,
    /// Paired gain over the interceptor.
    pub gain: f64,
    /// Standard error of the gain.
    pub standard_error: f64,
}

/// A finished curve study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curves {
    /// What ran.
    pub settings: CurveSettings,
    /// Step limit of the game's trials.
    pub max_steps: u32,
    /// The offence's win rate with the interceptor on the tuning seeds.
    pub interceptor_win_rate: f64,
    /// Today's shipped policy, when it was played.
    pub shipped: Option<ReferenceLine>,
    /// Every checkpoint, in run order.
    pub points: Vec<CurvePoint>,
    /// Every learner at every budget, in run order.
    pub summaries: Vec<CurveSummary>,
}

/// The paired gain of `results` over the interceptor's, with its standard error.
fn paired(
    results: &[TrialResult],
    interceptor: &[TrialResult],
) -> Result<PairedComparison, LabError> {
    PairedComparison::new("learner", results, "interceptor", interceptor)
}

/// Standard error of a comparison's difference, from its 95% interval.
fn standard_error(c: &PairedComparison) -> f64 {
    (c.ci95.1 - c.ci95.0) / (2.0 * Z_95)
}

/// Win rate of a list of results.
fn win_rate(results: &[TrialResult]) -> f64 {
    results.iter().filter(|r| r.won()).count() as f64 / results.len().max(1) as f64
}

/// Plays `learner`'s current brain on `seeds`, handing the learner to the workers behind a lock
/// (brains are built one at a time; the trials run in parallel).
fn play_learner(
    game: &GameConfig,
    learner: Box<dyn BlockerLearner>,
    seeds: std::ops::Range<u64>,
    threads: usize,
) -> (Box<dyn BlockerLearner>, Result<Vec<TrialResult>, LabError>) {
    let cell = Mutex::new(learner);
    let results = play_brains(
        game,
        seeds,
        threads,
        &|| -> Result<Box<dyn BlockerBrain>, LabError> {
            let learner = cell
                .lock()
                .map_err(|_| LabError::Internal("a curve worker poisoned the learner's lock"))?;
            learner.brain(game)
        },
    );
    let learner = match cell.into_inner() {
        Ok(learner) => learner,
        Err(poisoned) => poisoned.into_inner(),
    };
    (learner, results)
}

/// Runs the curve study: every learner (made by `make(name, replica_seed)`), every replica, every
/// budget, paired with the interceptor on the tuning seeds; `shipped` (today's policy) is played
/// once as the reference line when given. `on_point` sees the study so far after each checkpoint is
/// measured (its last point the new one), so a caller can keep every finished checkpoint of a study
/// that is interrupted.
///
/// # Errors
/// Invalid settings, and any error of a learner or of the game.
pub fn run_curves(
    game: &GameConfig,
    settings: &CurveSettings,
    make: &LearnerFactory<'_>,
    shipped: Option<&Policy>,
    on_point: &mut dyn FnMut(&Curves),
) -> Result<Curves, LabError> {
    settings.validate()?;
    game.validate()?;
    let seeds = settings.tuning_seeds();
    let threads = settings.threads.max(1);
    let interceptor = play(game, BlockerKind::HandCoded, None, seeds.clone(), threads)?;
    let shipped = shipped
        .map(|policy| -> Result<ReferenceLine, LabError> {
            let results = play(
                game,
                BlockerKind::Learned,
                Some(policy),
                seeds.clone(),
                threads,
            )?;
            let c = paired(&results, &interceptor)?;
            Ok(ReferenceLine {
                name: "today's shipped policy (selected)".to_owned(),
                win_rate: win_rate(&results),
                gain: c.difference,
                standard_error: standard_error(&c),
            })
        })
        .transpose()?;
    let mut curves = Curves {
        settings: settings.clone(),
        max_steps: game.max_steps,
        interceptor_win_rate: win_rate(&interceptor),
        shipped,
        points: Vec::new(),
        summaries: Vec::new(),
    };
    for name in &settings.learners {
        for &replica_seed in &settings.replica_seeds {
            let mut learner = make(name, replica_seed)?;
            for &budget in &settings.budgets {
                learner.advance_to(budget)?;
                let (back, results) = play_learner(game, learner, seeds.clone(), threads);
                learner = back;
                let results = results?;
                let c = paired(&results, &interceptor)?;
                let point = CurvePoint {
                    learner: name.clone(),
                    replica_seed,
                    budget,
                    used: learner.used(),
                    win_rate: win_rate(&results),
                    gain: c.difference,
                    standard_error: standard_error(&c),
                    learner_only: c.first_only,
                    interceptor_only: c.second_only,
                    describe: learner.describe(),
                };
                curves.points.push(point);
                curves.summaries = summarise(&settings.learners, &settings.budgets, &curves.points);
                on_point(&curves);
            }
        }
    }
    Ok(curves)
}

/// Every learner at every budget over its replicas' points.
pub fn summarise(learners: &[String], budgets: &[f64], points: &[CurvePoint]) -> Vec<CurveSummary> {
    let mut out = Vec::new();
    for name in learners {
        for &budget in budgets {
            let at: Vec<&CurvePoint> = points
                .iter()
                .filter(|p| &p.learner == name && p.budget == budget)
                .collect();
            if at.is_empty() {
                continue;
            }
            let n = at.len() as f64;
            let mean = at.iter().map(|p| p.gain).sum::<f64>() / n;
            let sd = if at.len() > 1 {
                (at.iter().map(|p| (p.gain - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
            } else {
                0.0
            };
            out.push(CurveSummary {
                learner: name.clone(),
                budget,
                replicas: at.len(),
                mean_used: at.iter().map(|p| p.used).sum::<f64>() / n,
                mean_gain: mean,
                min_gain: at.iter().map(|p| p.gain).fold(f64::INFINITY, f64::min),
                max_gain: at.iter().map(|p| p.gain).fold(f64::NEG_INFINITY, f64::max),
                sd_gain: sd,
            });
        }
    }
    out
}

/// Header of [`Curves::points_csv`].
pub const CURVES_CSV_HEADER: &str = "learner,replica_seed,budget,used,win_rate,gain,standard_error,learner_only,interceptor_only,describe";

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

impl Curves {
    /// Every checkpoint as CSV ([`CURVES_CSV_HEADER`], then one line per point).
    pub fn points_csv(&self) -> String {
        let mut out = format!("{CURVES_CSV_HEADER}\n");
        for p in &self.points {
            out.push_str(&format!(
                "{},{},{},{:.3},{:.6},{:.6},{:.6},{},{},{}\n",
                csv_field(&p.learner),
                p.replica_seed,
                p.budget,
                p.used,
                p.win_rate,
                p.gain,
                p.standard_error,
                p.learner_only,
                p.interceptor_only,
                csv_field(&p.describe)
            ));
        }
        out
    }

    /// A study read back from [`to_json`](Self::to_json)'s text; its summaries are recomputed from
    /// its points, so an edited summary cannot disagree with them.
    ///
    /// # Errors
    /// [`LabError::Decode`] for text that is not a study, and [`merge`](Self::merge)'s checks.
    pub fn from_json(text: &str) -> Result<Self, LabError> {
        let curves: Self = serde_json::from_str(text).map_err(|source| LabError::Decode {
            what: "learning-curves study",
            source,
        })?;
        Self::merge(vec![curves])
    }

    /// One study out of studies run apart (one learner per process, or per machine) on the same
    /// tuning seeds and game: their points side by side, their learners, replica seeds and budgets
    /// joined in first-seen order (budgets ascending), the summaries recomputed.
    ///
    /// # Errors
    /// [`LabError::Empty`] for no study; [`LabError::Corrupt`] when the studies played different
    /// tuning seeds, trial caps or interceptor results (they would not be paired with each other), a
    /// point names a learner its study does not list, or one learner, replica and budget appears
    /// twice.
    pub fn merge(parts: Vec<Self>) -> Result<Self, LabError> {
        let mut parts = parts.into_iter();
        let Some(mut merged) = parts.next() else {
            return Err(LabError::Empty {
                what: "the studies to merge",
            });
        };
        for part in parts {
            if part.settings.tuning_trials != merged.settings.tuning_trials
                || part.max_steps != merged.max_steps
                || part.interceptor_win_rate.to_bits() != merged.interceptor_win_rate.to_bits()
            {
                return Err(LabError::Corrupt {
                    what: "learning-curves studies",
                    reason: "they were not played on the same tuning seeds and game",
                });
            }
            for name in part.settings.learners {
                if !merged.settings.learners.contains(&name) {
                    merged.settings.learners.push(name);
                }
            }
            for seed in part.settings.replica_seeds {
                if !merged.settings.replica_seeds.contains(&seed) {
                    merged.settings.replica_seeds.push(seed);
                }
            }
            merged.settings.budgets.extend(part.settings.budgets);
            merged.settings.threads = merged.settings.threads.max(part.settings.threads);
            if merged.shipped.is_none() {
                merged.shipped = part.shipped;
            }
            merged.points.extend(part.points);
        }
        merged.settings.budgets.sort_by(f64::total_cmp);
        merged.settings.budgets.dedup();
        for (i, p) in merged.points.iter().enumerate() {
            if !merged.settings.learners.contains(&p.learner) {
                return Err(LabError::Corrupt {
                    what: "learning-curves study",
                    reason: "a point names a learner the study does not list",
                });
            }
            let twice = merged.points[..i].iter().any(|q| {
                q.learner == p.learner
                    && q.replica_seed == p.replica_seed
                    && q.budget.to_bits() == p.budget.to_bits()
            });
            if twice {
                return Err(LabError::Corrupt {
                    what: "learning-curves studies",
                    reason: "one learner, replica and budget appears twice",
                });
            }
        }
        merged.summaries = summarise(
            &merged.settings.learners,
            &merged.settings.budgets,
            &merged.points,
        );
        Ok(merged)
    }

    /// The study as pretty JSON (settings, reference lines, points, summaries).
    ///
    /// # Errors
    /// [`LabError::Encode`] if serialisation fails.
    pub fn to_json(&self) -> Result<String, LabError> {
        serde_json::to_string_pretty(self).map_err(|e| LabError::Encode {
            what: "learning curves",
            source: Box::new(e),
        })
    }
}
