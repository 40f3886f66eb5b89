//! Contact detection: fish capsules, disk circle, walls and posts, with bounding-circle rejection.

use crate::arena::Arena;
use crate::config::ContactConfig;
use crate::contact::{ContactKind, ContactSolver, DISK, Material, STATIC};
use crate::fish::{FishBody, FishGeometry, TAIL_POINTS};
use crate::math::{Vec2, closest_between_segments, closest_on_segment};

/// Padding (m) of the squared-distance rejections in front of exact gap tests, far above the
/// rounding of either, so a rejection never drops a pair the exact test would keep.
const REJECT_PAD: f64 = 1e-9;

/// World-frame collision shapes of one fish for one sub-step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct FishCollider {
    /// Centre of the bounding circle (m).
    pub bound: Vec2,
    /// Segment starts (m): head front, then each link's front joint.
    pub a: [Vec2; 4],
    /// Segment ends (m).
    pub b: [Vec2; 4],
    pub radius: [f64; 4],
    /// Segment midpoints (m), centres of the rejection circles (radii in
    /// [`FishGeometry::segment_reach`]).
    pub mid: [Vec2; 4],
    /// Lower corner (m, world) of an axis-aligned box holding every capsule of the fish: far tighter
    /// than the bounding circle, which must hold the fish whatever its tail does.
    pub lo: Vec2,
    /// Upper corner (m, world) of that box.
    pub hi: Vec2,
    /// Unit vectors forward and to the left of the fish.
    fwd: Vec2,
    left: Vec2,
}

impl FishCollider {
    /// Fills the collider from `fish` and the shape numbers `g`, in place (the collider is large; no
    /// copies on the hot path).
    pub fn fill(&mut self, fish: &FishBody, g: &FishGeometry) {
        let (fwd, left) = fish.axes();
        let x = fish.position;
        let (front, back) = head_ends(fish, g);
        self.bound = x + fwd * g.bound_offset;
        self.a[0] = front;
        self.b[0] = back;
        self.radius[0] = g.head_radius;
        // Each joint ends one link and starts the next: transform it once.
        let joints = fish.tail.map(|p| to_world(x, fwd, left, p));
        for k in 1..4 {
            self.a[k] = joints[k - 1];
            self.b[k] = joints[k];
            self.radius[k] = g.link_radii[k - 1];
        }
        for k in 0..4 {
            self.mid[k] = (self.a[k] + self.b[k]) * 0.5;
        }
        let (mut lo, mut hi) = (front, front);
        for p in [back, joints[0], joints[1], joints[2], joints[3]] {
            // Plain comparisons (the points are finite): `f64::min` would also order NaNs.
            lo.x = if p.x < lo.x { p.x } else { lo.x };
            lo.y = if p.y < lo.y { p.y } else { lo.y };
            hi.x = if p.x > hi.x { p.x } else { hi.x };
            hi.y = if p.y > hi.y { p.y } else { hi.y };
        }
        self.lo = lo - Vec2::splat(g.widest_radius);
        self.hi = hi + Vec2::splat(g.widest_radius);
        self.fwd = fwd;
        self.left = left;
    }

    /// The collider of `fish` with a still tail.
    pub fn at_rest(fish: &FishBody, g: &FishGeometry) -> Self {
        let mut frame = Self::default();
        frame.fill(fish, g);
        frame
    }

    /// The five circles `(centre, radius)` (m) that keep `fish` out of the walls after a sub-step: both
    /// ends of the head, then the back joint of each link. The very points of [`FishCollider::fill`]
    /// (its `a[0]`, `b[0]`, `b[1..4]`), without the rest of the collider.
    pub fn wall_circles(fish: &FishBody, g: &FishGeometry) -> [(Vec2, f64); 5] {
        let (fwd, left) = fish.axes();
        let x = fish.position;
        let (front, back) = head_ends(fish, g);
        let joint = |k: usize| to_world(x, fwd, left, fish.tail[k]);
        [
            (front, g.head_radius),
            (back, g.head_radius),
            (joint(1), g.link_radii[0]),
            (joint(2), g.link_radii[1]),
            (joint(3), g.link_radii[2]),
        ]
    }

    /// Own velocity (m/s, world) of tail joint `k` over the sub-step with the motion `m` of this
    /// fish's tail. Loaded servos are slower than free ones, so it is capped at the tail speed.
    #[inline]
    fn joint_rate(&self, m: &TailMotion<'_>, k: usize) -> Vec2 {
        let rate = ((m.next[k] - m.now[k]) * m.inv_dt).clamp_length_max(m.tail_speed);
        self.fwd * rate.x + self.left * rate.y
    }

    /// Own velocity (m/s, world) of segment `s` at the fraction `t` from its start to its end (the
    /// head is rigid), with the motion `m` of this fish's tail.
    #[inline]
    fn segment_rate(&self, m: &TailMotion<'_>, s: usize, t: f64) -> Vec2 {
        if s == 0 {
            // Zero, written as a lerp like the links': the plain constant makes the compiler emit
            // about 2% more instructions per sub-step (callgrind).
            return Vec2::ZERO.lerp(Vec2::ZERO, t);
        }
        self.joint_rate(m, s - 1).lerp(self.joint_rate(m, s), t)
    }
}

/// The tail of one fish over the sub-step: its joints now and after it (m, body frame), read in place
/// (the joints' own velocity is worked out only for the few segments that make a contact).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TailMotion<'a> {
    pub now: &'a [Vec2; TAIL_POINTS],
    pub next: &'a [Vec2; TAIL_POINTS],
    /// `1 / dt` (1/s).
    pub inv_dt: f64,
    /// Cap on a joint's own speed in contacts (m/s).
    pub tail_speed: f64,
}

/// Whether the boxes `(lo_a, hi_a)` and `(lo_b, hi_b)` (m) are more than `gap` (m) apart along x or y.
#[inline]
fn boxes_apart(lo_a: Vec2, hi_a: Vec2, lo_b: Vec2, hi_b: Vec2, gap: f64) -> bool {
    lo_b.x - hi_a.x > gap || lo_a.x - hi_b.x > gap || lo_b.y - hi_a.y > gap || lo_a.y - hi_b.y > gap
}

/// Whether the point `c` is more than `gap` (m) from the box `(lo, hi)` along x or y.
#[inline]
fn point_apart(lo: Vec2, hi: Vec2, c: Vec2, gap: f64) -> bool {
    boxes_apart(lo, hi, c, c, gap)
}

/// Body-frame point `p` (m) of a fish at `x` with axes `fwd`, `left` in the world (m).
#[inline]
fn to_world(x: Vec2, fwd: Vec2, left: Vec2, p: Vec2) -> Vec2 {
    x + fwd * p.x + left * p.y
}

/// Front and back ends (m, world) of the head capsule's core segment.
#[inline]
fn head_ends(fish: &FishBody, g: &FishGeometry) -> (Vec2, Vec2) {
    let reach = g.head_half - g.head_radius;
    (
        fish.position + fish.fwd * reach,
        fish.position - fish.fwd * reach,
    )
}

/// Squared distances beyond which the bounding-circle rejections drop a pair, derived once from
/// the shape numbers (each is the square of the sum the test would otherwise form per call, summed
/// in the same order, so a rejection is bit for bit the same).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RejectLimits {
    /// Fish bounding circle to disk centre.
    fish_disk: f64,
    /// Fish bounding circle to fish bounding circle.
    fish_fish: f64,
    /// Fish bounding circle to post centre.
    fish_post: f64,
    /// Distance (not squared) of the fish bounding circle's centre from a wall line.
    fish_wall: f64,
    /// Segment circle `s` to disk centre.
    segment_disk: [f64; 4],
    /// Distance (not squared) of segment circle `s` from the other fish's box (padded).
    segment_box: [f64; 4],
    /// Segment circles `s` and `t` of two fish.
    segment_pair: [[f64; 4]; 4],
    /// Segment circle `s` to post centre.
    segment_post: [f64; 4],
}

impl RejectLimits {
    pub fn new(
        g: &FishGeometry,
        contact: &ContactConfig,
        disk_radius: f64,
        post_radius: f64,
    ) -> Self {
        let margin = contact.speculative_margin;
        let sq = |x: f64| x * x;
        let reach = g.segment_reach;
        Self {
            fish_disk: sq(g.bound_radius + disk_radius + margin),
            fish_fish: sq(2.0 * g.bound_radius + margin),
            fish_post: sq(g.bound_radius + post_radius + margin),
            fish_wall: g.bound_radius + margin + REJECT_PAD,
            segment_disk: reach.map(|r| sq(r + disk_radius + margin)),
            segment_box: reach.map(|r| r + margin + REJECT_PAD),
            segment_pair: reach.map(|rs| reach.map(|rt| sq(rs + rt + margin))),
            segment_post: reach.map(|r| sq(r + post_radius + margin)),
        }
    }
}

/// Everything the detection needs besides the bodies.
pub(crate) struct Scene<'a> {
    pub arena: &'a Arena,
    pub contact: &'a ContactConfig,
    pub geometry: &'a FishGeometry,
    pub disk_radius: f64,
    pub dt: f64,
    pub limits: &'a RejectLimits,
    /// The tail motion of each fish.
    pub tails: [TailMotion<'a>; 3],
}

impl Scene<'_> {
    fn margin(&self) -> f64 {
        self.contact.speculative_margin
    }

    /// Whether a fish with bounding-circle centre `bound` is beyond any contact with the disk at `c`.
    #[inline]
    fn fish_far_from_disk(&self, bound: Vec2, c: Vec2) -> bool {
        bound.distance_squared(c) > self.limits.fish_disk
    }

    /// Whether two fish with bounding-circle centres `a` and `b` are beyond any contact.
    #[inline]
    fn fish_far_from_fish(&self, a: Vec2, b: Vec2) -> bool {
        a.distance_squared(b) > self.limits.fish_fish
    }

    /// Whether a fish with bounding-circle centre `bound` is beyond any wall or post contact.
    #[inline]
    fn fish_far_from_walls(&self, bound: Vec2) -> bool {
        self.arena
            .circle_clear_of_walls(bound, self.geometry.bound_radius + self.margin())
    }

    /// Whether fish `i` (bounding-circle centres `bounds`) may touch anything this sub-step: the
    /// very rejections of [`Scene::fish_disk`], [`Scene::fish_fish`] and [`Scene::fish_walls`],
    /// so a fish for which this is false needs only its collider's `bound`.
    pub fn fish_needs_collider(&self, i: usize, bounds: &[Vec2; 3], disk: Vec2) -> bool {
        let far = self.fish_far_from_disk(bounds[i], disk)
            && self.fish_far_from_walls(bounds[i])
            && (0..3).all(|j| j == i || self.fish_far_from_fish(bounds[i], bounds[j]));
        !far
    }

    /// Fish `i` against the disk at `c`.
    ///
    /// The rejections are inlined into the caller and the narrow phase is not: most calls end at the
    /// rejections, and would otherwise pay the narrow phase's whole call frame.
    #[inline(always)]
    pub fn fish_disk(&self, solver: &mut ContactSolver, i: usize, f: &FishCollider, c: Vec2) {
        if self.fish_far_from_disk(f.bound, c)
            || point_apart(f.lo, f.hi, c, self.disk_radius + self.margin() + REJECT_PAD)
        {
            return;
        }
        self.fish_disk_segments(solver, i, f, c);
    }

    /// The segments of fish `i` against the disk at `c`, once the fish as a whole may touch it.
    #[inline(never)]
    fn fish_disk_segments(&self, solver: &mut ContactSolver, i: usize, f: &FishCollider, c: Vec2) {
        let material = Material {
            restitution: self.contact.fish_disk_restitution,
            friction: self.contact.fish_disk_friction,
        };
        for s in 0..4 {
            if f.mid[s].distance_squared(c) > self.limits.segment_disk[s] {
                continue;
            }
            let t = closest_on_segment(f.a[s], f.b[s], c);
            let q = f.a[s].lerp(f.b[s], t);
            let d = c - q;
            let dist = d.length();
            let gap = dist - self.disk_radius - f.radius[s];
            if gap >= self.margin() {
                continue;
            }
            let n = if dist > 1e-12 {
                d / dist
            } else {
                (f.a[s] - f.b[s]).normalize_or(Vec2::X)
            };
            let p = q + n * (f.radius[s] + 0.5 * gap);
            let kin = -f.segment_rate(&self.tails[i], s, t);
            solver.add(
                i,
                DISK,
                n,
                p,
                gap,
                kin,
                material,
                ContactKind::FishDisk {
                    fish: i,
                    segment: s,
                },
                self.dt,
            );
        }
    }

    /// Fish `i` against fish `j` (`i < j`); rejections inlined as in [`Scene::fish_disk`].
    #[inline(always)]
    pub fn fish_fish(
        &self,
        solver: &mut ContactSolver,
        i: usize,
        fi: &FishCollider,
        j: usize,
        fj: &FishCollider,
    ) {
        if self.fish_far_from_fish(fi.bound, fj.bound)
            || boxes_apart(fi.lo, fi.hi, fj.lo, fj.hi, self.margin() + REJECT_PAD)
        {
            return;
        }
        self.fish_fish_segments(solver, i, fi, j, fj);
    }

    /// The segments of fish `i` against those of fish `j`, once the two may touch.
    #[inline(never)]
    fn fish_fish_segments(
        &self,
        solver: &mut ContactSolver,
        i: usize,
        fi: &FishCollider,
        j: usize,
        fj: &FishCollider,
    ) {
        let material = Material {
            restitution: self.contact.fish_fish_restitution,
            friction: self.contact.fish_fish_friction,
        };
        // A segment whose circle misses the other fish's box (which holds all its capsules) by the
        // margin meets none of its segments: most of the 16 pairs go at once.
        let near_i = self.segments_near_fish(fi, fj);
        let near_j = self.segments_near_fish(fj, fi);
        for s in 0..4 {
            if near_i & (1 << s) == 0 {
                continue;
            }
            for t in 0..4 {
                if near_j & (1 << t) == 0 {
                    continue;
                }
                if fi.mid[s].distance_squared(fj.mid[t]) > self.limits.segment_pair[s][t] {
                    continue;
                }
                let (u, w) = closest_between_segments(fi.a[s], fi.b[s], fj.a[t], fj.b[t]);
                let p = fi.a[s].lerp(fi.b[s], u);
                let q = fj.a[t].lerp(fj.b[t], w);
                let d = q - p;
                let dist = d.length();
                let gap = dist - fi.radius[s] - fj.radius[t];
                if gap >= self.margin() {
                    continue;
                }
                let n = if dist > 1e-12 {
                    d / dist
                } else {
                    (fj.bound - fi.bound).normalize_or(Vec2::X)
                };
                let point = p + n * (fi.radius[s] + 0.5 * gap);
                let kin =
                    fj.segment_rate(&self.tails[j], t, w) - fi.segment_rate(&self.tails[i], s, u);
                solver.add(
                    i,
                    j,
                    n,
                    point,
                    gap,
                    kin,
                    material,
                    ContactKind::FishFish { a: i, b: j },
                    self.dt,
                );
            }
        }
    }

    /// Bit `s` set for each segment `s` of `f` whose circle comes within the margin of the box of
    /// `other`.
    #[inline]
    fn segments_near_fish(&self, f: &FishCollider, other: &FishCollider) -> u8 {
        let mut near = 0;
        for (s, (&mid, &gap)) in f.mid.iter().zip(&self.limits.segment_box).enumerate() {
            if !point_apart(other.lo, other.hi, mid, gap) {
                near |= 1 << s;
            }
        }
        near
    }

    /// Fish `i` against the walls and posts; rejection inlined as in [`Scene::fish_disk`].
    #[inline(always)]
    pub fn fish_walls(&self, solver: &mut ContactSolver, i: usize, f: &FishCollider) {
        if self.fish_far_from_walls(f.bound) {
            return;
        }
        self.fish_walls_near(solver, i, f);
    }

    /// Fish `i` against the walls and posts, once its bounding circle reaches them.
    #[inline(never)]
    fn fish_walls_near(&self, solver: &mut ContactSolver, i: usize, f: &FishCollider) {
        let arena = self.arena;
        let material = Material {
            restitution: self.contact.fish_wall_restitution,
            friction: self.contact.wall_friction,
        };
        // A box clear of the walls by the margin holds every capsule end clear of them too.
        if arena.box_clear_of_walls(f.lo, f.hi, self.margin() + 2.0 * REJECT_PAD) {
            return self.fish_posts(solver, i, f, material);
        }
        // The capsule ends: head front and rear, then each link's rear joint.
        // Each with the tail joint it is (for the joint's own velocity), if any.
        let points = [
            (f.a[0], f.radius[0], None),
            (f.b[0], f.radius[0], None),
            (f.b[1], f.radius[1], Some(1)),
            (f.b[2], f.radius[2], Some(2)),
            (f.b[3], f.radius[3], Some(3)),
        ];
        // Points clear of the walls by the margin cannot make a wall contact; the loops keep their
        // order (the solver is order-dependent).
        let mut near = 0_u8;
        for (k, &(p, r, _)) in points.iter().enumerate() {
            if !arena.circle_clear_of_walls(p, r + self.margin() + REJECT_PAD) {
                near |= 1 << k;
            }
        }
        if near == 0 {
            return self.fish_posts(solver, i, f, material);
        }
        for wall in &arena.fish_walls {
            // A wall line the whole bounding circle clears by the margin is clear of every point.
            if wall.line_distance(f.bound) > self.limits.fish_wall {
                continue;
            }
            for (k, &(p, r, joint)) in points.iter().enumerate() {
                if near & (1 << k) == 0 {
                    continue;
                }
                let Some(d) = wall.signed_distance(p) else {
                    continue;
                };
                let gap = d - r;
                if gap < self.margin() {
                    let n = -wall.normal;
                    let kin = joint.map_or(Vec2::ZERO, |j| f.joint_rate(&self.tails[i], j));
                    solver.add(
                        i,
                        STATIC,
                        n,
                        p + n * r,
                        gap,
                        -kin,
                        material,
                        ContactKind::FishWall,
                        self.dt,
                    );
                }
            }
        }
        self.fish_posts(solver, i, f, material);
    }

    /// Fish `i` against the gate posts.
    #[inline(always)]
    fn fish_posts(
        &self,
        solver: &mut ContactSolver,
        i: usize,
        f: &FishCollider,
        material: Material,
    ) {
        // Both posts stand on the right wall line (x = half.x): a box short of it by a post's reach
        // misses both, as each post's own box test below would find.
        let reach = self.arena.post_radius + self.margin() + REJECT_PAD;
        if self.arena.half.x - f.hi.x > reach {
            return;
        }
        self.fish_posts_near(solver, i, f, material);
    }

    /// Fish `i` against the gate posts, once its box reaches the right wall line.
    #[inline(never)]
    fn fish_posts_near(
        &self,
        solver: &mut ContactSolver,
        i: usize,
        f: &FishCollider,
        material: Material,
    ) {
        let arena = self.arena;
        for post in arena.posts {
            if f.bound.distance_squared(post) > self.limits.fish_post
                || point_apart(
                    f.lo,
                    f.hi,
                    post,
                    arena.post_radius + self.margin() + REJECT_PAD,
                )
            {
                continue;
            }
            for s in 0..4 {
                if f.mid[s].distance_squared(post) > self.limits.segment_post[s] {
                    continue;
                }
                let t = closest_on_segment(f.a[s], f.b[s], post);
                let q = f.a[s].lerp(f.b[s], t);
                let d = post - q;
                let dist = d.length();
                let gap = dist - f.radius[s] - arena.post_radius;
                if gap >= self.margin() || dist <= 1e-12 {
                    continue;
                }
                let n = d / dist;
                let kin = -f.segment_rate(&self.tails[i], s, t);
                solver.add(
                    i,
                    STATIC,
                    n,
                    q + n * f.radius[s],
                    gap,
                    kin,
                    material,
                    ContactKind::FishWall,
                    self.dt,
                );
            }
        }
    }

    /// The disk at `c` against the walls and posts.
    pub fn disk_walls(&self, solver: &mut ContactSolver, c: Vec2) {
        let arena = self.arena;
        let r = self.disk_radius;
        if arena.circle_clear_of_walls(c, r + self.margin()) {
            return;
        }
        let material = Material {
            restitution: self.contact.disk_wall_restitution,
            friction: self.contact.wall_friction,
        };
        for wall in &arena.disk_walls {
            let Some(d) = wall.signed_distance(c) else {
                continue;
            };
            let gap = d - r;
            if gap < self.margin() {
                let n = wall.normal;
                // Normal from the static wall (a) to the disk (b).
                solver.add(
                    STATIC,
                    DISK,
                    n,
                    c - n * r,
                    gap,
                    Vec2::ZERO,
                    material,
                    ContactKind::DiskWall,
                    self.dt,
                );
            }
        }
        let post_reach = r + arena.post_radius + self.margin() + REJECT_PAD;
        for post in arena.posts {
            let d = c - post;
            if d.length_squared() > post_reach * post_reach {
                continue;
            }
            let dist = d.length();
            let gap = dist - r - arena.post_radius;
            if gap >= self.margin() || dist <= 1e-12 {
                continue;
            }
            let n = d / dist;
            solver.add(
                STATIC,
                DISK,
                n,
                post + n * arena.post_radius,
                gap,
                Vec2::ZERO,
                material,
                ContactKind::DiskPost,
                self.dt,
            );
        }
    }
}

/// Whether the circle (`c`, `r`) shrunk by `slop` is clear of every wall and post (the clear box
/// keeps a post radius from the gate): it overlaps nothing beyond the slop, so [`wall_escape`] has
/// nothing to push out of. A bounding circle that passes stands for every circle inside it.
#[inline]
pub(crate) fn clear_beyond_slop(arena: &Arena, c: Vec2, r: f64, slop: f64) -> bool {
    arena.circle_clear_of_walls(c, r - slop + REJECT_PAD)
}

/// Shift (m) that moves circles `(point, radius)` out of `walls` and posts by any overlap beyond
/// `slop`: the last guard after the contact solve, so a body wedged between a pusher and a wall is
/// never left inside the wall.
pub(crate) fn wall_escape(
    arena: &Arena,
    walls: &[crate::arena::Wall],
    circles: &[(Vec2, f64)],
    slop: f64,
) -> Vec2 {
    let mut shift = Vec2::ZERO;
    for &(p, r) in circles {
        if shift == Vec2::ZERO && clear_beyond_slop(arena, p, r, slop) {
            continue;
        }
        for wall in walls {
            if let Some(d) = wall.signed_distance(p + shift) {
                let overlap = r - d - slop;
                if overlap > 0.0 {
                    shift += wall.normal * overlap;
                }
            }
        }
        let post_reach = r + arena.post_radius + REJECT_PAD;
        for post in arena.posts {
            let d = p + shift - post;
            // Well clear of the post: no overlap, and no square root.
            if d.length_squared() > post_reach * post_reach {
                continue;
            }
            let dist = d.length();
            let overlap = r + arena.post_radius - dist - slop;
            if overlap > 0.0 && dist > 1e-12 {
                shift += d / dist * overlap;
            }
        }
    }
    shift
}
