//! Fish hydrodynamic coefficients, derived from the robot and calibrated to Table I.

use serde::{Deserialize, Serialize};

use crate::config::WorldConfig;
use crate::error::SimError;

/// The coefficients of the fish model (see `docs/model.md`), body frame: surge `u`, sway `v`, yaw `r`.
///
/// ```text
/// m11 du/dt = T(f, u) cos(theta) + m22 v r - k_u1 u - k_u2 |u| u
/// m22 dv/dt =                    - m11 u r - k_v1 v - k_v2 |v| v
/// I33 dr/dt = c_N T(f, 0) sin(theta) l_N    - k_r1 r - k_r2 |r| r
/// ```
///
/// `k_u2` and `c_N` are calibrated so that straight swimming at `f_max` settles at the robot's
/// `max_speed` and the sharpest turn at the calibration speed level settles on a circle of the robot's
/// `min_turning_radius`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FishCoefficients {
    /// Rigid-body mass (kg).
    pub mass: f64,
    /// Surge mass with added mass, m11 (kg).
    pub m11: f64,
    /// Sway mass with added mass, m22 (kg).
    pub m22: f64,
    /// Yaw inertia with added inertia, I33 (kg m^2).
    pub i33: f64,
    /// Linear surge drag k_u1 (N s/m).
    pub surge_linear: f64,
    /// Quadratic surge drag k_u2 (kg/m), calibrated.
    pub surge_quadratic: f64,
    /// Linear sway drag k_v1 (N s/m).
    pub sway_linear: f64,
    /// Quadratic sway drag k_v2 (kg/m).
    pub sway_quadratic: f64,
    /// Linear yaw drag k_r1 (N m s).
    pub yaw_linear: f64,
    /// Quadratic yaw drag k_r2 (kg m^2).
    pub yaw_quadratic: f64,
    /// Lever arm l_N of the tail's lateral force about the centre (m): centre to tail tip.
    pub turn_arm: f64,
    /// Dimensionless turning gain c_N, calibrated.
    pub turn_gain: f64,
    /// Water density (kg/m^3).
    pub water_density: f64,
}

/// A steady state of the fish model (body frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Surge speed (m/s).
    pub u: f64,
    /// Sway speed (m/s), negative (outward) in a left turn.
    pub v: f64,
    /// Yaw rate (rad/s).
    pub r: f64,
}

impl SteadyState {
    /// Radius of the circle swum (m), infinite when not turning.
    pub fn radius(&self) -> f64 {
        (self.u * self.u + self.v * self.v).sqrt() / self.r.abs()
    }
}

/// A thrust curve `T(u) = a - b u^2` (N) of one speed level, Lighthill's form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ThrustCurve {
    pub a: f64,
    pub b: f64,
}

impl ThrustCurve {
    pub fn of(table: &fishbody::GaitTable, level: usize, rho: f64) -> Self {
        let a = table.mean_thrust(level, 0.0, rho);
        let b = a - table.mean_thrust(level, 1.0, rho);
        Self { a, b }
    }
}

impl FishCoefficients {
    /// Derives and calibrates the coefficients for `config` with its gait `table`.
    ///
    /// # Errors
    /// [`SimError::Calibration`] when a derived mass, inertia or drag overflows, when the thrust at
    /// `f_max` cannot reach `max_speed` against the linear drag alone, or when no turning gain gives
    /// the `min_turning_radius`.
    pub fn calibrate(config: &WorldConfig, table: &fishbody::GaitTable) -> Result<Self, SimError> {
        let spec = &config.robot;
        let h = &config.hydro;
        let rho = h.water_density;
        let m = spec.mass;
        let length = spec.body_length;
        let height = spec.body_height;
        let mut c = FishCoefficients {
            mass: m,
            m11: m * (1.0 + h.surge_added_mass_ratio),
            m22: m * (1.0 + h.sway_added_mass_ratio),
            i33: m * length * length / 12.0 * (1.0 + h.yaw_added_inertia_ratio),
            surge_linear: h.surge_linear_drag,
            surge_quadratic: 0.0,
            sway_linear: h.sway_linear_drag,
            sway_quadratic: 0.5 * rho * h.sway_drag_coefficient * length * height,
            yaw_linear: h.yaw_linear_drag,
            yaw_quadratic: rho * h.yaw_drag_coefficient * height * (0.5 * length).powi(4) / 4.0,
            turn_arm: 0.5 * spec.head_length() + spec.total_link_length(),
            turn_gain: 0.0,
            water_density: rho,
        };
        // Masses or drag coefficients near f64::MAX are finite but their products are not, and an
        // infinite coefficient turns the first sub-step into NaN.
        if ![
            c.m11,
            c.m22,
            c.i33,
            c.sway_quadratic,
            c.yaw_quadratic,
            c.turn_arm,
        ]
        .iter()
        .all(|v| v.is_finite())
        {
            return Err(SimError::Calibration {
                reason: "a mass, inertia or drag derived from the configuration overflows",
            });
        }
        let top = table.speed_levels() - 1;
        let u_max = spec.max_speed;
        let thrust_top = table.mean_thrust(top, u_max, rho);
        let k2 = (thrust_top - c.surge_linear * u_max) / (u_max * u_max);
        if !(k2 > 0.0 && k2.is_finite()) {
            return Err(SimError::Calibration {
                reason: "the thrust at f_max cannot balance any drag at max_speed",
            });
        }
        c.surge_quadratic = k2;
        c.turn_gain = c.calibrate_turn(config, table)?;
        Ok(c)
    }

    fn calibrate_turn(
        &self,
        config: &WorldConfig,
        table: &fishbody::GaitTable,
    ) -> Result<f64, SimError> {
        let level =
            (config.hydro.turn_calibration_speed_level as usize).min(table.speed_levels() - 1);
        let theta = table.deflection(0);
        let curve = ThrustCurve::of(table, level, self.water_density);
        let target = config.robot.min_turning_radius;
        let lateral = curve.a * theta.sin() * self.turn_arm;
        if lateral.is_nan() || lateral <= 0.0 {
            return Err(SimError::Calibration {
                reason: "the sharpest turn has no deflection or no thrust at the calibration level",
            });
        }
        // The radius falls monotonically with the yaw rate: bisect on r, then read the moment.
        let radius_at = |r: f64| self.turning_state(curve, theta, r).radius();
        let (mut lo, mut hi) = (1e-6, 1.0);
        while radius_at(hi) > target {
            hi *= 2.0;
            if hi > 1e3 {
                return Err(SimError::Calibration {
                    reason: "no yaw rate gives the min_turning_radius",
                });
            }
        }
        if radius_at(lo) < target {
            return Err(SimError::Calibration {
                reason: "the min_turning_radius is larger than any steady turn",
            });
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if radius_at(mid) > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let r = 0.5 * (lo + hi);
        let moment = self.yaw_linear * r + self.yaw_quadratic * r * r;
        Ok(moment / lateral)
    }

    /// Surge and sway of the steady turn at yaw rate `r` (rad/s, > 0) with thrust `curve` and tail
    /// deflection `theta` (rad): the fixed point of the surge and sway equations.
    pub(crate) fn turning_state(&self, curve: ThrustCurve, theta: f64, r: f64) -> SteadyState {
        let cos = theta.cos();
        let mut u = self.straight_speed(curve, cos, 0.0);
        let mut v = 0.0;
        for _ in 0..200 {
            // Sway: k_v1 v + k_v2 |v| v = -m11 u r.
            let push = self.m11 * u * r;
            v = -positive_root(self.sway_quadratic, self.sway_linear, push);
            let u_next = self.straight_speed(curve, cos, self.m22 * v * r);
            if (u_next - u).abs() < 1e-15 {
                u = u_next;
                break;
            }
            u = u_next;
        }
        SteadyState { u, v, r }
    }

    /// Steady surge speed (m/s) with thrust `curve` scaled by `cos`, plus an extra surge force
    /// `extra` (N): the positive root of `(k_u2 + b cos) u^2 + k_u1 u = a cos + extra`, or 0.
    pub(crate) fn straight_speed(&self, curve: ThrustCurve, cos: f64, extra: f64) -> f64 {
        let force = curve.a * cos + extra;
        if force <= 0.0 {
            return 0.0;
        }
        positive_root(
            self.surge_quadratic + curve.b * cos,
            self.surge_linear,
            force,
        )
    }

    /// Predicted steady straight speed (m/s) at `speed_level` in calm water.
    pub fn steady_speed(&self, table: &fishbody::GaitTable, speed_level: usize) -> f64 {
        self.straight_speed(
            ThrustCurve::of(table, speed_level, self.water_density),
            1.0,
            0.0,
        )
    }

    /// Predicted steady turn (calm water) at `speed_level` and `turn_level`, from the same equations
    /// the simulation integrates; `None` for a straight or still gait.
    pub fn steady_turn(
        &self,
        table: &fishbody::GaitTable,
        speed_level: usize,
        turn_level: usize,
    ) -> Option<SteadyState> {
        let theta = table.deflection(turn_level);
        let curve = ThrustCurve::of(table, speed_level, self.water_density);
        let moment = self.turn_gain * curve.a * theta.abs().sin() * self.turn_arm;
        if moment.is_nan() || moment <= 0.0 {
            return None;
        }
        // Yaw rate from the yaw balance, then surge and sway at that rate.
        let r = positive_root(self.yaw_quadratic, self.yaw_linear, moment);
        let mut s = self.turning_state(curve, theta, r);
        if theta < 0.0 {
            s.v = -s.v;
            s.r = -s.r;
        }
        Some(s)
    }
}

/// Positive root `x` of `a x^2 + b x = c` for `a, b >= 0`, `c >= 0` (0 for `c <= 0`).
pub(crate) fn positive_root(a: f64, b: f64, c: f64) -> f64 {
    if c <= 0.0 {
        return 0.0;
    }
    if a <= 0.0 {
        return if b > 0.0 { c / b } else { 0.0 };
    }
    // Stable form of (-b + sqrt(b^2 + 4ac)) / 2a.
    2.0 * c / (b + (b * b + 4.0 * a * c).sqrt())
}
