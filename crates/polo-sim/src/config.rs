//! World configuration: every parameter with its unit and the reason for its default.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{SimError, finite, in_range, non_negative, positive};
use crate::math::Vec2;
use crate::substep::MAX_YAW_RATE;

/// The rectangular tank. Origin at its centre, +x toward the defender's (right) wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TankConfig {
    /// Extent along x (m). Default 3.0 m, the field of URWPGSim2D, the robot-fish water polo
    /// competition simulator (3.0 x 2.0 m).
    pub length: f64,
    /// Extent along y (m). Default 2.0 m.
    pub width: f64,
}

impl Default for TankConfig {
    fn default() -> Self {
        Self {
            length: 3.0,
            width: 2.0,
        }
    }
}

/// The gate in the middle of the right wall (`x = length / 2`): an opening into a rectangular pocket.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GateConfig {
    /// Clear width of the opening and of the pocket (m). Default 0.40 m (competition goal).
    pub width: f64,
    /// Depth of the pocket behind the wall line (m). Default 0.15 m (competition goal); it must exceed
    /// the disk diameter so a goal is possible.
    pub depth: f64,
    /// Radius of the two posts (m). Each post is a cylinder centred on the wall line just outside the
    /// opening, so the opening keeps its clear width and the disk can strike the rounded post ends.
    /// Default 0.01 m (a 20 mm post).
    pub post_radius: f64,
    /// Whether fish may swim into the pocket. Default `false`: the mouth is closed to fish (like a
    /// goal crease), so a defender cannot plug the pocket; the disk passes freely.
    pub fish_may_enter: bool,
}

impl Default for GateConfig {
    fn default() -> Self {
        Self {
            width: 0.40,
            depth: 0.15,
            post_radius: 0.01,
            fish_may_enter: false,
        }
    }
}

/// The disk (the polo): a floating puck.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DiskConfig {
    /// Radius (m). Default 0.058 m (competition ball).
    pub radius: f64,
    /// Mass (kg). Default 0.15 kg: a floating puck of this radius with a 14 mm draft displaces 0.15 kg.
    pub mass: f64,
    /// Added mass for horizontal motion (kg). Default 0.15 kg, about `rho pi a^2 h` for a floating puck
    /// (the textbook added mass of a floating disk), so the disk moves like 0.30 kg.
    pub added_mass: f64,
    /// Linear drag coefficient (N s/m). Default 0.18, with the quadratic 0.24 kg/m a deceleration of
    /// `0.6 v + 0.8 v^2` m/s^2: about 6 mm/s^2 near rest and 0.25 m/s^2 around 0.3 m/s, the coasting
    /// of URWPGSim2D, the robot-fish water-polo competition simulator. A 0.4 m/s disk coasts about 0.54 m.
    pub linear_drag: f64,
    /// Quadratic drag coefficient `0.5 rho C_D A` (kg/m). Default 0.24 (see `linear_drag`); a bluff
    /// `C_D = 1` on the 1.6e-3 m^2 wetted frontal area would give 0.8 and stop a 0.4 m/s disk in about
    /// 0.2 m, much shorter than the measured coasting.
    pub quadratic_drag: f64,
}

impl Default for DiskConfig {
    fn default() -> Self {
        Self {
            radius: 0.058,
            mass: 0.15,
            added_mass: 0.15,
            linear_drag: 0.18,
            quadratic_drag: 0.24,
        }
    }
}

impl DiskConfig {
    /// Mass plus added mass (kg): the inertia the disk shows to forces and impulses.
    pub fn effective_mass(&self) -> f64 {
        self.mass + self.added_mass
    }
}

/// Collision shape of a fish: a capsule for the rigid part and one per tail link.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FishShapeConfig {
    /// Radius of the head capsule as a fraction of half the body width. Default 1.0 (0.020 m): the
    /// head is as wide as the body.
    pub head_radius_ratio: f64,
    /// Radius of each link capsule, front to tail, as a fraction of half the body width.
    /// Default 0.7 / 0.5 / 0.35 (14, 10, 7 mm): the body tapers to the peduncle and fin.
    pub link_radius_ratios: [f64; 3],
}

impl Default for FishShapeConfig {
    fn default() -> Self {
        Self {
            head_radius_ratio: 1.0,
            link_radius_ratios: [0.7, 0.5, 0.35],
        }
    }
}

/// Hydrodynamic coefficients of a fish (surge `u`, sway `v`, yaw `r`, body frame).
///
/// The surge quadratic drag and the turning-moment gain are not here: they are calibrated from the
/// robot's `max_speed` and `min_turning_radius` (see [`crate::FishCoefficients`] and `docs/model.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HydroConfig {
    /// Water density rho (kg/m^3). Default 1000.
    pub water_density: f64,
    /// Surge added mass as a fraction of the fish mass. Default 0.1 (a slender body's surge added
    /// mass is a small fraction of its mass; `docs/model.md`).
    pub surge_added_mass_ratio: f64,
    /// Sway added mass as a fraction of the fish mass. Default 1.0 (about the displaced mass of a
    /// neutrally buoyant fish, the slender-body sway added mass).
    pub sway_added_mass_ratio: f64,
    /// Added yaw inertia as a fraction of the rigid yaw inertia `m L^2 / 12`. Default 1.0 (the sway
    /// added mass spread along the body like the body's own mass).
    pub yaw_added_inertia_ratio: f64,
    /// Linear surge drag (N s/m). Default 0.05: skin friction at low speed, a tenth of the drag at
    /// top speed; the quadratic part is calibrated.
    pub surge_linear_drag: f64,
    /// Linear sway drag (N s/m). Default 0.5.
    pub sway_linear_drag: f64,
    /// Drag coefficient of the body moving sideways, on the side area `L H`. Default 1.0 (short
    /// cylinder sideways, the textbook drag coefficient): quadratic sway drag `0.5 rho C_D L H` = 15.6 kg/m.
    pub sway_drag_coefficient: f64,
    /// Linear yaw drag (N m s). Default 0.002.
    pub yaw_linear_drag: f64,
    /// Drag coefficient of the body sweeping sideways when it yaws: quadratic yaw drag
    /// `rho C_D H (L/2)^4 / 4` (strip theory about the centre) = 0.031 kg m^2 with the default 1.0.
    pub yaw_drag_coefficient: f64,
    /// Fastest change of the tail deflection (rad/s): the servos slew toward a new turn level instead
    /// of jumping. Default 6 rad/s (a hobby servo's 0.1 s per 60 deg no-load speed, slowed by the
    /// water): a full left-to-right switch takes about 0.17 s.
    pub deflection_rate: f64,
    /// Speed level at which the sharpest turn is calibrated to the robot's `min_turning_radius`.
    /// Default 15 (f_max = 2 Hz); the turning radius depends little on the level because both the
    /// turning moment and the swimming speed scale with the tail-beat frequency.
    pub turn_calibration_speed_level: u8,
}

impl Default for HydroConfig {
    fn default() -> Self {
        Self {
            water_density: 1000.0,
            surge_added_mass_ratio: 0.1,
            sway_added_mass_ratio: 1.0,
            yaw_added_inertia_ratio: 1.0,
            surge_linear_drag: 0.05,
            sway_linear_drag: 0.5,
            sway_drag_coefficient: 1.0,
            yaw_linear_drag: 0.002,
            yaw_drag_coefficient: 1.0,
            deflection_rate: 6.0,
            turn_calibration_speed_level: 15,
        }
    }
}

/// Contact materials and solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactConfig {
    /// Restitution of fish against disk. Default 0.8: with the default masses a nose push at speed `v`
    /// sends a resting disk off at about 1.17 v (URWPGSim2D's ball leaves at about 1.24 v).
    pub fish_disk_restitution: f64,
    /// Coulomb friction of fish against disk. Default 0.3.
    pub fish_disk_friction: f64,
    /// Restitution of fish against fish. Default 0.2 (soft bodies cushioned by water).
    pub fish_fish_restitution: f64,
    /// Coulomb friction of fish against fish. Default 0.3.
    pub fish_fish_friction: f64,
    /// Restitution of the disk against walls and posts. Default 0.5.
    pub disk_wall_restitution: f64,
    /// Restitution of fish against walls and posts. Default 0.1.
    pub fish_wall_restitution: f64,
    /// Coulomb friction against walls and posts. Default 0.2.
    pub wall_friction: f64,
    /// Contacts are created for gaps below this (m) and stop approach speeds that would close the gap
    /// within the sub-step (speculative contacts), so nothing tunnels. Default 0.03 m, above the
    /// 0.02 m a body at `max_speed` covers in a sub-step.
    pub speculative_margin: f64,
    /// Share of a remaining penetration removed each sub-step. Default 0.8.
    pub position_correction: f64,
    /// Penetration left uncorrected to keep resting contacts steady (m). Default 0.0005.
    pub slop: f64,
    /// Velocity iterations of the sequential-impulse solver. Default 4.
    pub iterations: u32,
    /// Largest speed of a tail point's own motion (relative to the fish) that contacts feel (m/s).
    /// The tail is driven kinematically; without a cap a fast servo slew (the tip can sweep at
    /// 1.4 m/s when the turn command flips) would strike like an infinitely strong motor and spin
    /// both fish up. Default 0.6 m/s: above the tip speed of a full-frequency beat (`2 pi f A_L` =
    /// 0.46 m/s), so patting is untouched, and about what a small servo's stall torque can sustain
    /// against another body.
    pub tail_contact_speed: f64,
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            fish_disk_restitution: 0.8,
            fish_disk_friction: 0.3,
            fish_fish_restitution: 0.2,
            fish_fish_friction: 0.3,
            disk_wall_restitution: 0.5,
            fish_wall_restitution: 0.1,
            wall_friction: 0.2,
            speculative_margin: 0.03,
            position_correction: 0.8,
            slop: 0.0005,
            iterations: 4,
            tail_contact_speed: 0.6,
        }
    }
}

/// Most physics sub-steps in one control period (a control step of 0.1 s at `dt` = 10 us): beyond it
/// one control step would take minutes to compute.
pub const MAX_SUBSTEPS: u32 = 10_000;

/// Time stepping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhysicsConfig {
    /// Physics sub-step (s). Default 0.01 s; at least `control_period / MAX_SUBSTEPS`, and short
    /// enough that `max_speed * dt` stays within the tank's width.
    pub dt: f64,
    /// Control period (s): one [`crate::World::step`]. Default 0.1 s, the paper's and competition's
    /// decision cycle; it must be a whole number of sub-steps.
    pub control_period: f64,
    /// Control steps before a trial is truncated. Default 3000 (300 s, a 5-minute match).
    pub max_steps: u32,
    /// Safety cap on any body's speed (m/s). Default 1.5 m/s, more than three times the top swimming
    /// speed; it is never reached by swimming and pushing, it only bounds the sub-step displacement.
    pub max_speed: f64,
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            control_period: 0.1,
            max_steps: 3000,
            max_speed: 1.5,
        }
    }
}

/// Random water disturbance and vision noise. Any intensity 0 switches that part off exactly
/// (no random numbers are drawn for it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DisturbanceConfig {
    /// Stationary standard deviation of each component of the local water current felt by each body
    /// (m/s), an Ornstein-Uhlenbeck process per body. Default 0.01 m/s (2.4% of top speed): a disk
    /// left alone wanders about 0.35 m per axis in a 5-minute match (`sqrt(2 sigma^2 tau t)`).
    /// At most `physics.max_speed`.
    pub current_std: f64,
    /// Standard deviation of the water's rotation felt by each fish (rad/s), also Ornstein-Uhlenbeck.
    /// Default 0.03 rad/s: an uncorrected straight swimmer's heading wanders about 11 deg in 10 s.
    /// At most 10 rad/s, the cap on a fish's yaw rate.
    pub yaw_current_std: f64,
    /// Correlation time of the currents (s). Default 2.0 s: eddies the size of the fish passing at
    /// swimming speed. The currents are sampled once per control period.
    pub correlation_time: f64,
    /// Half-width of the uniform vision noise on observed positions, per axis (m). Default 0.03 m
    /// (the competition vision of URWPGSim2D). At most the tank's longer side.
    pub vision_position_noise: f64,
    /// Half-width of the uniform vision noise on observed headings (rad). Default 5 deg; at most pi.
    pub vision_heading_noise: f64,
}

impl Default for DisturbanceConfig {
    fn default() -> Self {
        Self {
            current_std: 0.01,
            yaw_current_std: 0.03,
            correlation_time: 2.0,
            vision_position_noise: 0.03,
            vision_heading_noise: 5.0_f64.to_radians(),
        }
    }
}

impl DisturbanceConfig {
    /// Calm water and exact vision: every intensity zero.
    pub const CALM: DisturbanceConfig = DisturbanceConfig {
        current_std: 0.0,
        yaw_current_std: 0.0,
        correlation_time: 2.0,
        vision_position_noise: 0.0,
        vision_heading_noise: 0.0,
    };

    /// `true` when every intensity is zero.
    pub fn is_calm(&self) -> bool {
        self.current_std == 0.0
            && self.yaw_current_std == 0.0
            && self.vision_position_noise == 0.0
            && self.vision_heading_noise == 0.0
    }
}

/// An axis-aligned rectangle (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Lower-left corner (m).
    pub min: Vec2,
    /// Upper-right corner (m).
    pub max: Vec2,
}

impl Rect {
    /// The rectangle `[x0, x1] x [y0, y1]` (m).
    pub fn new(x0: f64, x1: f64, y0: f64, y1: f64) -> Self {
        Self {
            min: Vec2::new(x0, y0),
            max: Vec2::new(x1, y1),
        }
    }

    /// Centre (m).
    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }

    fn validate(&self, what: &'static str) -> Result<(), SimError> {
        for v in [self.min.x, self.min.y, self.max.x, self.max.y] {
            finite(what, v)?;
        }
        if self.min.x > self.max.x || self.min.y > self.max.y {
            return Err(SimError::OutOfRange {
                what,
                value: self.min.x,
                min: f64::NEG_INFINITY,
                max: self.max.x,
            });
        }
        Ok(())
    }
}

/// Where one fish may start: its centre in `area`, its heading within `heading +/- heading_spread`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StartRegion {
    /// Region of the fish's centre (m).
    pub area: Rect,
    /// Central heading (rad).
    pub heading: f64,
    /// Half-width of the uniform heading range (rad), in `[0, pi]`.
    pub heading_spread: f64,
}

/// Random start regions used by [`crate::World::reset`] (paper Fig. 13(a): the offence on the left,
/// the defender in front of its gate, the disk between them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StartRegions {
    /// Fish 0, the attacker. Default x in [-1.3, -0.7], y in [-0.6, 0.6], facing +x +/- 45 deg.
    pub attacker: StartRegion,
    /// Fish 1, the blocker. Default the same region as the attacker.
    pub blocker: StartRegion,
    /// Fish 2, the defender. Default x in [0.9, 1.2], y in [-0.3, 0.3], facing -x +/- 45 deg.
    pub defender: StartRegion,
    /// The disk's centre. Default x in [-0.4, 0.4], y in [-0.5, 0.5].
    pub disk: Rect,
    /// Smallest gap between any two bodies at a random start (m). Default 0.05 m.
    pub min_clearance: f64,
}

impl Default for StartRegions {
    fn default() -> Self {
        let offence = StartRegion {
            area: Rect::new(-1.3, -0.7, -0.6, 0.6),
            heading: 0.0,
            heading_spread: PI / 4.0,
        };
        Self {
            attacker: offence,
            blocker: offence,
            defender: StartRegion {
                area: Rect::new(0.9, 1.2, -0.3, 0.3),
                heading: PI,
                heading_spread: PI / 4.0,
            },
            disk: Rect::new(-0.4, 0.4, -0.5, 0.5),
            min_clearance: 0.05,
        }
    }
}

/// Everything that defines a world. `Default` is the documented competition setting with the
/// Table I robot, default disturbances (mild current, competition vision noise).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WorldConfig {
    /// Tank size.
    pub tank: TankConfig,
    /// Gate and pocket.
    pub gate: GateConfig,
    /// The disk.
    pub disk: DiskConfig,
    /// The robot fish (paper Table I by default).
    pub robot: fishbody::RobotSpec,
    /// The gait table: speed and turn levels, body wave, deflections.
    pub gait: fishbody::GaitTableConfig,
    /// Fish collision shapes.
    pub shape: FishShapeConfig,
    /// Fish hydrodynamics.
    pub hydro: HydroConfig,
    /// Contacts.
    pub contact: ContactConfig,
    /// Time stepping.
    pub physics: PhysicsConfig,
    /// Water disturbance and vision noise.
    pub disturbance: DisturbanceConfig,
    /// Random start regions.
    pub start: StartRegions,
}

impl WorldConfig {
    /// The default world in calm water with exact vision: the setting of the calibration tests.
    pub fn calm() -> Self {
        Self {
            disturbance: DisturbanceConfig::CALM,
            ..Self::default()
        }
    }

    /// Checks every value of the configuration that this crate owns (the robot and gait table are
    /// checked by `fishbody` when the world builds its gait table).
    ///
    /// # Errors
    /// [`SimError::NonFinite`], [`SimError::NonPositive`], [`SimError::Negative`],
    /// [`SimError::OutOfRange`], [`SimError::GateWiderThanWall`], [`SimError::PocketTooSmall`],
    /// [`SimError::ControlPeriodNotMultiple`], [`SimError::StartRegionOutsideTank`].
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_arena()?;
        self.validate_hydro()?;
        self.validate_contact()?;
        self.validate_timing()?;
        self.validate_disturbance()?;
        self.validate_start()
    }

    /// The tank, the gate, the disk and the collision shape.
    fn validate_arena(&self) -> Result<(), SimError> {
        positive("tank.length", self.tank.length)?;
        positive("tank.width", self.tank.width)?;
        positive("gate.width", self.gate.width)?;
        positive("gate.depth", self.gate.depth)?;
        non_negative("gate.post_radius", self.gate.post_radius)?;
        let gate = self.gate.width + 4.0 * self.gate.post_radius;
        if gate >= self.tank.width {
            return Err(SimError::GateWiderThanWall {
                gate,
                wall: self.tank.width,
            });
        }
        positive("disk.radius", self.disk.radius)?;
        positive("disk.mass", self.disk.mass)?;
        non_negative("disk.added_mass", self.disk.added_mass)?;
        non_negative("disk.linear_drag", self.disk.linear_drag)?;
        non_negative("disk.quadratic_drag", self.disk.quadratic_drag)?;
        let diameter = 2.0 * self.disk.radius;
        if diameter >= self.gate.width || diameter >= self.gate.depth {
            return Err(SimError::PocketTooSmall {
                width: self.gate.width,
                depth: self.gate.depth,
                radius: self.disk.radius,
            });
        }
        in_range(
            "shape.head_radius_ratio",
            self.shape.head_radius_ratio,
            0.05,
            2.0,
        )?;
        for r in self.shape.link_radius_ratios {
            in_range("shape.link_radius_ratios", r, 0.05, 2.0)?;
        }
        Ok(())
    }

    fn validate_hydro(&self) -> Result<(), SimError> {
        let h = &self.hydro;
        positive("hydro.water_density", h.water_density)?;
        non_negative("hydro.surge_added_mass_ratio", h.surge_added_mass_ratio)?;
        non_negative("hydro.sway_added_mass_ratio", h.sway_added_mass_ratio)?;
        non_negative("hydro.yaw_added_inertia_ratio", h.yaw_added_inertia_ratio)?;
        non_negative("hydro.surge_linear_drag", h.surge_linear_drag)?;
        non_negative("hydro.sway_linear_drag", h.sway_linear_drag)?;
        positive("hydro.sway_drag_coefficient", h.sway_drag_coefficient)?;
        non_negative("hydro.yaw_linear_drag", h.yaw_linear_drag)?;
        positive("hydro.yaw_drag_coefficient", h.yaw_drag_coefficient)?;
        positive("hydro.deflection_rate", h.deflection_rate)?;
        Ok(())
    }

    fn validate_contact(&self) -> Result<(), SimError> {
        let c = &self.contact;
        for (what, e) in [
            ("contact.fish_disk_restitution", c.fish_disk_restitution),
            ("contact.fish_fish_restitution", c.fish_fish_restitution),
            ("contact.disk_wall_restitution", c.disk_wall_restitution),
            ("contact.fish_wall_restitution", c.fish_wall_restitution),
            ("contact.position_correction", c.position_correction),
        ] {
            in_range(what, e, 0.0, 1.0)?;
        }
        non_negative("contact.fish_disk_friction", c.fish_disk_friction)?;
        non_negative("contact.fish_fish_friction", c.fish_fish_friction)?;
        non_negative("contact.wall_friction", c.wall_friction)?;
        non_negative("contact.slop", c.slop)?;
        non_negative("contact.tail_contact_speed", c.tail_contact_speed)?;
        if c.iterations == 0 {
            return Err(SimError::NonPositive {
                what: "contact.iterations",
                value: 0.0,
            });
        }
        Ok(())
    }

    /// The time step, the control period and the speculative margin that keeps bodies from tunnelling.
    fn validate_timing(&self) -> Result<(), SimError> {
        let p = &self.physics;
        let c = &self.contact;
        positive("physics.dt", p.dt)?;
        positive("physics.control_period", p.control_period)?;
        positive("physics.max_speed", p.max_speed)?;
        positive("contact.speculative_margin", c.speculative_margin)?;
        // Relative tolerance of the comparisons below: `1.5 * 0.1` is 0.15000000000000002, which
        // must not refuse a margin of 0.15.
        const ROUNDING: f64 = 1e-9;
        let travel = p.max_speed * p.dt;
        if c.speculative_margin < travel * (1.0 - ROUNDING) {
            return Err(SimError::OutOfRange {
                what: "contact.speculative_margin (>= max_speed * dt, or bodies could tunnel)",
                value: c.speculative_margin,
                min: travel,
                max: f64::INFINITY,
            });
        }
        // The wall escape resolves shallow penetrations only: no body may cross the tank in one
        // sub-step (and an enormous step overflows the positions to NaN).
        let tank = self.tank.length.min(self.tank.width);
        if travel > tank {
            return Err(SimError::OutOfRange {
                what: "physics.max_speed * physics.dt (at most the tank's width)",
                value: travel,
                min: 0.0,
                max: tank,
            });
        }
        let ratio = p.control_period / p.dt;
        if ratio.round() > f64::from(MAX_SUBSTEPS) {
            return Err(SimError::OutOfRange {
                what: "physics.dt (at most MAX_SUBSTEPS sub-steps per control period)",
                value: p.dt,
                min: p.control_period / f64::from(MAX_SUBSTEPS),
                max: p.control_period,
            });
        }
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > ROUNDING * ratio {
            return Err(SimError::ControlPeriodNotMultiple {
                control_period: p.control_period,
                dt: p.dt,
            });
        }
        if p.max_steps == 0 {
            return Err(SimError::NonPositive {
                what: "physics.max_steps",
                value: 0.0,
            });
        }
        Ok(())
    }

    fn validate_disturbance(&self) -> Result<(), SimError> {
        let d = &self.disturbance;
        non_negative("disturbance.current_std", d.current_std)?;
        non_negative("disturbance.yaw_current_std", d.yaw_current_std)?;
        // No body can follow a current beyond the speed caps, and huge ones overflow the drag to NaN.
        in_range(
            "disturbance.current_std (at most physics.max_speed)",
            d.current_std,
            0.0,
            self.physics.max_speed,
        )?;
        in_range(
            "disturbance.yaw_current_std (at most the 10 rad/s yaw-rate cap)",
            d.yaw_current_std,
            0.0,
            MAX_YAW_RATE,
        )?;
        positive("disturbance.correlation_time", d.correlation_time)?;
        non_negative("disturbance.vision_position_noise", d.vision_position_noise)?;
        non_negative("disturbance.vision_heading_noise", d.vision_heading_noise)?;
        // The uniform noise needs a finite range (near f64::MAX the draw panics); noise wider than
        // the tank or than half a turn carries no information anyway.
        in_range(
            "disturbance.vision_position_noise (at most the tank's longer side)",
            d.vision_position_noise,
            0.0,
            self.tank.length.max(self.tank.width),
        )?;
        in_range(
            "disturbance.vision_heading_noise",
            d.vision_heading_noise,
            0.0,
            PI,
        )?;
        Ok(())
    }

    fn validate_start(&self) -> Result<(), SimError> {
        let s = &self.start;
        let half = Vec2::new(self.tank.length, self.tank.width) * 0.5;
        let inside = |r: &Rect| {
            r.min.x > -half.x && r.max.x < half.x && r.min.y > -half.y && r.max.y < half.y
        };
        for (what, region) in [
            ("attacker", &s.attacker),
            ("blocker", &s.blocker),
            ("defender", &s.defender),
        ] {
            region.area.validate("start region")?;
            finite("start heading", region.heading)?;
            non_negative("start heading_spread", region.heading_spread)?;
            // Headings wrap at half a turn; near f64::MAX the uniform draw would panic.
            in_range("start heading_spread", region.heading_spread, 0.0, PI)?;
            if !inside(&region.area) {
                return Err(SimError::StartRegionOutsideTank { what });
            }
        }
        s.disk.validate("start region")?;
        if !inside(&s.disk) {
            return Err(SimError::StartRegionOutsideTank { what: "disk" });
        }
        non_negative("start.min_clearance", s.min_clearance)?;
        Ok(())
    }
}
