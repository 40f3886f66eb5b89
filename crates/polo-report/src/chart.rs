//! Hand-written SVG line charts with a least-squares trend line (the paper's Figs. 14 and 15).

use std::fmt::Write as _;

use super::svg::{ensure_finite, nice_step, num, xml_escape};
use polo_lab::TrendLine;

use super::ReportError;

/// Colour of the data series.
const SERIES_COLOUR: &str = "#1f5fa8";
/// Colour of the moving average, darker than the series it smooths.
const AVERAGE_COLOUR: &str = "#0b2545";
/// The paper draws its tendency line in red.
const TREND_COLOUR: &str = "#d62728";

/// A line chart of one series of `(x, y)` points, optionally with its least-squares trend line.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// The series, drawn in the given order.
    pub points: Vec<(f64, f64)>,
    /// Draw the least-squares trend line and print its slope in the legend.
    pub show_trend: bool,
    /// Also draw the centred moving average over this many points (odd windows centre exactly);
    /// `None` or a window below 2 draws none.
    pub moving_average: Option<usize>,
    /// Lower and upper y limits; `None` fits the data (with the axis starting at zero when the data allow).
    pub y_range: Option<(f64, f64)>,
    /// Image width in CSS pixels.
    pub width: f64,
    /// Image height in CSS pixels.
    pub height: f64,
}

/// Inner margins of the plot area, CSS pixels: left, right, top, bottom.
const MARGIN: (f64, f64, f64, f64) = (70.0, 20.0, 40.0, 50.0);

impl LineChart {
    /// A 720 x 400 px chart with a trend line and automatic y range.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            points,
            show_trend: true,
            moving_average: None,
            y_range: None,
            width: 720.0,
            height: 400.0,
        }
    }

    /// The trend line of the series (what the chart draws when `show_trend` is set).
    pub fn trend(&self) -> Result<TrendLine, ReportError> {
        Ok(TrendLine::fit(&self.points)?)
    }

    /// Renders the chart as a standalone SVG document.
    ///
    /// Errors on an empty series, non-finite data, an inverted or non-finite y range or a too small image;
    /// with `show_trend`, also when the trend line is undefined (fewer than two distinct x).
    pub fn to_svg(&self) -> Result<String, ReportError> {
        let (xs, ys): (Vec<f64>, Vec<f64>) = self.points.iter().copied().unzip();
        if xs.is_empty() {
            return Err(ReportError::InvalidInput(format!(
                "chart `{}` has no data",
                self.title
            )));
        }
        ensure_finite("chart x", &xs)?;
        ensure_finite("chart y", &ys)?;
        let (left, right, top, bottom) = MARGIN;
        if !(self.width > left + right + 10.0 && self.height > top + bottom + 10.0) {
            return Err(ReportError::InvalidInput(format!(
                "chart size {} x {} px is too small",
                self.width, self.height
            )));
        }
        let trend = if self.show_trend {
            Some(self.trend()?)
        } else {
            None
        };
        let x_axis = Axis::fit(min(&xs), max(&xs), false)?;
        let y_axis = match self.y_range {
            Some((lo, hi)) => {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(ReportError::InvalidInput(format!("bad y range {lo}..{hi}")));
                }
                Axis::exact(lo, hi)
            }
            None => Axis::fit(min(&ys), max(&ys), true)?,
        };
        let plot = Plot {
            x0: left,
            x1: self.width - right,
            y0: self.height - bottom,
            y1: top,
            x_axis,
            y_axis,
        };
        let mut svg = String::with_capacity(64 * self.points.len() + 4096);
        self.write_frame(&mut svg, &plot);
        write_series(&mut svg, &plot, &self.points);
        if let Some(window) = self.moving_average.filter(|w| *w >= 2) {
            write_average(
                &mut svg,
                &plot,
                &moving_average(&self.points, window),
                window,
            );
        }
        if let Some(line) = trend {
            write_trend(&mut svg, &plot, &line);
        }
        svg.push_str("</svg>\n");
        Ok(svg)
    }

    /// Everything but the data: the page and title, the grid, the plot box with its tick labels,
    /// and the axis labels.
    fn write_frame(&self, svg: &mut String, plot: &Plot) {
        self.write_page(svg);
        write_grid(svg, plot);
        write_box_and_ticks(svg, plot);
        self.write_axis_labels(svg, plot);
    }

    /// The `<svg>` element's opening, the white background and the title.
    fn write_page(&self, svg: &mut String) {
        let (w, h) = (num(self.width, 1), num(self.height, 1));
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            svg,
            r#"<rect x="0" y="0" width="{w}" height="{h}" fill="white"/>"#
        );
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
            num(self.width / 2.0, 1),
            xml_escape(&self.title)
        );
    }

    /// The x and y axis titles (the y title rotated along the axis).
    fn write_axis_labels(&self, svg: &mut String, plot: &Plot) {
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            num((plot.x0 + plot.x1) / 2.0, 2),
            num(self.height - 12.0, 2),
            xml_escape(&self.x_label)
        );
        let cy = (plot.y0 + plot.y1) / 2.0;
        let _ = writeln!(
            svg,
            r#"<text x="16" y="{cy}" text-anchor="middle" transform="rotate(-90 16 {cy})">{}</text>"#,
            xml_escape(&self.y_label),
            cy = num(cy, 2)
        );
    }
}

/// Light grid lines at every tick of both axes.
fn write_grid(svg: &mut String, plot: &Plot) {
    svg.push_str(r##"<g stroke="#dddddd" stroke-width="1">"##);
    svg.push('\n');
    for x in plot.x_axis.ticks() {
        let px = num(plot.px(x), 2);
        let _ = writeln!(
            svg,
            r#"<line x1="{px}" y1="{}" x2="{px}" y2="{}"/>"#,
            num(plot.y0, 2),
            num(plot.y1, 2)
        );
    }
    for y in plot.y_axis.ticks() {
        let py = num(plot.py(y), 2);
        let _ = writeln!(
            svg,
            r#"<line x1="{}" y1="{py}" x2="{}" y2="{py}"/>"#,
            num(plot.x0, 2),
            num(plot.x1, 2)
        );
    }
    svg.push_str("</g>\n");
}

/// The plot's black frame and the tick values under the x axis and left of the y axis.
fn write_box_and_ticks(svg: &mut String, plot: &Plot) {
    let _ = writeln!(
        svg,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        num(plot.x0, 2),
        num(plot.y1, 2),
        num(plot.x1 - plot.x0, 2),
        num(plot.y0 - plot.y1, 2)
    );
    svg.push_str("<g text-anchor=\"middle\">\n");
    for x in plot.x_axis.ticks() {
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}">{}</text>"#,
            num(plot.px(x), 2),
            num(plot.y0 + 16.0, 2),
            tick_label(x, plot.x_axis.step)
        );
    }
    svg.push_str("</g>\n<g text-anchor=\"end\">\n");
    for y in plot.y_axis.ticks() {
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{}">{}</text>"#,
            num(plot.x0 - 6.0, 2),
            num(plot.py(y) + 4.0, 2),
            tick_label(y, plot.y_axis.step)
        );
    }
    svg.push_str("</g>\n");
}

/// The `points` attribute value of a polyline in plot coordinates, then the closing of the element.
fn write_polyline_points(svg: &mut String, plot: &Plot, points: &[(f64, f64)]) {
    for (i, (x, y)) in points.iter().enumerate() {
        if i > 0 {
            svg.push(' ');
        }
        let _ = write!(
            svg,
            "{},{}",
            num(plot.px(*x), 2),
            num(plot.py_clamped(*y), 2)
        );
    }
    svg.push_str("\"/>\n");
}

fn write_series(svg: &mut String, plot: &Plot, points: &[(f64, f64)]) {
    let _ = write!(
        svg,
        r#"<polyline class="series" fill="none" stroke="{SERIES_COLOUR}" stroke-width="0.8" stroke-opacity="0.7" points=""#
    );
    write_polyline_points(svg, plot, points);
}

/// Centred moving average of the y values: point `i` averages the points within `window / 2` of it
/// (fewer at the ends), so the smoothed curve keeps the series' length and x values.
pub fn moving_average(points: &[(f64, f64)], window: usize) -> Vec<(f64, f64)> {
    let half = window / 2;
    let mut prefix = Vec::with_capacity(points.len() + 1);
    prefix.push(0.0);
    for (_, y) in points {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + y);
    }
    (0..points.len())
        .map(|i| {
            let lo = i.saturating_sub(half);
            let hi = (i + half + 1).min(points.len());
            (points[i].0, (prefix[hi] - prefix[lo]) / (hi - lo) as f64)
        })
        .collect()
}

fn write_average(svg: &mut String, plot: &Plot, points: &[(f64, f64)], window: usize) {
    let _ = write!(
        svg,
        r#"<polyline class="average" fill="none" stroke="{AVERAGE_COLOUR}" stroke-width="1.8" points=""#
    );
    write_polyline_points(svg, plot, points);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" fill="{AVERAGE_COLOUR}">{window}-trial moving average</text>"#,
        num(plot.x0 + 8.0, 2),
        num(plot.y1 + 17.0, 2)
    );
}

fn write_trend(svg: &mut String, plot: &Plot, line: &TrendLine) {
    let (xa, xb) = (plot.x_axis.lo, plot.x_axis.hi);
    let _ = writeln!(
        svg,
        r#"<line class="trend" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{TREND_COLOUR}" stroke-width="2"/>"#,
        num(plot.px(xa), 2),
        num(plot.py_clamped(line.at(xa)), 2),
        num(plot.px(xb), 2),
        num(plot.py_clamped(line.at(xb)), 2)
    );
    let legend = format!(
        "trend: y = {} {} {} x",
        format_sig(line.intercept),
        if line.slope < 0.0 { "-" } else { "+" },
        format_sig(line.slope.abs())
    );
    // A white box under the legend keeps it readable over a dense series (about 7 px per character).
    let box_width = 7.0 * legend.len() as f64 + 10.0;
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="{}" height="20" fill="white" fill-opacity="0.85" stroke="#cccccc"/>"##,
        num(plot.x1 - 4.0 - box_width, 2),
        num(plot.y1 + 3.0, 2),
        num(box_width, 2)
    );
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="end" fill="{TREND_COLOUR}">{legend}</text>"#,
        num(plot.x1 - 8.0, 2),
        num(plot.y1 + 17.0, 2),
    );
}

/// A number with about four significant digits, for the legend.
fn format_sig(value: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let digits = (3 - value.abs().log10().floor() as i32).clamp(0, 8) as usize;
    num(value, digits)
}

fn tick_label(value: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    num(value, decimals)
}

fn min(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::INFINITY, f64::min)
}

fn max(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// One axis: its drawn range and tick step.
#[derive(Debug, Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    step: f64,
}

impl Axis {
    /// Covers `[lo, hi]` with round limits; `from_zero` extends the range to 0 when the data do not cross it.
    fn fit(lo: f64, hi: f64, from_zero: bool) -> Result<Self, ReportError> {
        let (mut lo, mut hi) = (lo, hi);
        if from_zero {
            lo = lo.min(0.0);
            hi = hi.max(0.0);
        }
        if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
            lo -= 1.0;
            hi += 1.0;
        }
        let step = nice_step(hi - lo, 6);
        let axis = Self {
            lo: (lo / step).floor() * step,
            hi: (hi / step).ceil() * step,
            step,
        };
        if axis.lo.is_finite() && axis.hi.is_finite() {
            Ok(axis)
        } else {
            Err(ReportError::InvalidInput("axis range overflows".into()))
        }
    }

    fn exact(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            step: nice_step(hi - lo, 6),
        }
    }

    fn ticks(&self) -> impl Iterator<Item = f64> + '_ {
        let first = (self.lo / self.step).ceil() as i64;
        let last = (self.hi / self.step + 1e-9).floor() as i64;
        (first..=last).map(move |k| k as f64 * self.step)
    }
}

/// Mapping from data to pixels; y pixels grow downward, so `y0` (bottom) > `y1` (top).
struct Plot {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    x_axis: Axis,
    y_axis: Axis,
}

impl Plot {
    fn px(&self, x: f64) -> f64 {
        self.x0 + (x - self.x_axis.lo) / (self.x_axis.hi - self.x_axis.lo) * (self.x1 - self.x0)
    }

    fn py(&self, y: f64) -> f64 {
        self.y0 - (y - self.y_axis.lo) / (self.y_axis.hi - self.y_axis.lo) * (self.y0 - self.y1)
    }

    /// Points outside a user-given y range are pinned to the frame instead of drawn outside it.
    fn py_clamped(&self, y: f64) -> f64 {
        self.py(y.clamp(self.y_axis.lo, self.y_axis.hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rising() -> Vec<(f64, f64)> {
        (1..=50)
            .map(|i| (f64::from(i), f64::from(i) * 0.5 + f64::from(i % 3)))
            .collect()
    }

    #[test]
    fn svg_has_series_trend_and_labels() {
        let chart = LineChart::new("Total <reward>", "trial", "reward", rising());
        let svg = chart.to_svg().unwrap();
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("Total &lt;reward&gt;"));
        assert!(svg.contains("class=\"series\""));
        assert!(svg.contains("class=\"trend\""));
        let polyline = svg.split("points=\"").nth(1).unwrap();
        let polyline = &polyline[..polyline.find('"').unwrap()];
        assert_eq!(polyline.split(' ').count(), 50);
        assert!(svg.contains("trend: y = "), "{svg}");
        assert!(svg.contains(" + "), "rising slope printed positive");
    }

    #[test]
    fn trend_line_pixels_follow_slope() {
        let chart = LineChart::new("t", "x", "y", rising());
        let svg = chart.to_svg().unwrap();
        let trend = svg.lines().find(|l| l.contains("class=\"trend\"")).unwrap();
        let attr = |name: &str| -> f64 {
            let start = trend.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            trend[start..start + trend[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        // Rising data: the right end of the line is higher on screen (smaller pixel y).
        assert!(attr("y2") < attr("y1"));
        assert!(attr("x2") > attr("x1"));
    }

    #[test]
    fn without_trend_single_point_is_fine() {
        let mut chart = LineChart::new("t", "x", "y", vec![(1.0, 2.0)]);
        assert!(chart.to_svg().is_err(), "trend of one point is undefined");
        chart.show_trend = false;
        let svg = chart.to_svg().unwrap();
        assert!(!svg.contains("class=\"trend\""));
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(LineChart::new("t", "x", "y", vec![]).to_svg().is_err());
        assert!(
            LineChart::new("t", "x", "y", vec![(1.0, f64::NAN), (2.0, 1.0)])
                .to_svg()
                .is_err()
        );
        let mut chart = LineChart::new("t", "x", "y", rising());
        chart.y_range = Some((5.0, 1.0));
        assert!(chart.to_svg().is_err());
        chart.y_range = None;
        chart.width = 10.0;
        assert!(chart.to_svg().is_err());
    }

    #[test]
    fn moving_average_known_values() {
        let points: Vec<(f64, f64)> = (0..5).map(|i| (f64::from(i), f64::from(i * i))).collect();
        // y = 0, 1, 4, 9, 16; window 3 averages neighbours, the ends average two points.
        let avg = moving_average(&points, 3);
        let ys: Vec<f64> = avg.iter().map(|p| p.1).collect();
        assert_eq!(ys, vec![0.5, 5.0 / 3.0, 14.0 / 3.0, 29.0 / 3.0, 12.5]);
        assert_eq!(avg[2].0, 2.0);
        let mut chart = LineChart::new("t", "x", "y", points);
        chart.moving_average = Some(3);
        assert!(chart.to_svg().unwrap().contains("class=\"average\""));
    }

    #[test]
    fn ticks_cover_range() {
        let axis = Axis::fit(3.0, 2950.0, true).unwrap();
        assert_eq!(axis.lo, 0.0);
        assert_eq!(axis.hi, 3000.0);
        let ticks: Vec<f64> = axis.ticks().collect();
        assert_eq!(ticks.first(), Some(&0.0));
        assert_eq!(ticks.last(), Some(&3000.0));
    }
}
