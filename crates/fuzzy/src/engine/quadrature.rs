//! Adaptive Gauss-Kronrod quadrature for centroids of smooth (not piecewise-linear) aggregates.
//!
//! Each interval is integrated by the 15-point Kronrod rule on each of its halves; its error estimate is the
//! larger of `|K15(interval) - K15(left) - K15(right)|` and the halves' `|K15 - G7|` (the embedded 7-point
//! Gauss rule). Two independent estimates: a kink can make one of them vanish by accident, hardly both.
//! The interval with the largest estimate is halved until the summed estimate is below `REL_TOL` times the
//! integral, or `MAX_INTERVALS` intervals exist. Starting intervals are split at the terms' characteristic points, where
//! kinks and peaks sit, so the rule rarely integrates across a kink.

/// Target for the summed error estimate, relative to the integral's magnitude.
pub const REL_TOL: f64 = 1e-12;
/// Subdivision limit; reached only by integrands with many kinks (clipped smooth terms), where the
/// estimate still bounds the error.
pub const MAX_INTERVALS: usize = 2000;

/// Positive Kronrod nodes on [-1, 1], the last one 0 (QUADPACK's qk15 abscissae).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for `XGK`.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights for the odd-indexed nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// `(int f, int x f)` over an interval with their error estimates.
#[derive(Debug, Clone, Copy)]
struct Interval {
    a: f64,
    b: f64,
    area: f64,
    moment: f64,
    error: f64,
}

fn kronrod(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> Interval {
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let (mut k_area, mut k_moment, mut g_area, mut g_moment) = (0.0, 0.0, 0.0, 0.0);
    for (i, (&x, &wk)) in XGK.iter().zip(&WGK).enumerate() {
        let points: &[f64] = if x == 0.0 {
            &[centre]
        } else {
            &[centre - half * x, centre + half * x]
        };
        for &t in points {
            let y = f(t);
            k_area += wk * y;
            k_moment += wk * t * y;
            if i % 2 == 1 {
                g_area += WG[i / 2] * y;
                g_moment += WG[i / 2] * t * y;
            }
        }
    }
    Interval {
        a,
        b,
        area: half * k_area,
        moment: half * k_moment,
        error: half * ((k_area - g_area).abs() + (k_moment - g_moment).abs()),
    }
}

/// An interval integrated on its halves, the whole-interval rule as a check.
fn refined(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> Interval {
    let mid = 0.5 * (a + b);
    let whole = kronrod(f, a, b);
    let (l, r) = (kronrod(f, a, mid), kronrod(f, mid, b));
    let (area, moment) = (l.area + r.area, l.moment + r.moment);
    let halving = (whole.area - area).abs() + (whole.moment - moment).abs();
    Interval {
        a,
        b,
        area,
        moment,
        error: halving.max(l.error + r.error),
    }
}

/// `(int f, int x f, error estimate)` over `[a, b]` split first at `breaks` (any order, outside points
/// ignored).
pub fn integrate(
    mut f: impl FnMut(f64) -> f64,
    (a, b): (f64, f64),
    breaks: &[f64],
) -> (f64, f64, f64) {
    let mut cuts: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|x| *x > a && *x < b)
        .collect();
    cuts.push(a);
    cuts.push(b);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut intervals: Vec<Interval> = cuts
        .windows(2)
        .map(|w| kronrod(&mut f, w[0], w[1]))
        .collect();
    loop {
        let area: f64 = intervals.iter().map(|i| i.area).sum();
        let error: f64 = intervals.iter().map(|i| i.error).sum();
        let target = REL_TOL * area.abs().max(f64::MIN_POSITIVE);
        if error <= target || intervals.len() >= MAX_INTERVALS {
            let moment = intervals.iter().map(|i| i.moment).sum();
            return (area, moment, error);
        }
        let worst = (0..intervals.len())
            .max_by(|&i, &j| intervals[i].error.total_cmp(&intervals[j].error))
            .unwrap_or(0);
        let Interval { a, b, .. } = intervals[worst];
        let mid = 0.5 * (a + b);
        if !(mid > a && mid < b) {
            // The interval cannot be split in f64: its estimate is final.
            intervals[worst].error = 0.0;
            continue;
        }
        intervals[worst] = refined(&mut f, a, mid);
        intervals.push(refined(&mut f, mid, b));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_up_to_degree_22_are_exact() {
        // K15 is exact to degree 22 (the moment adds one degree).
        let (area, moment, _) = integrate(|x| x.powi(21), (0.0, 1.0), &[]);
        assert!((area - 1.0 / 22.0).abs() < 1e-15, "{area}");
        assert!((moment - 1.0 / 23.0).abs() < 1e-15, "{moment}");
    }

    #[test]
    fn a_clipped_sigmoid_converges_across_its_kink() {
        let f = |x: f64| (1.0 / (1.0 + (-1.7 * (x - 4.0)).exp())).min(0.3);
        let (area, moment, error) = integrate(f, (0.0, 10.0), &[4.0]);
        // Area in closed form: the sigmoid's antiderivative ln(1 + e^(k (x - c))) / k up to the kink.
        let (k, c) = (1.7f64, 4.0f64);
        let kink = c + (0.3f64 / 0.7).ln() / k;
        let g = |x: f64| (1.0 + (k * (x - c)).exp()).ln() / k;
        let want = g(kink) - g(0.0) + 0.3 * (10.0 - kink);
        assert!(
            (area - want).abs() < 1e-13,
            "{area} vs {want} (estimate {error})"
        );
        assert!(error < 1e-11, "{error}");
        // Centroid: a midpoint rule with 10^7 samples (its rounding, about 1e-9, dominates).
        assert!(
            (moment / area - 6.374_747_969_301_423).abs() < 1e-8,
            "{}",
            moment / area
        );
    }
}
