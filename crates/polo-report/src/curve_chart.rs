//! Learning curves as SVG: each learner's mean paired gain over the interceptor against the budget
//! in trial-equivalents (log axis), a band from the lowest to the highest replica, and reference
//! policies as horizontal lines.

use std::fmt::Write as _;

use super::ReportError;
use super::svg::{ensure_finite, nice_step, num, xml_escape};

/// Colours of the series, in order; past the last they repeat, drawn dotted.
const PALETTE: [&str; 10] = [
    "#1f5fa8", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#1a1a1a",
];
/// Dash pattern of the reference lines.
const DASHED: &str = r#" stroke-dasharray="6 4""#;
/// Dash pattern of the series past the palette's length.
const DOTTED: &str = r#" stroke-dasharray="2 3""#;
/// Colour of the reference lines.
const REFERENCE_COLOUR: &str = "#555555";
/// Inner margins of the plot area, CSS pixels: left, right, top, bottom.
const MARGIN: (f64, f64, f64, f64) = (70.0, 280.0, 40.0, 50.0);

/// One learner's curve: `(budget, mean, low, high)` per checkpoint, budgets increasing and > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveSeries {
    /// Legend name.
    pub name: String,
    /// Budget (trial-equivalents), mean gain, band low, band high.
    pub points: Vec<(f64, f64, f64, f64)>,
}

/// A horizontal line at a fixed gain, such as today's shipped policy.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceGain {
    /// Legend name.
    pub name: String,
    /// The gain.
    pub gain: f64,
}

/// Draws the curves in a `width` x `height` px SVG titled `title`.
///
/// # Errors
/// [`ReportError::InvalidInput`] for no point, a non-finite value, or a budget that is not > 0.
pub fn learning_curves_svg(
    title: &str,
    series: &[CurveSeries],
    references: &[ReferenceGain],
    width: f64,
    height: f64,
) -> Result<String, ReportError> {
    let all: Vec<(f64, f64, f64, f64)> = series.iter().flat_map(|s| s.points.clone()).collect();
    if all.is_empty() {
        return Err(ReportError::InvalidInput(
            "learning curves: no point to draw".to_owned(),
        ));
    }
    let flat: Vec<f64> = all.iter().flat_map(|p| [p.0, p.1, p.2, p.3]).collect();
    ensure_finite("learning curves", &flat)?;
    let refs: Vec<f64> = references.iter().map(|r| r.gain).collect();
    ensure_finite("reference gains", &refs)?;
    if all.iter().any(|p| p.0 <= 0.0) {
        return Err(ReportError::InvalidInput(
            "learning curves: budgets must be > 0 for a log axis".to_owned(),
        ));
    }
    let x_lo = all
        .iter()
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min)
        .log10()
        .floor();
    let x_hi = all
        .iter()
        .map(|p| p.0)
        .fold(f64::NEG_INFINITY, f64::max)
        .log10()
        .ceil()
        .max(x_lo + 1.0);
    let ys = all
        .iter()
        .flat_map(|p| [p.1, p.2, p.3])
        .chain(refs)
        .chain([0.0]);
    let (mut y_lo, mut y_hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    let step = nice_step((y_hi - y_lo).max(1e-3), 6);
    y_lo = (y_lo / step).floor() * step;
    y_hi = (y_hi / step).ceil() * step;
    let (left, right, top, bottom) = MARGIN;
    let plot_w = width - left - right;
    let plot_h = height - top - bottom;
    let sx = |b: f64| left + (b.log10() - x_lo) / (x_hi - x_lo) * plot_w;
    let sy = |g: f64| top + (y_hi - g) / (y_hi - y_lo) * plot_h;

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
        w = num(width, 1),
        h = num(height, 1)
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        num(left + plot_w / 2.0, 1),
        xml_escape(title)
    );
    // Grid and axes: a tick at each power of ten and at three times it.
    let mut decade = x_lo;
    while decade <= x_hi + 1e-9 {
        for factor in [1.0, 3.0] {
            let b = factor * 10_f64.powf(decade);
            if b.log10() > x_hi + 1e-9 {
                continue;
            }
            let x = num(sx(b), 1);
            let _ = writeln!(
                svg,
                r##"<line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="#e4e4e4"/><text x="{x}" y="{}" text-anchor="middle">{}</text>"##,
                num(top, 1),
                num(top + plot_h, 1),
                num(top + plot_h + 16.0, 1),
                budget_label(b)
            );
        }
        decade += 1.0;
    }
    let mut y = y_lo;
    while y <= y_hi + step * 1e-6 {
        let py = num(sy(y), 1);
        let stroke = if y.abs() < step * 1e-6 {
            "#999999"
        } else {
            "#e4e4e4"
        };
        let _ = writeln!(
            svg,
            r#"<line x1="{}" y1="{py}" x2="{}" y2="{py}" stroke="{stroke}"/><text x="{}" y="{py}" text-anchor="end" dy="4">{}</text>"#,
            num(left, 1),
            num(left + plot_w, 1),
            num(left - 6.0, 1),
            num(y, 3)
        );
        y += step;
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">budget (trial-equivalents of 1800 control steps, log scale)</text>"#,
        num(left + plot_w / 2.0, 1),
        num(height - 10.0, 1)
    );
    let _ = writeln!(
        svg,
        r#"<text transform="translate(18 {}) rotate(-90)" text-anchor="middle">paired gain in win rate over the interceptor</text>"#,
        num(top + plot_h / 2.0, 1)
    );
    let mut legend_y = top + 10.0;
    let legend_x = left + plot_w + 15.0;
    for r in references {
        let py = num(sy(r.gain), 1);
        let _ = writeln!(
            svg,
            r#"<line x1="{}" y1="{py}" x2="{}" y2="{py}" stroke="{REFERENCE_COLOUR}"{DASHED}/>"#,
            num(left, 1),
            num(left + plot_w, 1)
        );
        legend(
            &mut svg,
            legend_x,
            legend_y,
            REFERENCE_COLOUR,
            DASHED,
            &r.name,
        );
        legend_y += 18.0;
    }
    for (i, s) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let dash = if i >= PALETTE.len() { DOTTED } else { "" };
        if s.points.len() > 1 {
            let upper = s.points.iter().map(|p| (sx(p.0), sy(p.3)));
            let lower = s.points.iter().rev().map(|p| (sx(p.0), sy(p.2)));
            let outline: Vec<String> = upper
                .chain(lower)
                .map(|(x, y)| format!("{},{}", num(x, 1), num(y, 1)))
                .collect();
            let _ = writeln!(
                svg,
                r#"<polygon points="{}" fill="{colour}" fill-opacity="0.15" stroke="none"/>"#,
                outline.join(" ")
            );
        }
        let line: Vec<String> = s
            .points
            .iter()
            .map(|p| format!("{},{}", num(sx(p.0), 1), num(sy(p.1), 1)))
            .collect();
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#,
            line.join(" ")
        );
        for p in &s.points {
            let _ = writeln!(
                svg,
                r#"<circle cx="{}" cy="{}" r="3" fill="{colour}"/><line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{colour}"/>"#,
                num(sx(p.0), 1),
                num(sy(p.1), 1),
                num(sy(p.2), 1),
                num(sy(p.3), 1),
                x = num(sx(p.0), 1)
            );
        }
        legend(&mut svg, legend_x, legend_y, colour, dash, &s.name);
        legend_y += 18.0;
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}

/// One legend entry at `(x, y)`.
fn legend(svg: &mut String, x: f64, y: f64, colour: &str, dash: &str, name: &str) {
    let _ = writeln!(
        svg,
        r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{colour}" stroke-width="2"{dash}/><text x="{}" y="{}">{}</text>"#,
        num(x, 1),
        num(x + 20.0, 1),
        num(x + 26.0, 1),
        num(y + 4.0, 1),
        xml_escape(name),
        y = num(y, 1)
    );
}

/// `1000` as `10^3`, `3000` as `3x10^3`.
fn budget_label(b: f64) -> String {
    let exponent = b.log10().floor();
    let mantissa = (b / 10_f64.powf(exponent)).round();
    if mantissa == 1.0 {
        format!("10^{exponent}")
    } else {
        format!("{mantissa}x10^{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series() -> Vec<CurveSeries> {
        vec![CurveSeries {
            name: "cem-ts".to_owned(),
            points: vec![(1e3, 0.01, -0.01, 0.03), (3e3, 0.02, 0.0, 0.05)],
        }]
    }

    #[test]
    fn draws_every_series_band_and_reference() {
        let refs = [ReferenceGain {
            name: "shipped <selected>".to_owned(),
            gain: 0.05,
        }];
        let svg = learning_curves_svg("curves", &series(), &refs, 900.0, 420.0).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert_eq!(svg.matches("<circle").count(), 2);
        assert!(svg.contains("shipped &lt;selected&gt;"));
        assert!(svg.contains(">10^3<") && svg.contains(">3x10^3<"));
    }

    #[test]
    fn series_past_the_palette_are_told_apart_by_dots() {
        let many: Vec<CurveSeries> = (0..PALETTE.len() + 2)
            .map(|i| CurveSeries {
                name: format!("learner {i}"),
                points: series()[0].points.clone(),
            })
            .collect();
        let svg = learning_curves_svg("curves", &many, &[], 900.0, 420.0).unwrap();
        let lines: Vec<&str> = svg.lines().filter(|l| l.starts_with("<polyline")).collect();
        assert_eq!(lines.len(), PALETTE.len() + 2);
        // The first round of colours solid and distinct, the repeats dotted.
        for (i, line) in lines.iter().enumerate() {
            assert!(line.contains(PALETTE[i % PALETTE.len()]));
            assert_eq!(line.contains(DOTTED), i >= PALETTE.len(), "{line}");
        }
        let distinct: std::collections::BTreeSet<&str> = PALETTE.iter().copied().collect();
        assert_eq!(distinct.len(), PALETTE.len());
    }

    #[test]
    fn bad_points_are_errors() {
        assert!(learning_curves_svg("c", &[], &[], 900.0, 420.0).is_err());
        let mut bad = series();
        bad[0].points[0].1 = f64::NAN;
        assert!(learning_curves_svg("c", &bad, &[], 900.0, 420.0).is_err());
        let mut bad = series();
        bad[0].points[0].0 = 0.0;
        assert!(learning_curves_svg("c", &bad, &[], 900.0, 420.0).is_err());
    }
}
