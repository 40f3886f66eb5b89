//! Per-trial learning curves: the CSV of a training run and the paper's Figs. 14 and 15.

use polo_lab::TrialSummary;

use super::{LineChart, ReportError, Table};

/// What a learning-curve report needs from one training trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialPoint {
    /// Trial number, counting from 1.
    pub trial: usize,
    /// Sum of everything the learner received over the trial (dimensionless).
    pub total_reward: f64,
    /// Sum of the paper's four reward terms only; `None` in files written before the column existed.
    pub paper_reward: Option<f64>,
    /// Control steps the trial lasted (0.1 s each).
    pub steps: u32,
    /// Whether the offence scored (the trial ended with a goal).
    pub goal: bool,
}

impl TrialPoint {
    /// The outcome word used in the CSV: `goal` or `defended`.
    pub fn outcome_label(&self) -> &'static str {
        if self.goal { "goal" } else { "defended" }
    }

    /// Steps to win as plotted in Fig. 15: the trial length when the offence scored, else `max_steps`.
    pub fn steps_to_win(&self, max_steps: u32) -> u32 {
        if self.goal { self.steps } else { max_steps }
    }
}

/// The points of a training history, trials numbered from 1.
pub fn trial_points(history: &[TrialSummary]) -> Vec<TrialPoint> {
    history
        .iter()
        .map(|s| TrialPoint {
            trial: s.trial + 1,
            total_reward: s.total_reward,
            paper_reward: Some(s.paper_reward),
            steps: s.steps,
            goal: s.outcome.is_goal(),
        })
        .collect()
}

/// The header of [`trials_csv`].
pub const TRIALS_CSV_HEADER: &str = "trial,total_reward,paper_reward,steps,outcome";
/// The header of files written before the `paper_reward` column (still read).
pub const LEGACY_TRIALS_CSV_HEADER: &str = "trial,total_reward,steps,outcome";

/// CSV with one row per trial: `trial,total_reward,paper_reward,steps,outcome` (`paper_reward` empty
/// when unknown).
///
/// Rewards are written in Rust's shortest exact form, so the file round-trips the `f64` bit for bit.
pub fn trials_csv(points: &[TrialPoint]) -> Result<String, ReportError> {
    let mut table = Table::new(TRIALS_CSV_HEADER.split(','));
    for p in points {
        if !p.total_reward.is_finite() || p.paper_reward.is_some_and(|r| !r.is_finite()) {
            return Err(ReportError::InvalidInput(format!(
                "trial {} has a non-finite reward ({}, {:?})",
                p.trial, p.total_reward, p.paper_reward
            )));
        }
        table.push_row([
            p.trial.to_string(),
            p.total_reward.to_string(),
            p.paper_reward.map_or_else(String::new, |r| r.to_string()),
            p.steps.to_string(),
            p.outcome_label().to_string(),
        ])?;
    }
    Ok(table.to_csv())
}

/// Reads a CSV written by [`trials_csv`] back (header checked; typed errors name the bad line).
pub fn parse_trials_csv(text: &str) -> Result<Vec<TrialPoint>, ReportError> {
    let mut lines = text.lines();
    let with_paper = match lines.next() {
        Some(header) if header.trim_end() == TRIALS_CSV_HEADER => true,
        Some(header) if header.trim_end() == LEGACY_TRIALS_CSV_HEADER => false,
        other => {
            return Err(ReportError::InvalidInput(format!(
                "trial CSV header is {other:?}, expected `{TRIALS_CSV_HEADER}`"
            )));
        }
    };
    lines
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(i, line)| {
            let bad = |what: &str| {
                ReportError::InvalidInput(format!("trial CSV line {}: {what}: `{line}`", i + 2))
            };
            let fields: Vec<&str> = line.trim_end().split(',').collect();
            let (trial, reward, paper, steps, outcome) = match (with_paper, &fields[..]) {
                (true, &[t, r, p, s, o]) => (t, r, p, s, o),
                (false, &[t, r, s, o]) => (t, r, "", s, o),
                _ => return Err(bad("wrong number of fields")),
            };
            let total_reward: f64 = reward.parse().map_err(|_| bad("bad total_reward"))?;
            if !total_reward.is_finite() {
                return Err(bad("non-finite total_reward"));
            }
            let paper_reward = match paper {
                "" => None,
                text => Some(
                    text.parse::<f64>()
                        .ok()
                        .filter(|r| r.is_finite())
                        .ok_or_else(|| bad("bad paper_reward"))?,
                ),
            };
            Ok(TrialPoint {
                trial: trial.parse().map_err(|_| bad("bad trial"))?,
                total_reward,
                paper_reward,
                steps: steps.parse().map_err(|_| bad("bad steps"))?,
                goal: match outcome {
                    "goal" => true,
                    "defended" => false,
                    _ => return Err(bad("outcome must be goal or defended")),
                },
            })
        })
        .collect()
}

/// Moving-average window of the learning curves: a twentieth of the run, at least 5 trials.
fn smoothing_window(trials: usize) -> usize {
    (trials / 20).max(5)
}

/// Fig. 14: total reward per trial with its trend line (the paper's rises) and a moving average.
pub fn fig14_chart(points: &[TrialPoint]) -> LineChart {
    let mut chart = LineChart::new(
        "Fig. 14: total reward per trial",
        "trial",
        "total reward",
        points
            .iter()
            .map(|p| (p.trial as f64, p.total_reward))
            .collect(),
    );
    chart.moving_average = Some(smoothing_window(points.len()));
    chart
}

/// Fig. 14 with the paper's four reward terms only (no shaping, which can rise by itself); `None` when
/// some trial has no paper reward (a file written before the column existed).
pub fn fig14_paper_chart(points: &[TrialPoint]) -> Option<LineChart> {
    let data = points
        .iter()
        .map(|p| p.paper_reward.map(|r| (p.trial as f64, r)))
        .collect::<Option<Vec<_>>>()?;
    let mut chart = LineChart::new(
        "Fig. 14, the paper's four reward terms only",
        "trial",
        "total reward (paper terms)",
        data,
    );
    chart.moving_average = Some(smoothing_window(points.len()));
    Some(chart)
}

/// Fig. 15: steps to win per trial, `max_steps` when not won, with its trend line (the paper's falls)
/// and a moving average.
pub fn fig15_chart(points: &[TrialPoint], max_steps: u32) -> LineChart {
    let mut chart = LineChart::new(
        "Fig. 15: time steps to win per trial",
        "trial",
        format!("steps to win ({max_steps} = not won)"),
        points
            .iter()
            .map(|p| (p.trial as f64, f64::from(p.steps_to_win(max_steps))))
            .collect(),
    );
    chart.y_range = Some((0.0, f64::from(max_steps.max(1))));
    chart.moving_average = Some(smoothing_window(points.len()));
    chart
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points() -> Vec<TrialPoint> {
        vec![
            TrialPoint {
                trial: 1,
                total_reward: -1.25,
                paper_reward: Some(-2.0),
                steps: 3000,
                goal: false,
            },
            TrialPoint {
                trial: 2,
                total_reward: 0.1 + 0.2,
                paper_reward: Some(0.5),
                steps: 812,
                goal: true,
            },
            TrialPoint {
                trial: 3,
                total_reward: 4.0,
                paper_reward: None,
                steps: 400,
                goal: true,
            },
        ]
    }

    #[test]
    fn csv_rows_and_exact_rewards() {
        let csv = trials_csv(&points()).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], TRIALS_CSV_HEADER);
        assert_eq!(lines[1], "1,-1.25,-2,3000,defended");
        assert_eq!(lines[2], "2,0.30000000000000004,0.5,812,goal");
        assert_eq!(lines[3], "3,4,,400,goal");
        let reward: f64 = lines[2].split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(reward.to_bits(), (0.1f64 + 0.2).to_bits());
    }

    #[test]
    fn csv_round_trips() {
        let csv = trials_csv(&points()).unwrap();
        assert_eq!(parse_trials_csv(&csv).unwrap(), points());
    }

    #[test]
    fn legacy_csv_without_paper_reward_reads() {
        let legacy = format!("{LEGACY_TRIALS_CSV_HEADER}\n1,-1.25,3000,defended\n");
        let points = parse_trials_csv(&legacy).unwrap();
        assert_eq!(points[0].paper_reward, None);
        assert_eq!(points[0].steps, 3000);
        assert!(parse_trials_csv(&format!("{TRIALS_CSV_HEADER}\n1,2,x,3,goal\n")).is_err());
    }

    #[test]
    fn corrupt_csv_is_an_error() {
        assert!(parse_trials_csv("").is_err());
        assert!(parse_trials_csv("a,b,c,d\n1,2,3,goal\n").is_err());
        let header = format!("{LEGACY_TRIALS_CSV_HEADER}\n");
        assert!(parse_trials_csv(&format!("{header}1,2,3\n")).is_err());
        assert!(parse_trials_csv(&format!("{header}1,x,3,goal\n")).is_err());
        assert!(parse_trials_csv(&format!("{header}1,NaN,3,goal\n")).is_err());
        assert!(parse_trials_csv(&format!("{header}1,2,3,won\n")).is_err());
        let err = parse_trials_csv(&format!("{header}1,2,3,goal\n2,2,-3,goal\n")).unwrap_err();
        assert!(err.to_string().contains("line 3"), "{err}");
    }

    #[test]
    fn csv_rejects_nan() {
        let mut p = points();
        p[1].total_reward = f64::NAN;
        assert!(trials_csv(&p).is_err());
    }

    #[test]
    fn fig15_plots_cap_when_not_won() {
        let chart = fig15_chart(&points(), 3000);
        assert_eq!(
            chart.points,
            vec![(1.0, 3000.0), (2.0, 812.0), (3.0, 400.0)]
        );
        assert!(chart.trend().unwrap().slope < 0.0);
        assert!(chart.to_svg().unwrap().contains("Fig. 15"));
    }

    #[test]
    fn fig14_plots_total_reward() {
        let chart = fig14_chart(&points());
        assert_eq!(chart.points[0], (1.0, -1.25));
        assert!(chart.trend().unwrap().slope > 0.0);
    }
}
