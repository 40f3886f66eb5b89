//! The learning-curve files of a training run folder: `trials.csv`, `fig14.svg`, `fig14-paper.svg`,
//! `fig15.svg`.

use std::path::{Path, PathBuf};

use super::{
    ReportError, TrialPoint, fig14_chart, fig14_paper_chart, fig15_chart, trials_csv, write_atomic,
};

/// File name of the per-trial CSV in a run folder.
pub const TRIALS_CSV_FILE: &str = "trials.csv";
/// File name of Fig. 14 (total reward per trial) in a run folder.
pub const FIG14_FILE: &str = "fig14.svg";
/// File name of Fig. 14 with the paper's four reward terms only.
pub const FIG14_PAPER_FILE: &str = "fig14-paper.svg";
/// File name of Fig. 15 (steps to win per trial) in a run folder.
pub const FIG15_FILE: &str = "fig15.svg";

/// Writes `trials.csv`, `fig14.svg`, `fig15.svg` and, when every trial has its paper reward,
/// `fig14-paper.svg` into `dir` (created if missing), each atomically,
/// and returns their paths. `max_steps` is the trial step limit plotted for trials not won.
///
/// The figures need at least two trials (a trend line through one point is undefined).
pub fn write_learning_curves(
    dir: &Path,
    points: &[TrialPoint],
    max_steps: u32,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    let csv = trials_csv(points)?;
    let fig14 = fig14_chart(points).to_svg()?;
    let fig15 = fig15_chart(points, max_steps).to_svg()?;
    let mut files = vec![
        (TRIALS_CSV_FILE, csv),
        (FIG14_FILE, fig14),
        (FIG15_FILE, fig15),
    ];
    if let Some(chart) = fig14_paper_chart(points) {
        files.push((FIG14_PAPER_FILE, chart.to_svg()?));
    }
    let mut written = Vec::new();
    for (name, contents) in files {
        let path = dir.join(name);
        write_atomic(&path, contents.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_three_files() {
        let dir = std::env::temp_dir().join(format!("fishpolo-curves-{}", std::process::id()));
        let points: Vec<TrialPoint> = (1..=20)
            .map(|trial| TrialPoint {
                trial,
                total_reward: trial as f64 * 0.1,
                paper_reward: Some(trial as f64 * 0.05),
                steps: 3000 - 100 * trial as u32,
                goal: trial % 2 == 0,
            })
            .collect();
        let written = write_learning_curves(&dir, &points, 3000).unwrap();
        assert_eq!(written.len(), 4);
        assert!(dir.join(FIG14_PAPER_FILE).exists());
        let csv = std::fs::read_to_string(dir.join(TRIALS_CSV_FILE)).unwrap();
        assert_eq!(csv.lines().count(), 21);
        assert!(
            std::fs::read_to_string(dir.join(FIG15_FILE))
                .unwrap()
                .contains("class=\"trend\"")
        );
        assert!(write_learning_curves(&dir, &points[..1], 3000).is_err());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
