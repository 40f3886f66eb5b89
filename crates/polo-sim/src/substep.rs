//! One physics sub-step, phase by phase: gait and forces, collision shapes, contacts, integration, wall
//! escape, goal. [`World`](crate::World) calls them in that order; each phase reads the results of the
//! ones before it only.

use crate::contact::{ContactKind, ContactSolver, DISK, STATIC, SolverBody};
use crate::disk::DiskBody;
use crate::event::EventFlags;
use crate::fish::{FishBody, TAIL_POINTS, Thrust};
use crate::math::Vec2;
use crate::model::{InverseMasses, Model};
use crate::narrowphase::{FishCollider, Scene, TailMotion, clear_beyond_slop, wall_escape};

/// Hard cap on any fish's yaw rate (rad/s); far above the ~2 rad/s of the sharpest turn, it only
/// bounds how far a tail tip can move in one sub-step.
pub(crate) const MAX_YAW_RATE: f64 = 10.0;

/// Tail of each fish at the end of the sub-step, worked out before the contacts (which use the tail's
/// own velocity) and stored by [`move_fish`]. The world keeps one and [`drive_fish`] overwrites it, so
/// a sub-step does not clear it first.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct TailNext {
    /// Tail-beat phase (cycles).
    phase: [f64; 3],
    /// Tail joints (m, body frame).
    joints: [[Vec2; TAIL_POINTS]; 3],
}

/// The contact scene of `model` with the fish's tails now and after the sub-step: what the narrow
/// phase needs to know of the world.
pub(crate) fn scene<'a>(
    model: &'a Model,
    fish: &'a [FishBody; 3],
    next: &'a TailNext,
) -> Scene<'a> {
    let tails = std::array::from_fn(|i| TailMotion {
        now: &fish[i].tail,
        next: &next.joints[i],
        inv_dt: model.inv_dt,
        tail_speed: model.config.contact.tail_contact_speed,
    });
    Scene {
        arena: &model.arena,
        contact: &model.config.contact,
        geometry: &model.geometry,
        disk_radius: model.config.disk.radius,
        dt: model.config.physics.dt,
        limits: &model.reject_limits,
        tails,
    }
}

/// What a fish's command asks of every sub-step of a control period: the model's per-level values,
/// looked up once when the command changes rather than at every sub-step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Drive {
    /// Thrust of the speed level.
    thrust: Thrust,
    /// Tail phase advance per sub-step (cycles).
    phase_step: f64,
    /// Tail deflection of the turn level (rad).
    deflection: f64,
}

/// The drive of each fish's command in force (levels already clamped to the table).
pub(crate) fn drives(model: &Model, fish: &[FishBody; 3]) -> [Drive; 3] {
    fish.each_ref().map(|f| {
        let speed = f.command.speed_level as usize;
        let curve = model.thrust[speed];
        Drive {
            thrust: Thrust {
                a: curve.a,
                b: curve.b,
            },
            phase_step: model.phase_steps[speed],
            deflection: model.deflections[f.command.turn_level as usize],
        }
    })
}

/// Gait and forces: each fish's tail deflection slews toward its command's, its thrust and the water's
/// forces change its velocities, and its tail's phase and shape at the end of the sub-step follow.
pub(crate) fn drive_fish(
    model: &Model,
    fish: &mut [FishBody; 3],
    drives: &[Drive; 3],
    next: &mut TailNext,
) {
    let max_deflection_step = model.max_deflection_step;
    for (i, (fish, drive)) in fish.iter_mut().zip(drives).enumerate() {
        let target = drive.deflection;
        let deflection = fish.deflection
            + (target - fish.deflection).clamp(-max_deflection_step, max_deflection_step);
        fish.set_deflection(deflection, &model.tail, &model.deflection_trig);
        fish.apply_hydrodynamics(&model.hydro, drive.thrust);
        // As `GaitTable::advance_phase`, with the per-level phase step precomputed.
        next.phase[i] = fishbody::wrap_phase(fish.phase + drive.phase_step);
        next.joints[i] = model.tail.shape(next.phase[i], &fish.deflection_axes);
    }
}

/// Collision shapes: the collider of each fish that may touch something (start-of-step geometry, with the
/// velocities the forces just produced); a fish clear of everything gets only its bounding circle.
pub(crate) fn fill_colliders(
    model: &Model,
    scene: &Scene<'_>,
    fish: &[FishBody; 3],
    disk_position: Vec2,
    colliders: &mut [FishCollider; 3],
) {
    let geometry = &model.geometry;
    let bounds = fish
        .each_ref()
        .map(|f| f.position + f.fwd * geometry.bound_offset);
    for (i, fish) in fish.iter().enumerate() {
        if !scene.fish_needs_collider(i, &bounds, disk_position) {
            let c = &mut colliders[i];
            c.bound = bounds[i];
            // Never read (the bounding circle rejects every pair first), but never stale either.
            c.lo = bounds[i] - Vec2::splat(geometry.bound_radius);
            c.hi = bounds[i] + Vec2::splat(geometry.bound_radius);
            continue;
        }
        colliders[i].fill(fish, geometry);
    }
}

/// Contacts: loads the bodies into the solver, finds the contacts of every pair (fish-disk, fish-fish,
/// fish-walls, disk-walls), solves them and records their events. Returns the position correction of
/// each body (m), zero without contacts.
pub(crate) fn solve_contacts(
    model: &Model,
    scene: &Scene<'_>,
    fish: &[FishBody; 3],
    disk: &DiskBody,
    colliders: &[FishCollider; 3],
    solver: &mut ContactSolver,
    flags: &mut EventFlags,
) -> [Vec2; 5] {
    let contact = &model.config.contact;
    load_solver_bodies(solver, fish, disk, &model.inverse_masses);
    solver.contacts.clear();
    for (i, collider) in colliders.iter().enumerate() {
        scene.fish_disk(solver, i, collider, disk.position);
    }
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        scene.fish_fish(solver, i, &colliders[i], j, &colliders[j]);
    }
    for (i, collider) in colliders.iter().enumerate() {
        scene.fish_walls(solver, i, collider);
    }
    scene.disk_walls(solver, disk.position);
    if solver.contacts.is_empty() {
        return [Vec2::ZERO; 5];
    }
    solver.solve(contact.iterations);
    record_events(solver, flags);
    solver.position_corrections(
        model.config.physics.dt,
        contact.position_correction,
        contact.slop,
    )
}

/// Integration of the fish: the solved velocities (capped) move and turn each fish, and its tail takes
/// the phase and shape of [`drive_fish`].
pub(crate) fn move_fish(
    model: &Model,
    fish: &mut [FishBody; 3],
    solver: &ContactSolver,
    shift: &[Vec2; 5],
    next: &TailNext,
) {
    let dt = model.config.physics.dt;
    let max_speed = model.config.physics.max_speed;
    for (i, fish) in fish.iter_mut().enumerate() {
        let body = &solver.bodies[i];
        fish.velocity = body.v.clamp_length_max(max_speed);
        fish.yaw_rate = body.w.clamp(-MAX_YAW_RATE, MAX_YAW_RATE);
        fish.position += fish.velocity * dt + shift[i];
        fish.turn_by(fish.yaw_rate * dt);
        fish.phase = next.phase[i];
        fish.tail = next.joints[i];
    }
}

/// Wall escape of the fish: a fish whose bounding circle reaches into a wall beyond the slop is moved
/// out by the overlap of its [`FishCollider::wall_circles`].
pub(crate) fn push_fish_out_of_walls(model: &Model, fish: &mut [FishBody; 3]) {
    let (arena, geometry) = (&model.arena, &model.geometry);
    let slop = model.config.contact.slop;
    for fish in fish {
        let bound = fish.position + fish.fwd * geometry.bound_offset;
        if !clear_beyond_slop(arena, bound, geometry.bound_radius, slop) {
            let circles = FishCollider::wall_circles(fish, geometry);
            fish.position += wall_escape(arena, &arena.fish_walls, &circles, slop);
        }
    }
}

/// Integration and wall escape of the disk.
pub(crate) fn move_disk(model: &Model, disk: &mut DiskBody, solver: &ContactSolver, shift: Vec2) {
    let (arena, slop) = (&model.arena, model.config.contact.slop);
    disk.velocity = solver.bodies[DISK]
        .v
        .clamp_length_max(model.config.physics.max_speed);
    disk.position += disk.velocity * model.config.physics.dt + shift;
    let r = model.config.disk.radius;
    if !clear_beyond_slop(arena, disk.position, r, slop) {
        disk.position += wall_escape(arena, &arena.disk_walls, &[(disk.position, r)], slop);
    }
}

/// The goal rule: the disk entirely inside the pocket, within twice the contact slop.
pub(crate) fn disk_in_pocket(model: &Model, disk: &DiskBody) -> bool {
    let tolerance = 2.0 * model.config.contact.slop;
    model
        .arena
        .circle_in_pocket(disk.position, model.config.disk.radius, tolerance)
}

/// Loads the fish and the disk into the solver (the static world is body `STATIC`).
fn load_solver_bodies(
    solver: &mut ContactSolver,
    fish: &[FishBody; 3],
    disk: &DiskBody,
    inverse: &InverseMasses,
) {
    for (body, fish) in solver.bodies.iter_mut().zip(fish) {
        *body = SolverBody {
            x: fish.position,
            v: fish.velocity,
            w: fish.yaw_rate,
            fwd: fish.fwd,
            inv_m11: inverse.fish_m11,
            inv_m22: inverse.fish_m22,
            inv_i: inverse.fish_i33,
        };
    }
    let inv_disk = inverse.disk;
    solver.bodies[DISK] = SolverBody {
        x: disk.position,
        v: disk.velocity,
        w: 0.0,
        fwd: Vec2::X,
        inv_m11: inv_disk,
        inv_m22: inv_disk,
        inv_i: 0.0,
    };
    solver.bodies[STATIC] = SolverBody {
        fwd: Vec2::X,
        ..SolverBody::default()
    };
}

/// Events of the solved contacts of one sub-step.
fn record_events(solver: &ContactSolver, flags: &mut EventFlags) {
    for contact in &solver.contacts {
        match contact.kind {
            ContactKind::FishDisk { fish, segment } if contact.touching() => {
                flags.disk_touch[fish] |= 1 << segment;
            }
            ContactKind::FishFish { a, b } if contact.touching() => {
                flags.fish_contact |= EventFlags::pair_bit(a, b);
            }
            ContactKind::DiskWall if contact.impact() => flags.hit_wall = true,
            ContactKind::DiskPost if contact.impact() => flags.hit_post = true,
            _ => {}
        }
    }
}
