//! The evaluation table: one row per blocker, as terminal text, Markdown or CSV.

use super::{ReportError, Table};
use polo_lab::evaluation::{EvalRow, PairedComparison};
use polo_lab::study::{ReplicaStudy, StudySummary, TREND_SE};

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

/// Column titles of [`paired_table`].
pub const PAIRED_COLUMNS: [&str; 10] = [
    "first",
    "second",
    "trials",
    "both won",
    "first only",
    "second only",
    "difference",
    "95% CI",
    "McNemar p",
    "smallest significant difference",
];

/// One row per paired comparison: the discordant counts, the win-rate difference (first minus second)
/// with its 95% paired interval, and the exact McNemar p-value.
///
/// Errors on a non-finite number.
pub fn paired_table(pairs: &[PairedComparison]) -> Result<Table, ReportError> {
    let mut table = Table::new(PAIRED_COLUMNS);
    for p in pairs {
        if ![p.difference, p.ci95.0, p.ci95.1, p.mcnemar_p]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(ReportError::InvalidInput(format!(
                "paired comparison {} vs {} has a non-finite number",
                p.first, p.second
            )));
        }
        table.push_row([
            p.first.clone(),
            p.second.clone(),
            p.trials.to_string(),
            p.both.to_string(),
            p.first_only.to_string(),
            p.second_only.to_string(),
            format!("{:+.3}", p.difference),
            format!("[{:+.3}, {:+.3}]", p.ci95.0, p.ci95.1),
            format_p(p.mcnemar_p),
            match p.detectable_difference(polo_lab::study::ALPHA) {
                Some(d) => format!("{d:+.3}"),
                None => "-".to_string(),
            },
        ])?;
    }
    Ok(table)
}

fn format_p(p: f64) -> String {
    if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

/// Column titles of [`study_table`].
pub const STUDY_COLUMNS: [&str; 12] = [
    "seed",
    "pushes beyond (m)",
    "lateral (m)",
    "learned win rate",
    "vs handcoded",
    "McNemar p",
    "vs forward",
    "vs shuffled",
    "Fig. 15 slope (SE)",
    "Fig. 14 paper terms slope (SE)",
    "Fig. 14 as trained slope (SE)",
    "verdicts",
];

/// One row per replica of a study: win rate, paired differences, trend slopes with their standard
/// errors, and which targets the replica meets.
pub fn study_table(replicas: &[ReplicaStudy]) -> Result<Table, ReportError> {
    let mut table = Table::new(STUDY_COLUMNS);
    for r in replicas {
        let slope = |t: &polo_lab::TrendLine| match t.slope_standard_error {
            Some(se) => format!("{:+.4} ({se:.4})", t.slope),
            None => format!("{:+.4} (-)", t.slope),
        };
        let mut verdicts = Vec::new();
        if r.vs_handcoded.first_better(polo_lab::study::ALPHA) {
            verdicts.push("beats handcoded");
        }
        if r.beats_controls() {
            verdicts.push("beats controls");
        }
        if r.fig15.falls_beyond(TREND_SE) {
            verdicts.push("Fig. 15 falls");
        }
        if r.fig14_paper.rises_beyond(TREND_SE) {
            verdicts.push("Fig. 14 rises");
        }
        table.push_row([
            r.seed.to_string(),
            r.support
                .map_or_else(|| "never".to_owned(), |d| format!("{d}")),
            format!("{}", r.block_lateral),
            format!("{:.3}", r.learned.win_rate),
            format!("{:+.3}", r.vs_handcoded.difference),
            format_p(r.vs_handcoded.mcnemar_p),
            format!("{:+.3}", r.vs_forward.difference),
            format!("{:+.3}", r.vs_shuffled.difference),
            slope(&r.fig15),
            slope(&r.fig14_paper),
            slope(&r.fig14),
            verdicts.join(", "),
        ])?;
    }
    Ok(table)
}

/// The study's summary as a few Markdown lines.
pub fn study_summary_markdown(s: &StudySummary) -> String {
    format!(
        "- replicas: {}\n\
         - learned beats the hand-coded interceptor (McNemar p < 0.05): {} of {}\n\
         - paired difference learned - interceptor: mean {:+.3}, range {:+.3} .. {:+.3} \
         (interceptor {:.3}, learned mean {:.3})\n\
         - beats both controls (FORWARD everywhere, shuffled table): {} of {}\n\
         - Fig. 15 steps-to-win trend below -{TREND_SE} SE: {} of {}\n\
         - Fig. 14 trend with the paper's reward terms only above +{TREND_SE} SE: {} of {} \
         (as trained, with shaping: {} of {})\n\
         - smallest difference a replica's discordant seeds let be significant (p < 0.05): {}\n\
         - distinct learned policies among the replicas: {} (replicas with the same policy play the same \
         trials)\n",
        s.replicas,
        s.beat_handcoded,
        s.replicas,
        s.mean_difference,
        s.difference_range.0,
        s.difference_range.1,
        s.handcoded_win_rate,
        s.mean_win_rate,
        s.beat_controls,
        s.replicas,
        s.fig15_falls,
        s.replicas,
        s.fig14_paper_rises,
        s.replicas,
        s.fig14_rises,
        s.replicas,
        match s.mean_detectable_difference {
            Some(d) => format!("{d:+.3} on average"),
            None => "none could be".to_string(),
        },
        s.distinct_policies,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_summary_is_one_bullet_per_line() {
        let summary = StudySummary {
            replicas: 10,
            beat_handcoded: 0,
            mean_difference: -0.013,
            difference_range: (-0.036, 0.0),
            beat_controls: 0,
            fig15_falls: 3,
            fig14_paper_rises: 9,
            fig14_rises: 6,
            mean_win_rate: 0.66,
            handcoded_win_rate: 0.673,
            mean_detectable_difference: Some(0.042),
            distinct_policies: 3,
        };
        let text = study_summary_markdown(&summary);
        assert_eq!(text.lines().count(), 8);
        assert!(
            text.contains("distinct learned policies among the replicas: 3 ("),
            "{text}"
        );
        assert!(text.contains("(p < 0.05): +0.042 on average"), "{text}");
        assert!(text.lines().all(|l| l.starts_with("- ")), "{text}");
        assert!(text.contains("mean -0.013, range -0.036 .. +0.000"));
    }

    #[test]
    fn paired_rows_render_counts_difference_and_p() {
        // The last column: 200 discordant seeds need 115 vs 85 (exact p = 0.040, 114 vs 86 gives 0.056).
        let pair = PairedComparison {
            first: "learned".into(),
            second: "handcoded".into(),
            trials: 1000,
            both: 500,
            first_only: 120,
            second_only: 80,
            difference: 0.04,
            ci95: (0.012, 0.068),
            mcnemar_p: 0.0057,
        };
        let md = paired_table(std::slice::from_ref(&pair))
            .unwrap()
            .to_markdown();
        let row = md.lines().nth(2).unwrap();
        assert_eq!(
            row,
            "| learned | handcoded | 1000 | 500 | 120 | 80 | +0.040 | [+0.012, +0.068] | 0.0057 | +0.030 |"
        );
        let nan = PairedComparison {
            mcnemar_p: f64::NAN,
            ..pair
        };
        assert!(paired_table(&[nan]).is_err());
    }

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
