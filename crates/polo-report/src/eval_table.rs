//! The evaluation table: one row per blocker, as terminal text, Markdown or CSV.

use super::{ReportError, Table};
use strategies::evaluation::EvalRow;

/// Column titles of [`eval_table`].
pub const EVAL_COLUMNS: [&str; 10] = [
    "blocker",
    "trials",
    "goals",
    "defended",
    "win rate",
    "95% CI low",
    "95% CI high",
    "mean steps to goal",
    "median steps to goal",
    "mean reward",
];

/// The table of evaluation rows: the offence's win rate with its 95% Wilson interval, mean and median
/// steps to goal over won trials (`-` without wins), the outcome breakdown (goals, defended) and the
/// blocker's mean total reward.
///
/// Errors when a row is inconsistent (goals plus defended differ from the trial count, or a non-finite rate).
pub fn eval_table(rows: &[EvalRow]) -> Result<Table, ReportError> {
    let mut table = Table::new(EVAL_COLUMNS);
    for row in rows {
        if row.wins + row.defended != row.trials {
            return Err(ReportError::InvalidInput(format!(
                "evaluation row `{}`: {} goals + {} defended != {} trials",
                row.blocker, row.wins, row.defended, row.trials
            )));
        }
        if ![row.win_rate, row.ci95.0, row.ci95.1, row.mean_total_reward]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(ReportError::InvalidInput(format!(
                "evaluation row `{}` has a non-finite number",
                row.blocker
            )));
        }
        let steps = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |s| format!("{s:.1}"));
        table.push_row([
            row.blocker.clone(),
            row.trials.to_string(),
            row.wins.to_string(),
            row.defended.to_string(),
            format!("{:.3}", row.win_rate),
            format!("{:.3}", row.ci95.0),
            format!("{:.3}", row.ci95.1),
            steps(row.mean_steps_to_goal),
            steps(row.median_steps_to_goal),
            format!("{:.3}", row.mean_total_reward),
        ])?;
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(blocker: &str, wins: u64, trials: u64) -> EvalRow {
        EvalRow {
            blocker: blocker.into(),
            trials,
            wins,
            win_rate: wins as f64 / trials as f64,
            ci95: (0.25, 0.5),
            mean_steps_to_goal: (wins > 0).then_some(812.25),
            median_steps_to_goal: (wins > 0).then_some(790.0),
            defended: trials - wins,
            mean_total_reward: -1.5,
            first_seed: 1_000_000,
        }
    }

    #[test]
    fn rows_render_with_breakdown() {
        let table = eval_table(&[row("learned", 400, 1000), row("none", 0, 1000)]).unwrap();
        let md = table.to_markdown();
        let lines: Vec<&str> = md.lines().collect();
        assert!(lines[0].starts_with("| blocker | trials | goals | defended | win rate"));
        assert_eq!(
            lines[2],
            "| learned | 1000 | 400 | 600 | 0.400 | 0.250 | 0.500 | 812.2 | 790.0 | -1.500 |"
        );
        assert_eq!(
            lines[3],
            "| none | 1000 | 0 | 1000 | 0.000 | 0.250 | 0.500 | - | - | -1.500 |"
        );
        let csv = table.to_csv();
        assert!(csv.starts_with("blocker,trials,goals,defended,win rate,95% CI low"));
        assert_eq!(csv.lines().count(), 3);
    }

    #[test]
    fn inconsistent_row_is_rejected() {
        let mut bad = row("random", 10, 100);
        bad.defended = 5;
        assert!(eval_table(&[bad]).is_err());
        let mut nan = row("random", 10, 100);
        nan.win_rate = f64::NAN;
        assert!(eval_table(&[nan]).is_err());
    }
}
