//! The world: three fish and a disk in a tank, stepped one control period at a time.

use std::sync::Arc;

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::arena::Arena;
use crate::command::FishCommand;
use crate::config::WorldConfig;
use crate::contact::{ContactSolver, DISK};
use crate::disk::DiskBody;
use crate::disturbance::{observe, ou_reach, ou_stationary, ou_step};
use crate::error::SimError;
use crate::event::{Event, EventFlags};
use crate::fish::{FishBody, FishGeometry};
use crate::hydro::FishCoefficients;
use crate::math::Vec2;
use crate::model::{Model, stream_seed};
use crate::narrowphase::FishCollider;
use crate::state::{DiskState, FishState, Observation, Pose, Snapshot, StartState};
use crate::substep;
use crate::substep::{Drive, MAX_YAW_RATE, TailNext};

/// What one control step produced (Gym terms).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepOutcome {
    /// Events of the step, each at most once, in a fixed order.
    pub events: Vec<Event>,
    /// The trial ended by its rules: a goal.
    pub terminated: bool,
    /// The trial was cut at the step limit without a goal.
    pub truncated: bool,
    /// Control steps taken since the reset, including this one.
    pub step: u32,
}

/// Dynamic state of a world: what a snapshot, save and restore carry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct WorldState {
    step: u32,
    substeps_done: u64,
    fish: [FishBody; 3],
    disk: DiskBody,
    disturbance_rng: Xoshiro256PlusPlus,
    vision_rng: Xoshiro256PlusPlus,
    observed: Observation,
    terminated: bool,
    truncated: bool,
}

/// The water-polo world: a tank with a gate, a disk and three fish (0 attacker, 1 blocker,
/// 2 defender).
///
/// Gym-style use: [`World::reset`] (or [`World::reset_to`]), then [`World::step`] once per control
/// period with one [`FishCommand`] per fish until the outcome is `terminated` (goal) or `truncated`
/// (step limit). [`World::snapshot`] gives the true and observed state at any time.
///
/// `World` is `Clone` and serde-serialisable (configuration and dynamic state, random streams
/// included); the derived tables are rebuilt on load, so a restored world continues bit for bit.
///
/// ```
/// use polo_sim::{FishCommand, World, WorldConfig};
/// let mut world = World::new(WorldConfig::calm()).unwrap();
/// world.reset(7);
/// let outcome = world.step(&[FishCommand::straight(15); 3]);
/// assert_eq!(outcome.step, 1);
/// assert!(world.snapshot().fish[0].velocity.length() > 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct World {
    /// Everything derived from the configuration, shared between clones (a clone copies only the
    /// dynamic state).
    model: Arc<Model>,
    state: WorldState,
    solver: ContactSolver,
    colliders: [FishCollider; 3],
    /// The tails after the current sub-step (scratch, overwritten by every sub-step).
    tail_next: TailNext,
    /// The drive of each fish's command in force: derived from the state's commands whenever they
    /// change (step, reset, load).
    drives: [Drive; 3],
}

impl World {
    /// Builds a world from `config`, calibrates the fish model and resets it with seed 0.
    ///
    /// # Errors
    /// Any [`SimError`] of [`WorldConfig::validate`]; [`SimError::Fishbody`] for an invalid robot or
    /// gait table; [`SimError::UnsupportedLinkCount`]; [`SimError::TooFewLevels`] if the table has
    /// fewer levels than the 0..=15 / 0..=14 commands; [`SimError::Calibration`]; and the start-state
    /// errors of [`World::reset_to`] when the start regions admit no valid start.
    pub fn new(config: WorldConfig) -> Result<World, SimError> {
        let model = Model::build(config)?;
        let placeholder = WorldState {
            step: 0,
            substeps_done: 0,
            fish: [FishBody::at_rest(Pose::default()); 3],
            disk: DiskBody::at_rest(Vec2::ZERO),
            disturbance_rng: Xoshiro256PlusPlus::seed_from_u64(0),
            vision_rng: Xoshiro256PlusPlus::seed_from_u64(0),
            observed: Observation::default(),
            terminated: false,
            truncated: false,
        };
        let fallback = model.fallback_start;
        let mut world = World {
            model: Arc::new(model),
            state: placeholder,
            solver: ContactSolver::with_capacity(24),
            colliders: [FishCollider::default(); 3],
            tail_next: TailNext::default(),
            drives: [Drive::default(); 3],
        };
        world.reset_to(&fallback, 0)?;
        Ok(world)
    }

    /// Random start within `config.start`, every body at rest: fish 0 (attacker) and 1 (blocker) on
    /// the left, fish 2 (defender) near the gate, the disk between. `seed` also seeds the water
    /// disturbance and the vision noise. Should the regions be too crowded for a draw, the start
    /// validated by [`World::new`] is used.
    pub fn reset(&mut self, seed: u64) {
        let start = self
            .model
            .sample_start(seed)
            .unwrap_or(self.model.fallback_start);
        // Sampled starts are checked by `start_error`; the fallback was validated in `new`.
        let valid = self.reset_to(&start, seed);
        debug_assert!(valid.is_ok());
    }

    /// Starts from `start`, every body at rest, tails straight at phase 0; `seed` seeds the water
    /// disturbance and the vision noise.
    ///
    /// # Errors
    /// [`SimError::NonFinite`] for a non-finite pose; [`SimError::OutsideTank`] if a body is not
    /// entirely inside the tank; [`SimError::Overlap`] if two bodies overlap. The world is unchanged
    /// on error.
    pub fn reset_to(&mut self, start: &StartState, seed: u64) -> Result<(), SimError> {
        if let Some(error) = self.model.start_error(start, 0.0) {
            return Err(error);
        }
        let mut fish = start.fish.map(FishBody::at_rest);
        for f in &mut fish {
            f.refresh_cache(&self.model.tail);
            f.tail = self.model.tail.shape(0.0, &f.deflection_axes);
        }
        let mut disturbance_rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, 1));
        let vision_rng = Xoshiro256PlusPlus::seed_from_u64(stream_seed(seed, 2));
        let mut disk = DiskBody::at_rest(start.disk);
        let d = self.model.config.disturbance;
        if d.current_std > 0.0 {
            for f in &mut fish {
                f.current = Vec2::new(
                    ou_stationary(d.current_std, &mut disturbance_rng),
                    ou_stationary(d.current_std, &mut disturbance_rng),
                );
            }
            disk.current = Vec2::new(
                ou_stationary(d.current_std, &mut disturbance_rng),
                ou_stationary(d.current_std, &mut disturbance_rng),
            );
        }
        if d.yaw_current_std > 0.0 {
            for f in &mut fish {
                f.yaw_current = ou_stationary(d.yaw_current_std, &mut disturbance_rng);
            }
        }
        self.state = WorldState {
            step: 0,
            substeps_done: 0,
            fish,
            disk,
            disturbance_rng,
            vision_rng,
            observed: Observation::default(),
            terminated: false,
            truncated: false,
        };
        self.drives = substep::drives(&self.model, &self.state.fish);
        self.update_observation();
        Ok(())
    }

    /// Advances one control period with one command per fish (0 attacker, 1 blocker, 2 defender).
    /// Levels beyond the gait table are clamped to its last level. After the trial has ended the
    /// world stays frozen: the outcome repeats `terminated` / `truncated` with no events.
    pub fn step(&mut self, commands: &[FishCommand; 3]) -> StepOutcome {
        if self.state.terminated || self.state.truncated {
            return StepOutcome {
                events: Vec::new(),
                terminated: self.state.terminated,
                truncated: self.state.truncated,
                step: self.state.step,
            };
        }
        // A table of more than 256 levels has last levels beyond u8: `as` would wrap them (257
        // levels would clamp every command to level 0).
        let last = |levels: usize| u8::try_from(levels - 1).unwrap_or(u8::MAX);
        let max_speed = last(self.model.table.speed_levels());
        let max_turn = last(self.model.table.turn_levels());
        for (fish, command) in self.state.fish.iter_mut().zip(commands) {
            fish.command = FishCommand::new(
                command.speed_level.min(max_speed),
                command.turn_level.min(max_turn),
            );
        }
        for fish in &mut self.state.fish {
            // An exact forward axis at every control step, so saved and restored worlds agree bit for
            // bit.
            fish.refresh_heading();
        }
        self.drives = substep::drives(&self.model, &self.state.fish);
        self.update_currents();
        let mut flags = EventFlags::default();
        for _ in 0..self.model.substeps {
            self.advance(&mut flags);
            if flags.goal {
                self.state.terminated = true;
                break;
            }
        }
        self.state.step += 1;
        self.state.truncated =
            !self.state.terminated && self.state.step >= self.model.config.physics.max_steps;
        self.update_observation();
        StepOutcome {
            events: flags.to_events(),
            terminated: self.state.terminated,
            truncated: self.state.truncated,
            step: self.state.step,
        }
    }

    /// True and observed state now.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            step: self.state.step,
            time: self.time(),
            fish: self.fish_states(),
            disk: self.state.disk.state(),
            observed: self.state.observed,
        }
    }

    /// The configuration the world was built from.
    pub fn config(&self) -> &WorldConfig {
        &self.model.config
    }

    /// Centre of the gate mouth, on the right wall line (m).
    pub fn gate_mouth_center(&self) -> Vec2 {
        self.model.arena.gate_mouth_center()
    }

    /// The gait table of the robot.
    pub fn gait_table(&self) -> &fishbody::GaitTable {
        &self.model.table
    }

    /// The calibrated fish model.
    pub fn fish_coefficients(&self) -> &FishCoefficients {
        &self.model.coefficients
    }

    /// Fixed shape numbers of the fish.
    pub fn fish_geometry(&self) -> &FishGeometry {
        &self.model.geometry
    }

    /// The tank, gate and pocket geometry.
    pub fn arena(&self) -> &Arena {
        &self.model.arena
    }

    /// Control steps since the reset.
    pub fn step_count(&self) -> u32 {
        self.state.step
    }

    /// Simulated time since the reset (s).
    pub fn time(&self) -> f64 {
        self.state.substeps_done as f64 * self.model.config.physics.dt
    }

    /// Whether the trial has ended (goal or step limit).
    pub fn is_done(&self) -> bool {
        self.state.terminated || self.state.truncated
    }

    /// True fish states (0 attacker, 1 blocker, 2 defender).
    pub fn fish_states(&self) -> [FishState; 3] {
        self.state.fish.map(|f| f.state(&self.model.geometry))
    }

    /// True disk state.
    pub fn disk_state(&self) -> DiskState {
        self.state.disk.state()
    }

    /// Tail-beat phase of each fish (cycles, [0, 1)).
    pub fn tail_phases(&self) -> [f64; 3] {
        self.state.fish.map(|f| f.phase)
    }

    /// Total kinetic energy of the fish and the disk with their added masses (J).
    pub fn kinetic_energy(&self) -> f64 {
        let fish: f64 = self
            .state
            .fish
            .iter()
            .map(|f| f.kinetic_energy(&self.model.coefficients))
            .sum();
        fish + self.state.disk.kinetic_energy(&self.model.config.disk)
    }

    /// Number of contact points (including speculative ones) the last sub-step solved.
    pub fn contact_count(&self) -> usize {
        self.solver.contacts.len()
    }

    /// Collision segments of fish `i` (`(front, back, radius)` in m; head first, then the links).
    /// An index beyond 2 is clamped to the defender (2); [`World::checked_fish_segments`] rejects it.
    pub fn fish_segments(&self, i: usize) -> [(Vec2, Vec2, f64); 4] {
        let frame = FishCollider::at_rest(&self.state.fish[i.min(2)], &self.model.geometry);
        std::array::from_fn(|s| (frame.a[s], frame.b[s], frame.radius[s]))
    }

    /// [`World::fish_segments`] with the fish index checked.
    ///
    /// # Errors
    /// [`SimError::OutOfRange`] if `i > 2` (0 attacker, 1 blocker, 2 defender).
    pub fn checked_fish_segments(&self, i: usize) -> Result<[(Vec2, Vec2, f64); 4], SimError> {
        if i < self.state.fish.len() {
            Ok(self.fish_segments(i))
        } else {
            Err(SimError::OutOfRange {
                what: "fish index",
                value: i as f64,
                min: 0.0,
                max: (self.state.fish.len() - 1) as f64,
            })
        }
    }

    /// Advances a single physics sub-step (`config.physics.dt`) with the commands of the last
    /// [`World::step`], for fine-grained replays and benchmarks. It does not count as a control step
    /// and reports no events; it returns `true` if the disk is then entirely inside the pocket (the
    /// trial is then terminated). Does nothing once the trial has ended.
    pub fn substep(&mut self) -> bool {
        if self.is_done() {
            return self.state.terminated;
        }
        let mut flags = EventFlags::default();
        self.advance(&mut flags);
        if flags.goal {
            self.state.terminated = true;
        }
        flags.goal
    }

    /// One physics sub-step of `config.physics.dt`, accumulating events into `flags`: the phases of
    /// [`crate::substep`] in order.
    fn advance(&mut self, flags: &mut EventFlags) {
        let World {
            model,
            state,
            solver,
            colliders,
            tail_next: next,
            drives,
        } = self;
        let model: &Model = model;
        substep::drive_fish(model, &mut state.fish, drives, next);
        state
            .disk
            .apply_drag(&model.config.disk, model.config.physics.dt);
        let scene = substep::scene(model, &state.fish, next);
        substep::fill_colliders(model, &scene, &state.fish, state.disk.position, colliders);
        let shift = substep::solve_contacts(
            model,
            &scene,
            &state.fish,
            &state.disk,
            colliders,
            solver,
            flags,
        );
        substep::move_fish(model, &mut state.fish, solver, &shift, next);
        substep::push_fish_out_of_walls(model, &mut state.fish);
        substep::move_disk(model, &mut state.disk, solver, shift[DISK]);
        state.substeps_done += 1;
        if substep::disk_in_pocket(model, &state.disk) {
            flags.goal = true;
        }
    }

    /// Samples the water currents for the coming control period (an Ornstein-Uhlenbeck step).
    fn update_currents(&mut self) {
        let d = self.model.config.disturbance;
        let rng = &mut self.state.disturbance_rng;
        if d.current_std > 0.0 {
            let (decay, kick) = self.model.current_ou;
            for f in &mut self.state.fish {
                f.current = Vec2::new(
                    ou_step(f.current.x, decay, kick, rng),
                    ou_step(f.current.y, decay, kick, rng),
                );
            }
            let disk = &mut self.state.disk;
            disk.current = Vec2::new(
                ou_step(disk.current.x, decay, kick, rng),
                ou_step(disk.current.y, decay, kick, rng),
            );
        }
        if d.yaw_current_std > 0.0 {
            let (decay, kick) = self.model.yaw_current_ou;
            for f in &mut self.state.fish {
                f.yaw_current = ou_step(f.yaw_current, decay, kick, rng);
            }
        }
    }

    fn update_observation(&mut self) {
        let poses = self.state.fish.map(|f| Pose {
            position: f.position,
            heading: f.heading,
        });
        self.state.observed = observe(
            &self.model.config.disturbance,
            poses,
            self.state.disk.position,
            &mut self.state.vision_rng,
        );
    }

    /// Rebuilds a world from its configuration and saved dynamic state.
    fn from_parts(config: WorldConfig, state: WorldState) -> Result<World, SimError> {
        let mut world = World::new(config)?;
        check_state(&state, &world.model)?;
        if !state
            .fish
            .iter()
            .all(|f| f.cache_consistent(&world.model.tail))
        {
            return Err(SimError::CorruptState {
                reason: "cached fish axes disagree with the headings",
            });
        }
        world.state = state;
        // The checks above allow rounding in the saved caches. The deflection's are recomputed
        // exactly (a faithful save is unchanged: they are pure functions of the saved angle); the
        // forward axis is refreshed only at control steps, so the saved one is kept and a save made
        // between sub-steps continues exactly.
        for fish in &mut world.state.fish {
            fish.refresh_deflection(&world.model.tail);
        }
        world.drives = substep::drives(&world.model, &world.state.fish);
        Ok(world)
    }
}

/// Rejects a deserialised state with non-finite values, levels beyond the table, or speeds and
/// currents the simulation cannot produce (huge finite ones would turn the next sub-step into NaN).
fn check_state(state: &WorldState, model: &Model) -> Result<(), SimError> {
    let (speed_levels, turn_levels) = (model.table.speed_levels(), model.table.turn_levels());
    let finite_vec = |v: Vec2| v.x.is_finite() && v.y.is_finite();
    for f in &state.fish {
        let ok = finite_vec(f.position)
            && finite_vec(f.velocity)
            && finite_vec(f.current)
            && f.heading.is_finite()
            && f.yaw_rate.is_finite()
            && f.yaw_current.is_finite()
            && f.phase.is_finite()
            && f.deflection.is_finite()
            && f.tail.iter().all(|&p| finite_vec(p));
        if !ok {
            return Err(SimError::CorruptState {
                reason: "non-finite fish state",
            });
        }
        if f.command.speed_level as usize >= speed_levels
            || f.command.turn_level as usize >= turn_levels
        {
            return Err(SimError::CorruptState {
                reason: "gait command beyond the table",
            });
        }
    }
    let d = &state.disk;
    if !(finite_vec(d.position) && finite_vec(d.velocity) && finite_vec(d.current)) {
        return Err(SimError::CorruptState {
            reason: "non-finite disk state",
        });
    }
    let o = &state.observed;
    if !(finite_vec(o.disk)
        && o.fish
            .iter()
            .all(|p| finite_vec(p.position) && p.heading.is_finite()))
    {
        return Err(SimError::CorruptState {
            reason: "non-finite observation",
        });
    }
    // Velocities are capped at every sub-step; the tolerance covers the rounding of the cap.
    let speed_limit = model.config.physics.max_speed * (1.0 + 1e-9);
    let d = &model.config.disturbance;
    let current_limit = ou_reach(d.current_std, model.current_ou);
    let yaw_current_limit = ou_reach(d.yaw_current_std, model.yaw_current_ou);
    let within = |v: Vec2, limit: f64| v.x.abs() <= limit && v.y.abs() <= limit;
    for f in &state.fish {
        let reachable = f.velocity.length() <= speed_limit
            && f.yaw_rate.abs() <= MAX_YAW_RATE
            && within(f.current, current_limit)
            && f.yaw_current.abs() <= yaw_current_limit;
        if !reachable {
            return Err(SimError::CorruptState {
                reason: "fish speed, yaw rate or water current beyond what the simulation reaches",
            });
        }
    }
    let disk = &state.disk;
    if !(disk.velocity.length() <= speed_limit && within(disk.current, current_limit)) {
        return Err(SimError::CorruptState {
            reason: "disk speed or water current beyond what the simulation reaches",
        });
    }
    Ok(())
}

#[derive(Serialize)]
struct WorldRef<'a> {
    config: &'a WorldConfig,
    state: &'a WorldState,
}

#[derive(Deserialize)]
struct WorldData {
    config: WorldConfig,
    state: WorldState,
}

impl Serialize for World {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        WorldRef {
            config: &self.model.config,
            state: &self.state,
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for World {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let data = WorldData::deserialize(deserializer)?;
        World::from_parts(data.config, data.state).map_err(serde::de::Error::custom)
    }
}
