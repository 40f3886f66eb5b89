//! One robot fish: rigid head and fore-body, kinematic 3-link tail, hydrodynamics.

use serde::{Deserialize, Serialize};

use crate::command::FishCommand;
use crate::deflection::DeflectionTable;
use crate::hydro::FishCoefficients;
use crate::math::{Vec2, unit, wrap_angle};
use crate::state::{FishState, Pose};
use crate::tail::{TailKinematics, small_unit};

/// Joints of the tail including the first one (3 links).
pub(crate) const TAIL_POINTS: usize = 4;

/// Fixed shape numbers of a fish, derived once from the configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FishGeometry {
    /// Half the length of the rigid part (m): centre to nose, and centre to first joint.
    pub head_half: f64,
    /// Radius of the head capsule (m).
    pub head_radius: f64,
    /// Radii of the link capsules, front to tail (m).
    pub link_radii: [f64; 3],
    /// Link lengths, front to tail (m).
    pub link_lengths: [f64; 3],
    /// Offset of the bounding circle's centre ahead of the fish's centre (m).
    pub bound_offset: f64,
    /// Radius of a circle that contains every collision shape whatever the tail does (m).
    pub bound_radius: f64,
    /// Per-joint share of the tail deflection, front to tail.
    pub deflection_weights: [f64; 3],
    /// Radius of the circle around each collision capsule, from its midpoint (m).
    pub segment_reach: [f64; 4],
    /// Largest capsule radius (m): the head's or a link's.
    pub widest_radius: f64,
}

impl FishGeometry {
    pub(crate) fn new(config: &crate::WorldConfig) -> Self {
        let spec = &config.robot;
        let half_width = 0.5 * spec.body_width;
        let head_half = 0.5 * spec.head_length();
        let head_radius = (half_width * config.shape.head_radius_ratio).min(head_half);
        let link_radii = config.shape.link_radius_ratios.map(|r| r * half_width);
        let link_lengths = [
            spec.link_lengths[0],
            spec.link_lengths[1],
            spec.link_lengths[2],
        ];
        let tail: f64 = link_lengths.iter().sum();
        let max_radius = link_radii.iter().fold(head_radius, |m, &r| m.max(r));
        let bound_offset = -0.5 * tail;
        let core = (head_half + 0.5 * tail).max((head_half - 0.5 * tail).abs() + tail);
        let w = &config.gait.deflection_weights;
        Self {
            head_half,
            head_radius,
            link_radii,
            link_lengths,
            bound_offset,
            bound_radius: core + max_radius,
            widest_radius: max_radius,
            deflection_weights: [w[0], w[1], w[2]],
            segment_reach: [
                head_half,
                0.5 * link_lengths[0] + link_radii[0],
                0.5 * link_lengths[1] + link_radii[1],
                0.5 * link_lengths[2] + link_radii[2],
            ],
        }
    }
}

/// Dynamic state of one fish.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct FishBody {
    /// Centre of the rigid part (m, world).
    pub position: Vec2,
    /// Heading (rad, wrapped).
    pub heading: f64,
    /// Velocity over ground (m/s, world).
    pub velocity: Vec2,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
    /// Tail-beat phase (cycles, [0, 1)).
    pub phase: f64,
    /// Current tail deflection (rad), slewing toward the commanded one at the servo rate.
    pub deflection: f64,
    /// Command in force (levels already clamped to the table).
    pub command: FishCommand,
    /// Tail joint points in the body frame (m): x forward, y left, origin at the centre.
    pub tail: [Vec2; TAIL_POINTS],
    /// Local water velocity (m/s, world), the disturbance current.
    pub current: Vec2,
    /// Local water rotation (rad/s), the disturbance yaw current.
    pub yaw_current: f64,
    /// `unit(heading)`, kept in step with `heading` (saved too, so a restore is exact between
    /// sub-steps; checked against `heading` on load).
    pub fwd: Vec2,
    /// `(sin, cos)` of `deflection`, kept in step with it.
    pub deflection_sin_cos: (f64, f64),
    /// Rotation of each tail link by `deflection`.
    pub deflection_axes: [Vec2; 3],
}

impl FishBody {
    pub fn at_rest(pose: Pose) -> Self {
        let heading = wrap_angle(pose.heading);
        Self {
            position: pose.position,
            heading,
            velocity: Vec2::ZERO,
            yaw_rate: 0.0,
            phase: 0.0,
            deflection: 0.0,
            command: FishCommand::STOP,
            tail: [Vec2::ZERO; TAIL_POINTS],
            current: Vec2::ZERO,
            yaw_current: 0.0,
            fwd: unit(heading),
            deflection_sin_cos: (0.0, 1.0),
            deflection_axes: [Vec2::X; 3],
        }
    }

    /// Whether the cached trigonometry agrees with `heading` and `deflection` (a load check).
    pub fn cache_consistent(&self, tail: &TailKinematics) -> bool {
        let mut fresh = *self;
        fresh.refresh_cache(tail);
        let close = |a: Vec2, b: Vec2| (a - b).length() < 1e-9;
        close(fresh.fwd, self.fwd)
            && (fresh.deflection_sin_cos.0 - self.deflection_sin_cos.0).abs() < 1e-12
            && (fresh.deflection_sin_cos.1 - self.deflection_sin_cos.1).abs() < 1e-12
            && fresh
                .deflection_axes
                .iter()
                .zip(&self.deflection_axes)
                .all(|(&a, &b)| close(a, b))
    }

    /// Recomputes the forward axis from `heading` with library trigonometry, removing the drift of
    /// [`FishBody::turn_by`]'s series rotation. (The deflection's sine, cosine and axes need no such
    /// refresh: [`FishBody::set_deflection`] computes them exactly whenever the deflection changes.)
    #[inline]
    pub fn refresh_heading(&mut self) {
        self.fwd = unit(self.heading);
    }

    /// Recomputes the deflection's sine, cosine and link rotations from `deflection`.
    #[inline]
    pub fn refresh_deflection(&mut self, tail: &TailKinematics) {
        self.deflection_sin_cos = self.deflection.sin_cos();
        self.deflection_axes = tail.deflection_axes(self.deflection);
    }

    /// Recomputes all the cached trigonometry from `heading` and `deflection`.
    pub fn refresh_cache(&mut self, tail: &TailKinematics) {
        self.refresh_heading();
        self.refresh_deflection(tail);
    }

    /// Turns the fish by `angle` (rad, small: one sub-step of yaw). The cached axis is rotated with
    /// a series sine and cosine instead of library trigonometry (exact to rounding for
    /// `|angle| <= 0.1`); [`FishBody::refresh_heading`] at every control step removes any drift.
    #[inline]
    pub fn turn_by(&mut self, angle: f64) {
        self.heading = wrap_angle(self.heading + angle);
        let Vec2 { x: cos, y: sin } = small_unit(angle);
        self.fwd = Vec2::new(
            cos * self.fwd.x - sin * self.fwd.y,
            sin * self.fwd.x + cos * self.fwd.y,
        );
    }

    /// Sets the tail deflection (rad) and its cached sine, cosine and link rotations, only on a
    /// change: from `known` when it holds the deflection (the same values), computed otherwise.
    #[inline]
    pub fn set_deflection(
        &mut self,
        deflection: f64,
        tail: &TailKinematics,
        known: &DeflectionTable,
    ) {
        if deflection.to_bits() != self.deflection.to_bits() {
            self.deflection = deflection;
            match known.get(deflection) {
                Some(trig) => {
                    self.deflection_sin_cos = trig.sin_cos;
                    self.deflection_axes = trig.axes;
                }
                None => self.refresh_deflection(tail),
            }
        }
    }

    /// Unit vectors forward and to the left.
    #[inline]
    pub fn axes(&self) -> (Vec2, Vec2) {
        (self.fwd, self.fwd.perp())
    }

    /// Integrates the hydrodynamic forces over `dt` (s): thrust, turning moment, added-mass
    /// coupling and drag, on the velocity relative to the local water.
    #[inline]
    pub fn apply_hydrodynamics(&mut self, k: &HydroStep, thrust: Thrust) {
        let (fwd, left) = self.axes();
        let rel = self.velocity - self.current;
        let u = rel.dot(fwd);
        let v = rel.dot(left);
        let r = self.yaw_rate - self.yaw_current;
        let (sin_t, cos_t) = self.deflection_sin_cos;
        let surge_force = (thrust.a - thrust.b * u * u) * cos_t;
        // World-frame storage already turns (u, v) with the body; only the added-mass part of the
        // Coriolis terms remains: (m22 - m11) v r in surge, (m22 - m11) u r in sway.
        let coupling = k.added_mass_difference * r;
        let u_new = (u + k.dt_m11 * (surge_force + coupling * v))
            / (1.0 + k.dt_m11 * (k.surge_linear + k.surge_quadratic * u.abs()));
        let v_new = (v + k.dt_m22 * coupling * u)
            / (1.0 + k.dt_m22 * (k.sway_linear + k.sway_quadratic * v.abs()));
        let moment = k.moment_per_thrust * thrust.a * sin_t;
        let r_new =
            (r + k.dt_i33 * moment) / (1.0 + k.dt_i33 * (k.yaw_linear + k.yaw_quadratic * r.abs()));
        self.velocity = self.current + fwd * u_new + left * v_new;
        self.yaw_rate = self.yaw_current + r_new;
    }

    /// Public state with world-frame tail points.
    pub fn state(&self, geometry: &FishGeometry) -> FishState {
        let (fwd, left) = self.axes();
        let to_world = |p: Vec2| self.position + fwd * p.x + left * p.y;
        FishState {
            pose: Pose {
                position: self.position,
                heading: self.heading,
            },
            velocity: self.velocity,
            yaw_rate: self.yaw_rate,
            tail: self.tail.map(to_world),
            nose: self.position + fwd * geometry.head_half,
        }
    }

    /// Kinetic energy (J) with the added masses.
    pub fn kinetic_energy(&self, c: &FishCoefficients) -> f64 {
        let (fwd, left) = self.axes();
        let u = self.velocity.dot(fwd);
        let v = self.velocity.dot(left);
        0.5 * (c.m11 * u * u + c.m22 * v * v + c.i33 * self.yaw_rate * self.yaw_rate)
    }
}

/// The fish coefficients pre-divided for one sub-step of `dt` (no divisions on the hot path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HydroStep {
    pub dt_m11: f64,
    pub dt_m22: f64,
    pub dt_i33: f64,
    pub added_mass_difference: f64,
    pub moment_per_thrust: f64,
    pub surge_linear: f64,
    pub surge_quadratic: f64,
    pub sway_linear: f64,
    pub sway_quadratic: f64,
    pub yaw_linear: f64,
    pub yaw_quadratic: f64,
}

impl HydroStep {
    pub fn new(c: &FishCoefficients, dt: f64) -> Self {
        Self {
            dt_m11: dt / c.m11,
            dt_m22: dt / c.m22,
            dt_i33: dt / c.i33,
            added_mass_difference: c.m22 - c.m11,
            moment_per_thrust: c.turn_gain * c.turn_arm,
            surge_linear: c.surge_linear,
            surge_quadratic: c.surge_quadratic,
            sway_linear: c.sway_linear,
            sway_quadratic: c.sway_quadratic,
            yaw_linear: c.yaw_linear,
            yaw_quadratic: c.yaw_quadratic,
        }
    }
}

/// Thrust terms of one fish for one sub-step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Thrust {
    /// Thrust at rest, `T(f, 0)` (N).
    pub a: f64,
    /// Thrust loss per squared speed (kg/m): `T(f, u) = a - b u^2`.
    pub b: f64,
}
