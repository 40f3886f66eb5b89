//! Least-squares trend line, the paper's "tendency line" of Figs. 14 and 15: how learning is judged
//! (the figures themselves are drawn by `polo-report`).

use crate::error::LabError;

/// A straight line `y = intercept + slope * x` fitted by ordinary least squares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrendLine {
    /// Change of y per unit of x (per trial in Figs. 14 and 15).
    pub slope: f64,
    /// Value of y at x = 0.
    pub intercept: f64,
    /// Standard error of the slope, `sqrt(SSR / (n - 2) / Sxx)`; `None` with fewer than three points.
    pub slope_standard_error: Option<f64>,
}

impl TrendLine {
    /// Fits the line minimising the sum of squared vertical distances to `points` `(x, y)`.
    ///
    /// Errors on an empty set, a non-finite coordinate, or when every x is the same (the slope is undefined);
    /// a single point is such a case. Points so far apart that the sums overflow `f64` (coordinates near
    /// `f64::MAX`) give [`LabError::Overflow`] rather than an infinite or NaN line.
    pub fn fit(points: &[(f64, f64)]) -> Result<Self, LabError> {
        if points.is_empty() {
            return Err(LabError::Empty {
                what: "the trend line's series",
            });
        }
        if let Some((x, y)) = points
            .iter()
            .find(|(x, y)| !x.is_finite() || !y.is_finite())
        {
            return Err(LabError::non_finite("trend line point", (x, y)));
        }
        let n = points.len() as f64;
        // Centred sums: far better conditioned than the textbook raw-moment formula for large x.
        let mean_x = points.iter().map(|p| p.0).sum::<f64>() / n;
        let mean_y = points.iter().map(|p| p.1).sum::<f64>() / n;
        let (sxx, sxy) = points.iter().fold((0.0, 0.0), |(sxx, sxy), (x, y)| {
            let dx = x - mean_x;
            (sxx + dx * dx, sxy + dx * (y - mean_y))
        });
        if sxx == 0.0 {
            return Err(LabError::NoSpread);
        }
        let slope = sxy / sxx;
        let intercept = mean_y - slope * mean_x;
        let slope_standard_error = (points.len() > 2).then(|| {
            let ssr: f64 = points
                .iter()
                .map(|(x, y)| (y - intercept - slope * x).powi(2))
                .sum();
            (ssr / (n - 2.0) / sxx).sqrt()
        });
        // Finite points far apart (near f64::MAX) can overflow the sums: refuse the infinite or NaN
        // line instead of returning it.
        let finite = sxx.is_finite()
            && sxy.is_finite()
            && slope.is_finite()
            && intercept.is_finite()
            && slope_standard_error.is_none_or(f64::is_finite);
        if !finite {
            return Err(LabError::Overflow {
                what: "trend line fit",
            });
        }
        Ok(Self {
            slope,
            intercept,
            slope_standard_error,
        })
    }

    /// The slope in standard errors (`slope / SE`); `None` without a standard error or when it is 0
    /// (a perfect line).
    pub fn t_value(&self) -> Option<f64> {
        self.slope_standard_error
            .filter(|&se| se > 0.0)
            .map(|se| self.slope / se)
    }

    /// True when the slope is above `+k` standard errors (rising beyond noise; a perfect rising line
    /// counts).
    pub fn rises_beyond(&self, k: f64) -> bool {
        match self.slope_standard_error {
            Some(se) if se > 0.0 => self.slope > k * se,
            Some(_) => self.slope > 0.0,
            None => false,
        }
    }

    /// True when the slope is below `-k` standard errors.
    pub fn falls_beyond(&self, k: f64) -> bool {
        Self {
            slope: -self.slope,
            ..*self
        }
        .rises_beyond(k)
    }

    /// The line's value at `x`.
    pub fn at(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_line_is_recovered() {
        let points: Vec<_> = (0..10)
            .map(|i| (f64::from(i), 3.0 - 0.5 * f64::from(i)))
            .collect();
        let line = TrendLine::fit(&points).unwrap();
        assert!((line.slope + 0.5).abs() < 1e-12);
        assert!((line.intercept - 3.0).abs() < 1e-12);
        assert!((line.at(4.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn known_noisy_data() {
        // x = 1..5, y = 2, 4, 5, 4, 5: textbook answer slope 0.6, intercept 2.2.
        let points = [(1.0, 2.0), (2.0, 4.0), (3.0, 5.0), (4.0, 4.0), (5.0, 5.0)];
        let line = TrendLine::fit(&points).unwrap();
        assert!((line.slope - 0.6).abs() < 1e-12, "{line:?}");
        // Residuals -0.8, 0.6, 1.0, -0.6, -0.2: SSR 2.4, s^2 = 0.8, Sxx = 10, SE = sqrt(0.08).
        let se = line.slope_standard_error.unwrap();
        assert!((se - 0.08f64.sqrt()).abs() < 1e-12, "{se}");
        assert!(line.rises_beyond(2.0) && !line.rises_beyond(2.2));
        assert!(!line.falls_beyond(0.0));
        assert!((line.intercept - 2.2).abs() < 1e-12, "{line:?}");
    }

    #[test]
    fn large_offsets_stay_accurate() {
        let points: Vec<_> = (0..1000)
            .map(|i| {
                let x = 1.0e6 + f64::from(i);
                (x, 7.0 + 2.0 * f64::from(i))
            })
            .collect();
        let line = TrendLine::fit(&points).unwrap();
        assert!((line.slope - 2.0).abs() < 1e-9, "{line:?}");
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        assert!(TrendLine::fit(&[]).is_err());
        assert!(TrendLine::fit(&[(1.0, 2.0)]).is_err());
        assert!(TrendLine::fit(&[(1.0, 2.0), (1.0, 3.0)]).is_err());
        assert!(TrendLine::fit(&[(1.0, f64::NAN), (2.0, 3.0)]).is_err());
        assert!(TrendLine::fit(&[(f64::INFINITY, 1.0), (2.0, 3.0)]).is_err());
    }

    #[test]
    fn overflowing_sums_are_an_error_not_a_nan_line() {
        // Finite points whose squared spread overflows: the fit used to return slope NaN.
        let err = TrendLine::fit(&[(-1e308, -1e308), (1e308, 1e308)]).unwrap_err();
        assert!(matches!(err, LabError::Overflow { .. }), "{err:?}");
        // A finite slope but an infinite standard error.
        let err = TrendLine::fit(&[(0.0, -1e308), (1.0, 1e308), (2.0, 0.0)]).unwrap_err();
        assert!(matches!(err, LabError::Overflow { .. }), "{err:?}");
    }
}
