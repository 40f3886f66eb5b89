//! A multi-seed study: every replica of a training run evaluated on the same seeds, with its learning
//! trends (Figs. 14 and 15, slopes and standard errors) and paired comparisons against the hand-coded
//! interceptor and the two control rows (FORWARD everywhere and a shuffled table through the same
//! controller). A learned policy that does not beat both controls has learned nothing.
//!
//! [`probe`] measures the interceptor's hand-written neighbours the same way: how much better a blocker
//! within reach of simple changes can be, against the resolution of a paired test.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::evaluation::{EvalRow, PairedComparison, TrialResult, play, play_brains};
use crate::played::PlayedPolicies;
use crate::training::TrialSummary;
use crate::trend::TrendLine;
use strategies::blocker::{BlockerKind, InterceptorVariant, Policy, SHUFFLE_SEED, VariantBlocker};
use strategies::game::GameConfig;

/// Standard errors a trend must clear to count as rising or falling.
pub const TREND_SE: f64 = 2.0;
/// Significance level of the paired McNemar tests.
pub const ALPHA: f64 = 0.05;

/// A replica's learning curves, trial by trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LearningCurve {
    /// Everything the learner received per trial (Fig. 14 as trained).
    pub total_reward: Vec<f64>,
    /// The paper's four reward terms only per trial (Fig. 14 without shaping).
    pub paper_reward: Vec<f64>,
    /// Steps to win per trial, the step limit when defended (Fig. 15).
    pub steps_to_win: Vec<u32>,
}

impl LearningCurve {
    /// The curves of a training history with step limit `max_steps`.
    pub fn from_history(history: &[TrialSummary], max_steps: u32) -> Self {
        Self {
            total_reward: history.iter().map(|t| t.total_reward).collect(),
            paper_reward: history.iter().map(|t| t.paper_reward).collect(),
            steps_to_win: history.iter().map(|t| t.steps_to_win(max_steps)).collect(),
        }
    }
}

fn trend(values: impl Iterator<Item = f64>) -> Result<TrendLine, LabError> {
    let points: Vec<(f64, f64)> = values.enumerate().map(|(i, y)| (i as f64, y)).collect();
    TrendLine::fit(&points)
}

/// One replica of the study.
#[derive(Clone, Debug)]
pub struct ReplicaStudy {
    /// The replica's training seed.
    pub seed: u64,
    /// Fig. 14 trend (per trial) of everything the learner received.
    pub fig14: TrendLine,
    /// Fig. 14 trend with the paper's four reward terms only.
    pub fig14_paper: TrendLine,
    /// Fig. 15 trend of steps to win (per trial).
    pub fig15: TrendLine,
    /// The distance (m) beyond which the learned blocker pushes the disk, `None` if it never does.
    pub support: Option<f64>,
    /// The learned blocker's shift of the blocking point toward the disk's side, m (0: the
    /// interceptor's point).
    pub block_lateral: f64,
    /// Which of the distinct learned policies the baseline has studied this replica's is, in order of
    /// first appearance: replicas with the same index play the same trials.
    pub policy_index: usize,
    /// The learned blocker on the evaluation seeds.
    pub learned: EvalRow,
    /// Learned minus the hand-coded interceptor.
    pub vs_handcoded: PairedComparison,
    /// Learned minus FORWARD everywhere.
    pub vs_forward: PairedComparison,
    /// Learned minus the shuffled table.
    pub vs_shuffled: PairedComparison,
}

impl ReplicaStudy {
    /// Beats both controls with `p < ALPHA`.
    pub fn beats_controls(&self) -> bool {
        self.vs_forward.first_better(ALPHA) && self.vs_shuffled.first_better(ALPHA)
    }
}

/// Evaluation results shared by every replica: the interceptor's trials on the study's seeds.
#[derive(Clone, Debug)]
pub struct StudyBaseline {
    /// The game evaluated.
    pub game: GameConfig,
    /// The evaluation seeds.
    pub seeds: Range<u64>,
    /// The hand-coded interceptor on those seeds.
    pub handcoded: Vec<TrialResult>,
    /// Worker threads of the evaluations.
    pub threads: usize,
    /// Policies already played on the seeds, with their trials: a policy met again (the FORWARD
    /// control of every replica, the shuffled control of rules that never depart from FORWARD,
    /// replicas that adopted the same policy) is not played twice.
    played: PlayedPolicies<Vec<TrialResult>>,
    /// The distinct learned policies studied, in order of first appearance.
    learned_policies: Vec<Policy>,
}

impl StudyBaseline {
    /// Plays the interceptor on `seeds`.
    ///
    /// # Errors
    /// As [`play`].
    pub fn new(game: GameConfig, seeds: Range<u64>, threads: usize) -> Result<Self, LabError> {
        let handcoded = play(&game, BlockerKind::HandCoded, None, seeds.clone(), threads)?;
        Ok(Self {
            game,
            seeds,
            handcoded,
            threads,
            played: PlayedPolicies::default(),
            learned_policies: Vec::new(),
        })
    }

    /// The trials of `policy`'s controller on the seeds, played once per distinct policy.
    fn play_policy(&mut self, policy: Policy) -> Result<Vec<TrialResult>, LabError> {
        self.played.keep_for(self.seeds.clone());
        if let Some(trials) = self.played.get(&policy) {
            return Ok(trials.clone());
        }
        let trials = play(
            &self.game,
            BlockerKind::Learned,
            Some(&policy),
            self.seeds.clone(),
            self.threads,
        )?;
        self.played.insert(policy, trials.clone());
        Ok(trials)
    }

    /// Evaluates one replica: its policy and controls on the shared seeds, and its learning trends.
    ///
    /// # Errors
    /// Curves of fewer than two trials, or any evaluation error.
    pub fn study(
        &mut self,
        seed: u64,
        policy: &Policy,
        curve: &LearningCurve,
    ) -> Result<ReplicaStudy, LabError> {
        let policy_index = match self.learned_policies.iter().position(|p| p == policy) {
            Some(i) => i,
            None => {
                self.learned_policies.push(policy.clone());
                self.learned_policies.len() - 1
            }
        };
        let learned = self.play_policy(policy.clone())?;
        let shuffled = self.play_policy(policy.shuffled(SHUFFLE_SEED))?;
        let forward = self.play_policy(policy.forward_everywhere())?;
        let paired = |other: &[TrialResult], name: &str| {
            PairedComparison::new("learned", &learned, name, other)
        };
        Ok(ReplicaStudy {
            seed,
            fig14: trend(curve.total_reward.iter().copied())?,
            fig14_paper: trend(curve.paper_reward.iter().copied())?,
            fig15: trend(curve.steps_to_win.iter().map(|&s| f64::from(s)))?,
            support: policy.support.map(|s| s.beyond),
            block_lateral: policy.block_lateral,
            policy_index,
            learned: EvalRow::from_results("learned", &learned)?,
            vs_handcoded: paired(&self.handcoded, "handcoded")?,
            vs_forward: paired(&forward, "forward")?,
            vs_shuffled: paired(&shuffled, "shuffled")?,
        })
    }
}

/// What the study found over its replicas (the counts are of replicas).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// Replicas studied.
    pub replicas: usize,
    /// Replicas whose learned blocker beats the interceptor with `p < ALPHA`.
    pub beat_handcoded: usize,
    /// Mean paired difference learned minus interceptor (win-rate points as a fraction).
    pub mean_difference: f64,
    /// Smallest and largest paired difference.
    pub difference_range: (f64, f64),
    /// Replicas beating both controls with `p < ALPHA`.
    pub beat_controls: usize,
    /// Replicas whose Fig. 15 trend falls below `-TREND_SE` standard errors.
    pub fig15_falls: usize,
    /// Replicas whose Fig. 14 trend with the paper's terms only rises above `+TREND_SE` standard errors.
    pub fig14_paper_rises: usize,
    /// Replicas whose Fig. 14 trend as trained (with shaping) rises above `+TREND_SE` standard errors.
    pub fig14_rises: usize,
    /// Mean learned win rate.
    pub mean_win_rate: f64,
    /// The interceptor's win rate on the same seeds.
    pub handcoded_win_rate: f64,
    /// Mean over the replicas of the smallest difference against the interceptor that their number of
    /// discordant seeds lets the McNemar test call significant at `ALPHA`
    /// ([`PairedComparison::detectable_difference`]); `None` if no replica could be significant at all.
    #[serde(default)]
    pub mean_detectable_difference: Option<f64>,
    /// Distinct learned policies among the replicas: replicas that adopted the same policy play the
    /// same trials, so their verdicts are not independent.
    #[serde(default)]
    pub distinct_policies: usize,
}

fn mean_detectable_difference(replicas: &[ReplicaStudy]) -> Option<f64> {
    let detectable: Vec<f64> = replicas
        .iter()
        .filter_map(|r| r.vs_handcoded.detectable_difference(ALPHA))
        .collect();
    (!detectable.is_empty()).then(|| detectable.iter().sum::<f64>() / detectable.len() as f64)
}

impl StudySummary {
    /// The summary of `replicas` against `baseline`.
    ///
    /// # Errors
    /// No replica.
    pub fn new(baseline: &StudyBaseline, replicas: &[ReplicaStudy]) -> Result<Self, LabError> {
        if replicas.is_empty() {
            return Err(LabError::Empty {
                what: "the study's replica list",
            });
        }
        let n = replicas.len();
        let count = |f: &dyn Fn(&ReplicaStudy) -> bool| replicas.iter().filter(|r| f(r)).count();
        let diffs: Vec<f64> = replicas.iter().map(|r| r.vs_handcoded.difference).collect();
        let hand = EvalRow::from_results("handcoded", &baseline.handcoded)?;
        Ok(Self {
            replicas: n,
            beat_handcoded: count(&|r| r.vs_handcoded.first_better(ALPHA)),
            mean_difference: diffs.iter().sum::<f64>() / n as f64,
            difference_range: (
                diffs.iter().copied().fold(f64::INFINITY, f64::min),
                diffs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
            beat_controls: count(&|r| r.beats_controls()),
            fig15_falls: count(&|r| r.fig15.falls_beyond(TREND_SE)),
            fig14_paper_rises: count(&|r| r.fig14_paper.rises_beyond(TREND_SE)),
            fig14_rises: count(&|r| r.fig14.rises_beyond(TREND_SE)),
            mean_win_rate: replicas.iter().map(|r| r.learned.win_rate).sum::<f64>() / n as f64,
            handcoded_win_rate: hand.win_rate,
            mean_detectable_difference: mean_detectable_difference(replicas),
            distinct_policies: {
                let mut indices: Vec<usize> = replicas.iter().map(|r| r.policy_index).collect();
                indices.sort_unstable();
                indices.dedup();
                indices.len()
            },
        })
    }
}

/// One member of the interceptor's family ([`InterceptorVariant::family`]) as measured by [`probe`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProbeRow {
    /// The member's win rate and steps.
    pub row: EvalRow,
    /// The member against the interceptor (the family's first member), seed by seed.
    pub vs_interceptor: PairedComparison,
}

/// Plays every member of `family` (the first is the reference, normally the interceptor) on `seeds`
/// and pairs each with the first; `progress` is told each member's name before it plays.
///
/// # Errors
/// An empty family or seed range, an invalid member, or any error of the game.
pub fn probe(
    game: &GameConfig,
    family: &[(String, InterceptorVariant)],
    seeds: Range<u64>,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Vec<ProbeRow>, LabError> {
    let Some((reference_name, _)) = family.first() else {
        return Err(LabError::Empty {
            what: "the probe's blocker family",
        });
    };
    let mut played: Vec<(String, Vec<TrialResult>)> = Vec::with_capacity(family.len());
    for (name, variant) in family {
        progress(name);
        let results = play_brains(game, seeds.clone(), threads, &|| {
            Ok(Box::new(VariantBlocker::new(*variant, game)?))
        })?;
        played.push((name.clone(), results));
    }
    let reference = &played[0].1;
    played
        .iter()
        .map(|(name, results)| {
            Ok(ProbeRow {
                row: EvalRow::from_results(name, results)?,
                vs_interceptor: PairedComparison::new(name, results, reference_name, reference)?,
            })
        })
        .collect()
}
