//! The immutable part of a world: its configuration and everything derived from it (gait table,
//! calibrated coefficients, geometry, per-level tables), plus the start-state rules.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::arena::Arena;
use crate::config::{StartRegion, WorldConfig};
use crate::deflection::DeflectionTable;
use crate::disturbance::ou_coefficients;
use crate::error::SimError;
use crate::fish::{FishBody, FishGeometry, HydroStep};
use crate::hydro::{FishCoefficients, ThrustCurve};
use crate::math::{Vec2, closest_between_segments, closest_on_segment, wrap_angle};
use crate::narrowphase::{FishCollider, RejectLimits};
use crate::state::{Pose, StartState};
use crate::tail::TailKinematics;

/// Attempts at drawing a non-overlapping random start before falling back to the validated one.
const START_ATTEMPTS: usize = 1000;

/// The immutable part of a world: configuration and the tables derived from it.
#[derive(Debug)]
pub(crate) struct Model {
    pub config: WorldConfig,
    pub table: fishbody::GaitTable,
    pub coefficients: FishCoefficients,
    pub geometry: FishGeometry,
    pub arena: Arena,
    pub thrust: Vec<ThrustCurve>,
    pub substeps: u32,
    pub fallback_start: StartState,
    pub tail: TailKinematics,
    pub hydro: HydroStep,
    /// Tail phase advance per sub-step of each speed level (cycles).
    pub phase_steps: Vec<f64>,
    /// Tail deflection of each turn level (rad).
    pub deflections: Vec<f64>,
    /// Largest change of the tail deflection in one sub-step (rad).
    pub max_deflection_step: f64,
    /// Trigonometry of every deflection a complete slew between turn levels passes through.
    pub deflection_trig: DeflectionTable,
    /// Squared rejection distances of the contact detection.
    pub reject_limits: RejectLimits,
    /// Inverse masses of the contact solver's bodies, divided once: a fish's `1 / m11`, `1 / m22`,
    /// `1 / I33`, and the disk's `1 / (mass + added mass)`.
    pub inverse_masses: InverseMasses,
    /// `1 / dt` (1/s).
    pub inv_dt: f64,
    /// Decay and innovation of the water current's and the yaw current's OU step over one control
    /// period ([`ou_coefficients`]).
    pub current_ou: (f64, f64),
    pub yaw_current_ou: (f64, f64),
}

/// Inverse masses of the contact solver's bodies (see [`Model::inverse_masses`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InverseMasses {
    pub fish_m11: f64,
    pub fish_m22: f64,
    pub fish_i33: f64,
    pub disk: f64,
}

impl InverseMasses {
    fn new(c: &FishCoefficients, disk: &crate::config::DiskConfig) -> Self {
        Self {
            fish_m11: 1.0 / c.m11,
            fish_m22: 1.0 / c.m22,
            fish_i33: 1.0 / c.i33,
            disk: 1.0 / disk.effective_mass(),
        }
    }
}

/// Validates `config` and builds its gait table, which must have the levels `FishCommand` addresses.
fn checked_gait_table(config: &WorldConfig) -> Result<fishbody::GaitTable, SimError> {
    config.validate()?;
    config.robot.validate()?;
    if config.robot.link_count() != 3 {
        return Err(SimError::UnsupportedLinkCount {
            links: config.robot.link_count(),
        });
    }
    let table = fishbody::GaitTable::new(&config.robot, &config.gait)?;
    if table.speed_levels() < 16 {
        return Err(SimError::TooFewLevels {
            what: "speed levels",
            needed: 16,
            got: table.speed_levels(),
        });
    }
    if table.turn_levels() < 15 {
        return Err(SimError::TooFewLevels {
            what: "turn levels",
            needed: 15,
            got: table.turn_levels(),
        });
    }
    Ok(table)
}

impl Model {
    /// Validates `config` and derives everything a world needs from it.
    pub fn build(config: WorldConfig) -> Result<Model, SimError> {
        let table = checked_gait_table(&config)?;
        let coefficients = FishCoefficients::calibrate(&config, &table)?;
        let geometry = FishGeometry::new(&config);
        let tail = TailKinematics::new(&table, &geometry);
        let dt = config.physics.dt;
        let hydro = HydroStep::new(&coefficients, dt);
        let phase_steps = (0..table.speed_levels())
            .map(|l| table.frequency(l) * dt)
            .collect();
        let deflections: Vec<f64> = (0..table.turn_levels())
            .map(|l| table.deflection(l))
            .collect();
        let max_deflection_step = config.hydro.deflection_rate * dt;
        let deflection_trig = DeflectionTable::new(&tail, &deflections, max_deflection_step);
        let arena = Arena::new(&config);
        let reject_limits = RejectLimits::new(
            &geometry,
            &config.contact,
            config.disk.radius,
            arena.post_radius,
        );
        let rho = config.hydro.water_density;
        let thrust = (0..table.speed_levels())
            .map(|level| ThrustCurve::of(&table, level, rho))
            .collect();
        let substeps = (config.physics.control_period / config.physics.dt).round() as u32;
        let inverse_masses = InverseMasses::new(&coefficients, &config.disk);
        let inv_dt = 1.0 / dt;
        let d = &config.disturbance;
        let period = config.physics.control_period;
        let current_ou = ou_coefficients(d.current_std, d.correlation_time, period);
        let yaw_current_ou = ou_coefficients(d.yaw_current_std, d.correlation_time, period);
        let mut model = Model {
            config,
            table,
            coefficients,
            geometry,
            arena,
            thrust,
            substeps,
            fallback_start: StartState::default(),
            tail,
            hydro,
            phase_steps,
            deflections,
            max_deflection_step,
            deflection_trig,
            reject_limits,
            inverse_masses,
            inv_dt,
            current_ou,
            yaw_current_ou,
        };
        model.fallback_start = model.sample_start(0).ok_or(SimError::Overlap {
            a: "start regions",
            b: "each other (no valid random start found)",
        })?;
        Ok(model)
    }

    /// A random start from the start regions, or `None` if `START_ATTEMPTS` draws all overlap.
    pub fn sample_start(&self, seed: u64) -> Option<StartState> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, 0));
        let s = self.config.start;
        let pose = |region: &StartRegion, rng: &mut Xoshiro256PlusPlus| {
            let p = uniform_in(rng, region.area.min, region.area.max);
            let spread = region.heading_spread;
            let h = if spread > 0.0 {
                rng.random_range(-spread..=spread)
            } else {
                0.0
            };
            Pose {
                position: p,
                heading: wrap_angle(region.heading + h),
            }
        };
        for _ in 0..START_ATTEMPTS {
            let fish = [
                pose(&s.attacker, &mut rng),
                pose(&s.blocker, &mut rng),
                pose(&s.defender, &mut rng),
            ];
            let disk = uniform_in(&mut rng, s.disk.min, s.disk.max);
            let start = StartState { fish, disk };
            if self.start_error(&start, s.min_clearance).is_none() {
                return Some(start);
            }
        }
        None
    }

    /// Why `start` is not a valid start with gaps of at least `clearance` (m), if it is not.
    pub fn start_error(&self, start: &StartState, clearance: f64) -> Option<SimError> {
        const NAMES: [&str; 3] = ["fish 0 (attacker)", "fish 1 (blocker)", "fish 2 (defender)"];
        for pose in &start.fish {
            for (what, v) in [
                ("start x", pose.position.x),
                ("start y", pose.position.y),
                ("start heading", pose.heading),
            ] {
                if !v.is_finite() {
                    return Some(SimError::NonFinite { what, value: v });
                }
            }
        }
        if !(start.disk.x.is_finite() && start.disk.y.is_finite()) {
            return Some(SimError::NonFinite {
                what: "start disk",
                value: if start.disk.x.is_finite() {
                    start.disk.y
                } else {
                    start.disk.x
                },
            });
        }
        let half = self.arena.half;
        let r = self.config.disk.radius;
        let disk = start.disk;
        let posts = self.arena.posts;
        let rp = self.arena.post_radius;
        if disk.x.abs() + r + clearance > half.x
            || disk.y.abs() + r + clearance > half.y
            || posts.iter().any(|p| p.distance(disk) < r + rp + clearance)
        {
            return Some(SimError::OutsideTank { what: "the disk" });
        }
        let shapes: [[(Vec2, Vec2, f64); 4]; 3] = std::array::from_fn(|i| {
            let mut body = FishBody::at_rest(start.fish[i]);
            body.tail = self.tail.shape(0.0, &body.deflection_axes);
            let frame = FishCollider::at_rest(&body, &self.geometry);
            std::array::from_fn(|s| (frame.a[s], frame.b[s], frame.radius[s]))
        });
        for (i, segments) in shapes.iter().enumerate() {
            for &(a, b, radius) in segments {
                for p in [a, b] {
                    if p.x.abs() + radius + clearance > half.x
                        || p.y.abs() + radius + clearance > half.y
                    {
                        return Some(SimError::OutsideTank { what: NAMES[i] });
                    }
                }
                for post in posts {
                    let q = a.lerp(b, closest_on_segment(a, b, post));
                    if q.distance(post) < radius + rp + clearance {
                        return Some(SimError::OutsideTank { what: NAMES[i] });
                    }
                }
                let q = a.lerp(b, closest_on_segment(a, b, disk));
                if q.distance(disk) < radius + r + clearance {
                    return Some(SimError::Overlap {
                        a: NAMES[i],
                        b: "the disk",
                    });
                }
            }
        }
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            for &(a, b, ra) in &shapes[i] {
                for &(p, q, rb) in &shapes[j] {
                    let (s, t) = closest_between_segments(a, b, p, q);
                    if a.lerp(b, s).distance(p.lerp(q, t)) < ra + rb + clearance {
                        return Some(SimError::Overlap {
                            a: NAMES[i],
                            b: NAMES[j],
                        });
                    }
                }
            }
        }
        None
    }
}

/// Seed of random stream `stream` (0 start, 1 disturbance, 2 vision) of world seed `seed`
/// (SplitMix64 finaliser, so nearby seeds give unrelated streams).
pub(crate) fn stream_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform_in(rng: &mut Xoshiro256PlusPlus, min: Vec2, max: Vec2) -> Vec2 {
    Vec2::new(
        min.x + (max.x - min.x) * rng.random::<f64>(),
        min.y + (max.y - min.y) * rng.random::<f64>(),
    )
}
