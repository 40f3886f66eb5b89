//! Sequential-impulse contact solver with restitution, Coulomb friction and speculative contacts.

use crate::math::{Vec2, cross};

/// Index of the static world (walls, posts) among the solver bodies.
pub(crate) const STATIC: usize = 4;
/// Index of the disk among the solver bodies (fish are 0..3).
pub(crate) const DISK: usize = 3;

/// Approach speeds below this (m/s) do not bounce, so resting contacts stay at rest.
const BOUNCE_THRESHOLD: f64 = 0.005;
/// Impulse changes below this (N s) end the iterations early: 1e-5 N s changes the 0.3 kg disk's
/// speed by 33 micrometres per second, a third of a micrometre per sub-step.
const CONVERGED_IMPULSE: f64 = 1e-5;
/// Contacts nearer than this (m) are kept even when not closing, so stacked pushes (fish on disk
/// on wall) are solved together.
const KEEP_GAP: f64 = 0.005;
/// A contact whose gap is below this (m) counts as touching for the events.
pub(crate) const TOUCH_GAP: f64 = 1e-3;

/// What a contact is between, for the events.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ContactKind {
    FishDisk { fish: usize, segment: usize },
    FishFish { a: usize, b: usize },
    FishWall,
    DiskWall,
    DiskPost,
}

/// A body as the solver sees it: velocities and an anisotropic inverse mass (surge / sway added
/// masses differ) aligned with `fwd`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SolverBody {
    pub x: Vec2,
    pub v: Vec2,
    pub w: f64,
    pub fwd: Vec2,
    pub inv_m11: f64,
    pub inv_m22: f64,
    pub inv_i: f64,
}

impl SolverBody {
    /// `n . M^-1 n` for a unit direction `n`.
    #[inline]
    fn inv_mass_along(&self, n: Vec2) -> f64 {
        let a = n.dot(self.fwd);
        let b = n.perp_dot(self.fwd);
        a * a * self.inv_m11 + b * b * self.inv_m22
    }

    /// `M^-1 d`: the velocity change of a unit impulse along `d`.
    #[inline]
    fn inv_mass_times(&self, d: Vec2) -> Vec2 {
        let left = self.fwd.perp();
        self.fwd * (d.dot(self.fwd) * self.inv_m11) + left * (d.dot(left) * self.inv_m22)
    }

    #[inline]
    fn velocity(&self) -> Velocity {
        Velocity {
            v: self.v,
            w: self.w,
        }
    }
}

/// The effect of an impulse along one direction: how it changes the relative velocity and how
/// each body responds (precomputed once per contact, so an iteration is a few multiply-adds).
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    dir: Vec2,
    /// `r_a x dir` and `r_b x dir`: the angular parts of the relative velocity along `dir`.
    arm_a: f64,
    arm_b: f64,
    /// Velocity and yaw-rate change of each body per unit impulse along `dir`.
    dv_a: Vec2,
    dw_a: f64,
    dv_b: Vec2,
    dw_b: f64,
    /// Tail's own motion along `dir` (m/s).
    kinematic: f64,
    /// `1 / (dir . (dv_b - dv_a) + ...)`: the effective mass along `dir` (kg).
    mass: f64,
}

impl Row {
    fn new(
        ba: &SolverBody,
        bb: &SolverBody,
        ra: Vec2,
        rb: Vec2,
        dir: Vec2,
        kinematic: Vec2,
    ) -> Self {
        let arm_a = cross(ra, dir);
        let arm_b = cross(rb, dir);
        let dv_a = ba.inv_mass_times(dir);
        let dv_b = bb.inv_mass_times(dir);
        let dw_a = arm_a * ba.inv_i;
        let dw_b = arm_b * bb.inv_i;
        let k = dir.dot(dv_a) + dir.dot(dv_b) + arm_a * dw_a + arm_b * dw_b;
        Row {
            dir,
            arm_a,
            arm_b,
            dv_a,
            dw_a,
            dv_b,
            dw_b,
            kinematic: kinematic.dot(dir),
            mass: if k > 0.0 { 1.0 / k } else { 0.0 },
        }
    }

    /// Relative velocity (b minus a) along the row.
    #[inline]
    fn speed(&self, va: &Velocity, vb: &Velocity) -> f64 {
        self.dir.dot(vb.v - va.v) + vb.w * self.arm_b - va.w * self.arm_a + self.kinematic
    }

    /// Applies `impulse` (N s) along the row: `-` to `a`, `+` to `b`.
    #[inline]
    fn apply(&self, va: &mut Velocity, vb: &mut Velocity, impulse: f64) {
        va.v -= self.dv_a * impulse;
        va.w -= self.dw_a * impulse;
        vb.v += self.dv_b * impulse;
        vb.w += self.dw_b * impulse;
    }
}

/// Linear and yaw velocity of a body during the solve.
#[derive(Debug, Clone, Copy, Default)]
struct Velocity {
    v: Vec2,
    w: f64,
}

/// One contact point between bodies `a` and `b`, normal `n` from `a` to `b`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Contact {
    pub a: usize,
    pub b: usize,
    pub n: Vec2,
    normal: Row,
    /// The friction row, built before the first pass that can use it (see [`ContactSolver::solve`]):
    /// most contacts (speculative, or opening) never carry a normal impulse, which bounds friction.
    tangent: Row,
    tangent_built: bool,
    /// Contact point (m, world) and kinematic relative velocity (m/s), kept for the tangent row.
    point: Vec2,
    kinematic: Vec2,
    /// Gap (m) between the surfaces, negative when they overlap.
    pub gap: f64,
    target: f64,
    friction: f64,
    lambda_n: f64,
    lambda_t: f64,
    /// Normal relative velocity (m/s) before the solve, negative when approaching.
    pub approach: f64,
    /// Normal relative velocity (m/s) after the solve.
    pub separation: f64,
    pub kind: ContactKind,
}

impl Contact {
    /// Builds the friction row from the bodies (positions, axes and inverse masses do not change
    /// during the solve, so the row is what `add` would have built).
    fn build_tangent(&mut self, bodies: &[SolverBody; 5]) {
        let (ba, bb) = (&bodies[self.a], &bodies[self.b]);
        self.tangent = Row::new(
            ba,
            bb,
            self.point - ba.x,
            self.point - bb.x,
            self.n.perp(),
            self.kinematic,
        );
        self.tangent_built = true;
    }

    /// Whether the contact held the bodies apart or they touch.
    pub fn touching(&self) -> bool {
        self.gap <= TOUCH_GAP || self.lambda_n > 0.0
    }

    /// Whether this was an impact (approaching and pushed apart).
    pub fn impact(&self) -> bool {
        self.lambda_n > 0.0 && self.approach < -BOUNCE_THRESHOLD
    }
}

/// Material of a contact.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Material {
    pub restitution: f64,
    pub friction: f64,
}

/// The contacts of one sub-step and their solver. The buffer is reused, so a sub-step does not
/// allocate once it has grown to the largest contact count seen.
#[derive(Debug, Default)]
pub(crate) struct ContactSolver {
    pub bodies: [SolverBody; 5],
    pub contacts: Vec<Contact>,
}

impl Clone for ContactSolver {
    /// A clone gets its own buffer of the same capacity (a derived clone would shrink it to the
    /// contact count and the clone's next sub-steps would allocate).
    fn clone(&self) -> Self {
        let mut contacts = Vec::with_capacity(self.contacts.capacity());
        contacts.extend_from_slice(&self.contacts);
        Self {
            bodies: self.bodies,
            contacts,
        }
    }
}

impl ContactSolver {
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            bodies: [SolverBody::default(); 5],
            contacts: Vec::with_capacity(capacity),
        }
    }

    /// Adds a contact at world point `p` with surface gap `gap` (m), unit normal `n` from `a` to `b`,
    /// and kinematic relative velocity `kinematic` (m/s, b minus a).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn add(
        &mut self,
        a: usize,
        b: usize,
        n: Vec2,
        p: Vec2,
        gap: f64,
        kinematic: Vec2,
        material: Material,
        kind: ContactKind,
        dt: f64,
    ) {
        let ba = &self.bodies[a];
        let bb = &self.bodies[b];
        let ra = p - ba.x;
        let rb = p - bb.x;
        // The normal speed as `Row::speed` computes it, before the rows are built: most candidates
        // of the speculative margin are rejected just below, and need no effective masses.
        let vn = n.dot(bb.v - ba.v) + bb.w * cross(rb, n) - ba.w * cross(ra, n) + kinematic.dot(n);
        // Speculative contact: only an approach that closes the gap within this sub-step is an
        // impact (it bounces now, up to one sub-step of travel early); a slower approach may close
        // the gap but not cross it, so nothing tunnels.
        let impact = gap + vn * dt < 0.0;
        if !impact && gap > KEEP_GAP {
            // Opening or slow enough not to reach: only another impulse of this sub-step could close
            // it, by less than a sub-step's travel, and the next sub-step catches that.
            return;
        }
        let normal = Row::new(ba, bb, ra, rb, n, kinematic);
        if normal.mass <= 0.0 {
            return;
        }
        let target = if impact && vn < -BOUNCE_THRESHOLD {
            -material.restitution * vn
        } else {
            -gap.max(0.0) / dt
        };
        self.contacts.push(Contact {
            a,
            b,
            n,
            normal,
            tangent: Row::default(),
            tangent_built: false,
            point: p,
            kinematic,
            gap,
            target,
            friction: material.friction,
            lambda_n: 0.0,
            lambda_t: 0.0,
            approach: vn,
            separation: vn,
            kind,
        });
    }

    /// Runs up to `iterations` passes of sequential impulses with accumulated clamping, stopping
    /// early once no impulse changes noticeably, and writes the velocities back to `bodies`.
    pub fn solve(&mut self, iterations: u32) {
        let ContactSolver { bodies, contacts } = self;
        let mut vel = [Velocity::default(); VELOCITY_SLOTS];
        for (slot, body) in vel.iter_mut().zip(bodies.iter()) {
            *slot = body.velocity();
        }
        for pass in 0..iterations {
            // Friction acts only on a contact that already carries a normal impulse: none in the
            // first pass, and in later ones only those pushed in an earlier pass (a contact's normal
            // impulse changes only at its own update, after its friction).
            if pass > 0 {
                for c in contacts.iter_mut() {
                    if c.lambda_n > 0.0 && !c.tangent_built {
                        c.build_tangent(bodies);
                    }
                }
            }
            let mut largest = 0.0_f64;
            for c in contacts.iter_mut() {
                largest = largest.max(solve_contact(&mut vel, c));
            }
            if largest < CONVERGED_IMPULSE {
                break;
            }
        }
        for c in contacts.iter_mut() {
            c.separation = c.normal.speed(&vel[slot(c.a)], &vel[slot(c.b)]);
        }
        for (body, v) in bodies.iter_mut().zip(&vel).take(STATIC) {
            body.v = v.v;
            body.w = v.w;
        }
    }

    /// Position corrections (m) per body: each contact still overlapping after the sub-step's motion
    /// (estimated from its gap and separation speed) is pushed apart by `share` of the overlap beyond
    /// `slop`, split by the bodies' inverse masses along the normal.
    pub fn position_corrections(&self, dt: f64, share: f64, slop: f64) -> [Vec2; 5] {
        let mut shift = [Vec2::ZERO; 5];
        for c in &self.contacts {
            let gap_after = c.gap + c.separation * dt;
            let overlap = -gap_after - slop;
            if overlap <= 0.0 {
                continue;
            }
            let wa = self.bodies[c.a].inv_mass_along(c.n);
            let wb = self.bodies[c.b].inv_mass_along(c.n);
            let total = wa + wb;
            if total <= 0.0 {
                continue;
            }
            let correction = share * overlap / total;
            // Several contacts along one normal (tail joints on a wall) must not add up: each only
            // tops up what the shift along its direction still lacks.
            top_up(&mut shift[c.a], -c.n, correction * wa);
            top_up(&mut shift[c.b], c.n, correction * wb);
        }
        shift
    }
}

/// Velocity slots of the solve: the five bodies, padded to a power of two so [`slot`] indexes
/// without bounds checks in the innermost loop.
const VELOCITY_SLOTS: usize = 8;

/// Slot of body `index` (always below 5: the mask only proves it to the compiler).
#[inline]
fn slot(index: usize) -> usize {
    index & (VELOCITY_SLOTS - 1)
}

/// Grows `shift` so its component along the unit `dir` is at least `amount` (m).
#[inline]
fn top_up(shift: &mut Vec2, dir: Vec2, amount: f64) {
    let have = shift.dot(dir);
    if have < amount {
        *shift += dir * (amount - have);
    }
}

/// One sequential-impulse update of contact `c`: friction (bounded by the normal impulse so far),
/// then the normal impulse toward the target separation speed. Returns the largest impulse change
/// (N s).
#[inline]
fn solve_contact(vel: &mut [Velocity; VELOCITY_SLOTS], c: &mut Contact) -> f64 {
    let (ia, ib) = (slot(c.a), slot(c.b));
    let (mut va, mut vb) = (vel[ia], vel[ib]);
    let limit = c.friction * c.lambda_n;
    let mut dt_impulse = 0.0;
    // With no normal impulse yet and none stored, friction can do nothing: skip its arithmetic.
    if limit > 0.0 || c.lambda_t != 0.0 {
        debug_assert!(c.tangent_built);
        let vt = c.tangent.speed(&va, &vb);
        let new_t = (c.lambda_t - vt * c.tangent.mass).clamp(-limit, limit);
        dt_impulse = new_t - c.lambda_t;
        c.lambda_t = new_t;
        c.tangent.apply(&mut va, &mut vb, dt_impulse);
    }
    let vn = c.normal.speed(&va, &vb);
    let new_n = (c.lambda_n + (c.target - vn) * c.normal.mass).max(0.0);
    let dn = new_n - c.lambda_n;
    c.lambda_n = new_n;
    c.normal.apply(&mut va, &mut vb, dn);
    // The static world keeps zero velocity: its response rows are zero.
    vel[ia] = va;
    vel[ib] = vb;
    dn.abs().max(dt_impulse.abs())
}
