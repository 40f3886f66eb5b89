//! Small 2-D helpers: the vector type, angle wrapping and closest-point queries.

use std::f64::consts::{PI, TAU};

/// The 2-D vector type of the crate (metres, metres per second, newtons...).
pub type Vec2 = glam::DVec2;

/// Wraps an angle (rad) to `(-pi, pi]`.
///
/// Non-finite input is returned unchanged (as `NaN`), so a bad value stays visible.
///
/// ```
/// use polo_sim::math::wrap_angle;
/// assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// assert!((wrap_angle(-std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let wrapped = a - TAU * ((a + PI) / TAU).floor();
    // `wrapped` is in [-pi, pi); -pi itself belongs to the other end of the interval.
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

/// Unit vector at angle `a` (rad) from +x.
pub fn unit(a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    Vec2::new(c, s)
}

/// The 2-D cross product `a.x b.y - a.y b.x` (the z component of the 3-D one).
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `w x r` for a rotation rate `w` (rad/s) about +z and an arm `r`: the velocity of the arm's end.
#[inline]
pub fn cross_scalar(w: f64, r: Vec2) -> Vec2 {
    Vec2::new(-w * r.y, w * r.x)
}

/// Parameter `t` in `[0, 1]` of the point of segment `a`-`b` closest to `p`.
#[inline]
pub fn closest_on_segment(a: Vec2, b: Vec2, p: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= f64::EPSILON * f64::EPSILON {
        return 0.0;
    }
    ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
}

/// Parameters `(s, t)` of the closest points of segments `p1`-`q1` and `p2`-`q2`.
///
/// The classic clamped solution of the 2x2 normal equations, with the degenerate (point, parallel)
/// cases handled so the result is always finite.
#[inline]
pub fn closest_between_segments(p1: Vec2, q1: Vec2, p2: Vec2, q2: Vec2) -> (f64, f64) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.length_squared();
    let e = d2.length_squared();
    let f = d2.dot(r);
    let tiny = 1e-18;
    if a <= tiny && e <= tiny {
        return (0.0, 0.0);
    }
    if a <= tiny {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(r);
    if e <= tiny {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    let mut s = if denom > tiny * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        for i in -40..=40 {
            let a = i as f64 * 0.7;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            let turns = (a - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9);
        }
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
    }

    #[test]
    fn segment_closest_points_match_brute_force() {
        let segs = [
            (
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.5, 1.0),
                Vec2::new(0.5, 0.2),
            ),
            (
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(2.0, 1.0),
                Vec2::new(3.0, 1.0),
            ),
            (
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
                Vec2::new(1.0, 0.0),
            ),
            (
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.2, 0.5),
                Vec2::new(0.8, 0.5),
            ),
        ];
        for (p1, q1, p2, q2) in segs {
            let (s, t) = closest_between_segments(p1, q1, p2, q2);
            let d = (p1.lerp(q1, s) - p2.lerp(q2, t)).length();
            let mut best = f64::INFINITY;
            for i in 0..=200 {
                for j in 0..=200 {
                    let a = p1.lerp(q1, i as f64 / 200.0);
                    let b = p2.lerp(q2, j as f64 / 200.0);
                    best = best.min((a - b).length());
                }
            }
            assert!(d <= best + 1e-9, "{d} vs {best}");
        }
    }
}
