//! Impacts with Coulomb friction: the joints' impact law with Poisson's restitution in two
//! phases (`project_with_contacts` at a touch), against a disk's closed forms, gripping
//! where μ is large, and on random bodies, shapes and knife edges, where it never adds
//! kinetic energy and the knife edges hold.

use nhfork::joints::f64::prelude::*;
use rapier2d_f64::na::Unit;
use rapier2d_f64::parry;

/// Colliders' contacts whose listed pairs of bodies are each solved as one group (a body with
/// itself: a group of its own, with joints or without).
struct Grouped {
    contacts: ColliderContacts,
    pairs: Vec<[RigidBodyHandle; 2]>,
}

impl ContactField for Grouped {
    fn contacts(&self, at: &BodyPoses, prediction: f64, out: &mut Vec<ObstacleContact>) {
        self.contacts.contacts(at, prediction, out);
    }

    fn pairs_in_reach(&self, out: &mut Vec<[RigidBodyHandle; 2]>) {
        out.extend_from_slice(&self.pairs);
    }
}

/// A world of bodies at a touch, and the impact law applied to it.
#[derive(Default)]
struct Touching {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: NonholonomicJointSet,
}

impl Touching {
    /// A dynamic body at `at`, turned by `angle`, with `collider`, its mass from the collider.
    fn body(
        &mut self,
        at: Vector,
        angle: f64,
        collider: ColliderBuilder,
    ) -> (RigidBodyHandle, ColliderHandle) {
        let b = self
            .bodies
            .insert(RigidBodyBuilder::dynamic().translation(at).rotation(angle));
        let c = self
            .colliders
            .insert_with_parent(collider, b, &mut self.bodies);
        self.bodies[b].recompute_mass_properties_from_colliders(&self.colliders);
        (b, c)
    }

    /// A fixed half-space whose boundary passes through the origin, facing `normal`.
    fn wall(
        &mut self,
        normal: Vector,
        collider: impl Fn(ColliderBuilder) -> ColliderBuilder,
    ) -> ColliderHandle {
        let post = self.bodies.insert(RigidBodyBuilder::fixed());
        let wall = collider(ColliderBuilder::halfspace(Unit::new_unchecked(
            normal.normalize(),
        )));
        self.colliders
            .insert_with_parent(wall, post, &mut self.bodies)
    }

    /// The velocities projected onto the knife edges.
    fn project(&mut self) -> Result<(), NonholonomicError> {
        let mut ij = ImpulseJointSet::new();
        NonholonomicSolver::new().project(&mut self.joints, &mut self.bodies, &mut ij)
    }

    /// The impact law where `mover` touches `obstacles` (`pair` one group), after the
    /// projection onto the knife edges that it makes first: the impacts.
    fn impact(
        &mut self,
        mover: ColliderHandle,
        obstacles: &[ColliderHandle],
        pair: [RigidBodyHandle; 2],
    ) -> Result<Vec<Impact>, NonholonomicError> {
        let mut ij = ImpulseJointSet::new();
        let mut solver = NonholonomicSolver::new();
        let field = Grouped {
            contacts: ColliderContacts::new(&self.colliders, [mover], obstacles.iter().copied()),
            pairs: vec![pair],
        };
        (solver.project_with_contacts(&mut self.joints, &mut self.bodies, &mut ij, &field))?;
        Ok(solver.impacts().collect())
    }

    /// The dynamic bodies' kinetic energy.
    fn kinetic_energy(&self) -> f64 {
        let dynamic = self.bodies.iter().filter(|(_, b)| b.is_dynamic());
        dynamic
            .map(|(_, b)| {
                let inv_inertia = b.mass_properties().effective_world_inv_inertia;
                0.5 * b.mass() * b.linvel().length_squared()
                    + 0.5 * b.angvel().powi(2) / inv_inertia
            })
            .sum()
    }

    /// The velocity of the material point of `body` at `point` (world).
    fn point_velocity(&self, body: RigidBodyHandle, point: Vector) -> Vector {
        let b = &self.bodies[body];
        let r = point - b.center_of_mass();
        b.linvel() + Vector::new(-r.y, r.x) * b.angvel()
    }
}

/// A collider builder with restitution `e` and friction `mu`.
fn surface(e: f64, mu: f64) -> impl Fn(ColliderBuilder) -> ColliderBuilder {
    move |c| c.restitution(e).friction(mu)
}

/// A uniform disk (radius 0.5, mass 2) on a floor y = 0 at velocity `v`, spinning at `omega`,
/// hit with restitution `e` and friction `mu`: its velocity and spin after, its mass and
/// inertia, and the impact.
fn disk_on_floor(v: Vector, omega: f64, e: f64, mu: f64) -> (Vector, f64, [f64; 2], Impact) {
    let mut scene = Touching::default();
    let density = 2.0 / (std::f64::consts::PI * 0.25);
    let (disk, mover) = scene.body(
        Vector::new(0.3, 0.5),
        0.0,
        surface(e, mu)(ColliderBuilder::ball(0.5).density(density)),
    );
    scene.bodies[disk].set_linvel(v, true);
    scene.bodies[disk].set_angvel(omega, true);
    let floor = scene.wall(Vector::Y, surface(e, mu));
    let impacts = scene.impact(mover, &[floor], [disk, disk]).unwrap();
    assert_eq!(impacts.len(), 1);
    let b = &scene.bodies[disk];
    let inertia = 1.0 / b.mass_properties().effective_world_inv_inertia;
    (b.linvel(), b.angvel(), [b.mass(), inertia], impacts[0])
}

#[test]
fn a_disk_hitting_a_floor_obliquely_sticks_or_slips_as_its_closed_form_says() {
    // Contact at the bottom, r = (0, −R): the slip s = v_x + ωR changes by K F for a friction
    // impulse F along x (K = 1/m + R²/I = 3/m for a uniform disk); v_n by P_n/m alone.
    // Phase 1 stops v_n with P_n = m v_n, and sticks if |s| ≤ K μ m v_n, else slips with
    // F = ∓μ m v_n; phase 2 adds e m v_n, and its friction sticks or slips within μ e m v_n.
    // So F = −sgn(s) min(|s|/K, μ (1 + e) m v_n): the slip ends iff μ ≥ |s|/(3 (1 + e) v_n).
    let (vx, vn, omega, e) = (1.0, 1.0, 2.0, 0.5);
    let s = vx + 0.5 * omega;
    // μ = 1 sticks in phase 1 (|s|/3 = 0.67 ≤ μ v_n), μ = 0.5 slips then sticks in phase 2
    // (0.5 < 0.67 ≤ 0.75), μ = 0.2 slips throughout (0.3 < 0.67).
    for (mu, slip_ends) in [(1.0, true), (0.5, true), (0.2, false)] {
        let (v, w, [m, inertia], impact) = disk_on_floor(Vector::new(vx, -vn), omega, e, mu);
        let k = 1.0 / m + 0.25 / inertia;
        let f = -s.signum() * (s.abs() / k).min(mu * (1.0 + e) * m * vn);
        let expected = (vx + f / m, e * vn, omega + 0.5 * f / inertia);
        // Measured: the velocities and impulses equal to the closed form's (0 apart), the
        // slip where it ends 1.1e-16, the energy reported 4.4e-16 from the one measured here:
        // bounds 1e-15, several ulps of these O(1) figures.
        let error = (v.x - expected.0)
            .abs()
            .max((v.y - expected.1).abs())
            .max((w - expected.2).abs());
        assert!(error < 1e-15, "μ {mu}: {v:?}, {w} against {expected:?}");
        let slip = v.x + 0.5 * w;
        assert_eq!(slip.abs() < 1e-15, slip_ends, "μ {mu}: slip {slip}");
        // The impulses: normal (1 + e) m v_n; tangential −F along t = perp(n) = (−1, 0).
        assert!(
            (impact.impulse - (1.0 + e) * m * vn).abs() < 1e-15,
            "{impact:?}"
        );
        assert!((impact.tangent_impulse + f).abs() < 1e-15, "{impact:?}");
        let before = 0.5 * m * (vx * vx + vn * vn) + 0.5 * inertia * omega * omega;
        let after = 0.5 * m * v.length_squared() + 0.5 * inertia * w * w;
        assert!(
            (impact.energy_change - (after - before)).abs() < 1e-15,
            "{impact:?}"
        );
        assert!(impact.energy_change < -0.1, "{impact:?}");
    }
}

/// A 0.8 × 0.4 box turned by 0.5 rad, its lowest corner on a floor y = 0, moving at (1, −1)
/// and spinning at 2, with a knife edge or none, hit at restitution `e` and friction 10: the
/// velocity of its corner after (the hit is off-centre: its normal and tangential rows are
/// coupled through the box's inertia).
fn box_corner_on_floor(e: f64, knife: bool) -> (Vector, Vector) {
    let mut scene = Touching::default();
    let (angle, half) = (0.5f64, Vector::new(0.4, 0.2));
    let low = half.x * angle.sin() + half.y * angle.cos();
    let collider = surface(e, 10.0)(ColliderBuilder::cuboid(half.x, half.y).density(1.0));
    let (b, mover) = scene.body(Vector::new(0.0, low), angle, collider);
    scene.bodies[b].set_linvel(Vector::new(1.0, -1.0), true);
    scene.bodies[b].set_angvel(2.0, true);
    if knife {
        let blade = KnifeEdge::new(b, Blade::Fixed(Vector::new(1.0, 0.3)))
            .local_point(Vector::new(0.1, 0.1));
        scene.joints.insert(blade);
    }
    let floor = scene.wall(Vector::Y, surface(e, 10.0));
    scene.project().unwrap();
    let at = scene.bodies[b].position() * Vector::new(-half.x, -half.y);
    let before = scene.point_velocity(b, at);
    let impacts = scene.impact(mover, &[floor], [b, b]).unwrap();
    assert_eq!(impacts.len(), 1, "{impacts:?}");
    assert!(
        (impacts[0].point - at).length() < 1e-15,
        "{impacts:?} at {at:?}"
    );
    (before, scene.point_velocity(b, at))
}

#[test]
fn with_large_friction_an_off_centre_hit_ends_with_no_slip_whatever_e() {
    for knife in [false, true] {
        for e in [0.0, 0.8] {
            let (before, after) = box_corner_on_floor(e, knife);
            // It slipped at 1.73 m/s (1.71 m/s on the knife edge) before. Measured after: at
            // most 3.8e-16 m/s, round-off of these speeds.
            assert!(before.x.abs() > 1.7, "{before:?}");
            assert!(
                after.x.abs() < 1e-15,
                "e {e}, knife {knife}: slips at {after:?}"
            );
            // And it leaves the floor, or rests on it (e = 0): Poisson's normal impulse.
            assert!(after.y >= -1e-15, "e {e}, knife {knife}: {after:?}");
        }
    }
}

/// SplitMix64: the same random trials on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn in_range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// A random shape about 0.5 across: a disk, a box, a capsule or a convex polygon, with
/// restitution `e`, friction `mu` and a random density.
fn random_shape(rng: &mut Rng, e: f64, mu: f64) -> ColliderBuilder {
    let shape = match rng.below(4) {
        0 => ColliderBuilder::ball(rng.in_range(0.1, 0.3)),
        1 => ColliderBuilder::cuboid(rng.in_range(0.05, 0.4), rng.in_range(0.05, 0.4)),
        2 => ColliderBuilder::capsule_y(rng.in_range(0.05, 0.3), rng.in_range(0.05, 0.2)),
        _ => {
            let corners = 3 + rng.below(5);
            let points: Vec<Vector> = (0..corners)
                .map(|k| {
                    let a = std::f64::consts::TAU * (k as f64 + rng.in_range(0.0, 0.8))
                        / corners as f64;
                    Vector::new(a.cos(), a.sin()) * rng.in_range(0.15, 0.35)
                })
                .collect();
            ColliderBuilder::convex_hull(&points).expect("a hull of points round a circle")
        }
    };
    surface(e, mu)(shape.density(rng.in_range(0.5, 2.0)))
}

/// The distance between two colliders (negative in overlap), and the first's normal; None
/// where parry finds no contact (its GJK misses some touching capsules and polygons).
fn gap(colliders: &ColliderSet, a: ColliderHandle, b: ColliderHandle) -> Option<(f64, Vector)> {
    let (a, b) = (&colliders[a], &colliders[b]);
    let c = parry::query::contact(a.position(), a.shape(), b.position(), b.shape(), 10.0);
    let c = c.expect("convex shapes")?;
    Some((c.dist, c.normal1))
}

/// Moves `body` (with collider `mover`) along the contact normal until it overlaps
/// `obstacle`'s collider by at most 1e-12 (a touch, for the solver: round-off or overlap).
fn bring_to_touch(
    scene: &mut Touching,
    obstacle: ColliderHandle,
    body: RigidBodyHandle,
    mover: ColliderHandle,
) -> Option<()> {
    for _ in 0..8 {
        let (dist, normal) = gap(&scene.colliders, obstacle, mover)?;
        if (-1e-12..=0.0).contains(&dist) {
            return Some(());
        }
        let at = scene.bodies[body].translation() - normal * (dist + 1e-13);
        scene.bodies[body].set_translation(at, true);
        let pose =
            *scene.bodies[body].position() * *scene.colliders[mover].position_wrt_parent().unwrap();
        scene.colliders[mover].set_position(pose);
    }
    None
}

/// A knife edge on `body` at a random point, along a random blade, two times in three.
fn maybe_knife_edge(rng: &mut Rng, scene: &mut Touching, body: RigidBodyHandle) {
    if rng.below(3) == 0 {
        return;
    }
    let a = rng.in_range(0.0, std::f64::consts::TAU);
    let point = Vector::new(rng.in_range(-0.3, 0.3), rng.in_range(-0.3, 0.3));
    let blade =
        KnifeEdge::new(body, Blade::Fixed(Vector::new(a.cos(), a.sin()))).local_point(point);
    scene.joints.insert(blade);
}

/// One random trial: the scene, the moving collider, the obstacle and the pair solved
/// together. A body of random shape at a random angle touches a fixed wall of random
/// orientation, or (one time in three) another body of random shape, each with a knife edge
/// two times in three, at random velocities; μ ∈ [0, 2] and e ∈ [0, 1] on every collider.
fn random_trial(
    rng: &mut Rng,
) -> Option<(
    Touching,
    ColliderHandle,
    ColliderHandle,
    [RigidBodyHandle; 2],
)> {
    // Frictionless one time in ten: the law of ideal constraints, checked the same way.
    let mu = if rng.below(10) == 0 {
        0.0
    } else {
        rng.in_range(0.0, 2.0)
    };
    let e = rng.in_range(0.0, 1.0);
    let mut scene = Touching::default();
    // The body starts 2 m off, on the obstacle's free side, and is brought to touch it.
    let n = rng.in_range(0.0, std::f64::consts::TAU);
    let off = Vector::new(n.cos(), n.sin());
    let (a, mover) = scene.body(off * 2.0, rng.in_range(-3.2, 3.2), random_shape(rng, e, mu));
    let (obstacle, pair) = if rng.below(3) == 0 {
        let (b, collider) = scene.body(
            Vector::ZERO,
            rng.in_range(-3.2, 3.2),
            random_shape(rng, e, mu),
        );
        maybe_knife_edge(rng, &mut scene, b);
        (collider, [a, b])
    } else {
        (scene.wall(off, surface(e, mu)), [a, a])
    };
    maybe_knife_edge(rng, &mut scene, a);
    bring_to_touch(&mut scene, obstacle, a, mover)?;
    for (h, b) in scene.bodies.iter_mut().filter(|(_, b)| b.is_dynamic()) {
        let _ = h;
        b.set_linvel(
            Vector::new(rng.in_range(-2.0, 2.0), rng.in_range(-2.0, 2.0)),
            true,
        );
        b.set_angvel(rng.in_range(-4.0, 4.0), true);
    }
    Some((scene, mover, obstacle, pair))
}

/// What one random impact did: its kinetic energy before and after, the change the solver
/// reported, whether friction acted, the largest knife-edge residual after, and the fastest
/// any contact still closes after (negative: all part or rest).
struct Outcome {
    energy: [f64; 2],
    reported: f64,
    frictional: bool,
    residual: f64,
    closing: f64,
}

/// Trial `trial`'s impact, if its bodies touch and (one way or the other) close.
fn random_impact(rng: &mut Rng, trial: usize) -> Option<Outcome> {
    let (mut scene, mover, obstacle, pair) = random_trial(rng)?;
    scene.project().unwrap();
    let before = scene.kinetic_energy();
    let mut met = scene
        .impact(mover, &[obstacle], pair)
        .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
    if met.is_empty() {
        // Moving apart: the same motion reversed closes (the knife edges are linear).
        for (_, b) in scene.bodies.iter_mut() {
            let (v, w) = (b.linvel(), b.angvel());
            b.set_linvel(-v, true);
            b.set_angvel(-w, true);
        }
        met = scene
            .impact(mover, &[obstacle], pair)
            .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
    }
    let first = *met.first()?;
    let closing = met.iter().map(|i| {
        let mut v = scene.point_velocity(i.body, i.point);
        if let Some(o) = i.other.filter(|o| scene.bodies[*o].is_dynamic()) {
            v -= scene.point_velocity(o, i.point);
        }
        -v.dot(i.normal)
    });
    let residual = scene
        .joints
        .iter()
        .map(|(h, _)| scene.joints.residual(&scene.bodies, h).unwrap().abs());
    Some(Outcome {
        energy: [before, scene.kinetic_energy()],
        reported: first.energy_change,
        frictional: met.iter().any(|i| i.tangent_impulse != 0.0),
        residual: residual.fold(0.0, f64::max),
        closing: closing.fold(f64::MIN, f64::max),
    })
}

#[test]
fn ten_thousand_random_impacts_never_add_kinetic_energy_and_keep_the_knife_edges() {
    let mut rng = Rng(20);
    let (mut impacts, mut frictional) = (0, 0);
    let (mut rise, mut report, mut residual, mut closing) = (f64::MIN, 0.0f64, 0.0f64, f64::MIN);
    for trial in 0..10_000 {
        let Some(o) = random_impact(&mut rng, trial) else {
            continue;
        };
        let [before, after] = o.energy;
        impacts += 1;
        frictional += usize::from(o.frictional);
        rise = rise.max((after - before) / before);
        report = report.max((o.reported - (after - before)).abs() / before);
        // The law imposes the knife edges (their rows are in W): this checks it did.
        residual = residual.max(o.residual);
        closing = closing.max(o.closing);
    }
    // Measured: 9,950 impacts, 8,887 with a tangential impulse. The kinetic energy fell in
    // every one (by at least 1.6e-9 of itself), so the bound is round-off, 1e-14 of it; the
    // reported change is the measured one to 6.0e-16 of the energy (bound 2e-15); the knife
    // edges hold to 7.0e-15 m/s (bound 2e-14), at impulses up to 3e2 N s; every contact
    // parts or rests (the fastest closes at −7.7e-6 m/s: it parts; bound round-off, 1e-14).
    assert!(
        impacts > 9_000 && frictional > 8_000,
        "{impacts} impacts, {frictional} with friction"
    );
    assert!(
        rise < 1e-14,
        "the kinetic energy rose by {rise:e} of itself"
    );
    assert!(
        report < 2e-15,
        "the impacts' energy_change is {report:e} off"
    );
    assert!(residual < 2e-14, "knife edge {residual:e}");
    assert!(closing < 1e-14, "a contact still closes at {closing:e} m/s");
}

/// A disk (radius 0.2) in a corner, touching a floor y = 0 and a wall x = 0, at velocity `v`
/// and spin `omega`, with the floor's restitution and friction `floor`, the wall's `wall`
/// (the disk's own are 0, combined by the larger): the kinetic energy before and after.
fn disk_in_corner(v: Vector, omega: f64, floor: (f64, f64), wall: (f64, f64)) -> [f64; 2] {
    let mut scene = Touching::default();
    let disk = ColliderBuilder::ball(0.2)
        .density(1.0)
        .restitution(0.0)
        .friction(0.0)
        .restitution_combine_rule(CoefficientCombineRule::Max)
        .friction_combine_rule(CoefficientCombineRule::Max);
    let (b, mover) = scene.body(Vector::new(0.2, 0.2), 0.0, disk);
    scene.bodies[b].set_linvel(v, true);
    scene.bodies[b].set_angvel(omega, true);
    let f = scene.wall(Vector::Y, surface(floor.0, floor.1));
    let w = scene.wall(Vector::X, surface(wall.0, wall.1));
    let before = scene.kinetic_energy();
    let impacts = scene.impact(mover, &[f, w], [b, b]).unwrap();
    assert!(!impacts.is_empty());
    [before, scene.kinetic_energy()]
}

#[test]
fn a_disk_hit_into_a_corner_never_gains_kinetic_energy_even_wedged_by_friction() {
    // Random speeds and spins into the corner, each wall's own e and μ ∈ [0, 2]. Where both
    // μ are high the disk wedges: the compression problem has several solutions and the
    // sweeps wander (43 of these 1,000 impacts, measured), and every contact's mode is
    // tried. Measured: every impact lost at least 14 % of the energy; bound round-off.
    let mut rng = Rng(7);
    let mut rise = f64::MIN;
    for _ in 0..1000 {
        let v = Vector::new(-rng.in_range(0.1, 2.0), -rng.in_range(0.1, 2.0));
        let omega = rng.in_range(-20.0, 20.0);
        let floor = (rng.in_range(0.0, 1.0), rng.in_range(0.0, 2.0));
        let wall = (rng.in_range(0.0, 1.0), rng.in_range(0.0, 2.0));
        let [before, after] = disk_in_corner(v, omega, floor, wall);
        rise = rise.max((after - before) / before);
    }
    assert!(
        rise < 1e-14,
        "the kinetic energy rose by {rise:e} of itself"
    );
}

/// A plank (1 × 0.02, mass 1, inertia `inertia`: a light long body) at velocity `v` and spin
/// `omega`, lying on two fixed pillars under its ends, the left's and the right's restitution
/// `e`, all of friction `mu`: its kinetic energy before and after, and its velocity and spin
/// after. It touches each pillar at two points (its corner and the pillar's), their rows
/// nearly dependent, and the four tangential rows alike.
fn plank_on_pillars(
    inertia: f64,
    v: Vector,
    omega: f64,
    e: [f64; 2],
    mu: f64,
) -> ([f64; 2], Vector, f64) {
    let mut scene = Touching::default();
    let plank = ColliderBuilder::cuboid(0.5, 0.01)
        .mass_properties(MassProperties::new(Vector::ZERO, 1.0, inertia))
        .restitution(0.0)
        .friction(mu)
        .restitution_combine_rule(CoefficientCombineRule::Max);
    let (b, mover) = scene.body(Vector::new(0.0, 0.01), 0.0, plank);
    scene.bodies[b].set_linvel(v, true);
    scene.bodies[b].set_angvel(omega, true);
    let mut pillar = |x: f64, e: f64| {
        let post = scene
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(Vector::new(x, -0.1)));
        let c = surface(e, mu)(ColliderBuilder::cuboid(0.05, 0.1));
        scene
            .colliders
            .insert_with_parent(c, post, &mut scene.bodies)
    };
    let (left, right) = (pillar(-0.5, e[0]), pillar(0.5, e[1]));
    let before = scene.kinetic_energy();
    let impacts = scene.impact(mover, &[left, right], [b, b]).unwrap();
    assert!(!impacts.is_empty());
    let body = &scene.bodies[b];
    (
        [before, scene.kinetic_energy()],
        body.linvel(),
        body.angvel(),
    )
}

#[test]
fn where_contacts_of_different_restitution_would_add_energy_they_share_the_smallest() {
    // Poisson's rounds with each pillar's own e (1 and 0.5) would leave this light plank with
    // 2.29x its energy (measured with the law's check taken out: the proof of dissipation
    // needs one e). The law takes the impact at the smaller e instead: as it would with both
    // pillars at 0.5, bit for bit, and dissipative (measured: 0.245x its energy left).
    let (v, omega) = (Vector::new(-0.4, -1.6), -0.1);
    let ([before, after], v1, w1) = plank_on_pillars(0.001, v, omega, [1.0, 0.5], 0.1);
    let (_, v2, w2) = plank_on_pillars(0.001, v, omega, [0.5, 0.5], 0.1);
    assert!(after <= before, "{before} J to {after} J");
    assert!(v1 == v2 && w1 == w2, "{v1:?} {w1} against {v2:?} {w2}");
}

#[test]
fn light_planks_falling_on_two_pillars_never_gain_kinetic_energy() {
    // Four contacts of dependent rows, each pillar's own e and a shared μ ∈ [0, 2]. Measured:
    // 9 of these 2,000 impacts need every contact's mode tried (the sweeps do not settle),
    // 14 the smaller e; every impact lost at least 0.39 % of the energy; bound round-off.
    let mut rng = Rng(3);
    let mut rise = f64::MIN;
    for _ in 0..2_000 {
        let inertia = rng.in_range(0.001, 0.1);
        let v = Vector::new(rng.in_range(-1.0, 1.0), -rng.in_range(0.1, 2.0));
        let omega = rng.in_range(-1.0, 1.0);
        let e = [rng.in_range(0.0, 1.0), rng.in_range(0.0, 1.0)];
        let ([before, after], _, _) =
            plank_on_pillars(inertia, v, omega, e, rng.in_range(0.0, 2.0));
        rise = rise.max((after - before) / before);
    }
    assert!(
        rise < 1e-14,
        "the kinetic energy rose by {rise:e} of itself"
    );
}
