//! `nhfork bench --yard` and [`nhfork::bench::yard`]: the yard runs, and its report's figures
//! are finite and computed from the worlds; never its timings.

use nhfork::bench::yard::{
    Layout, Variant, Watch, YardConfig, YardReport, layout, run_yard, watch_variant,
};

use super::{nhfork, text};

fn tiny_report(steps: usize) -> YardReport {
    let config = YardConfig {
        steps,
        ..YardConfig::tiny()
    };
    run_yard(&config, &mut |_| {}).unwrap()
}

#[test]
fn the_layout_places_every_body_apart_and_inside_the_walls() {
    // Fails if two bodies start overlapping or outside the yard.
    let l = Layout::new(3, 4);
    assert_eq!((l.vehicles.len(), l.boxes.len()), (12, 120));
    let half = layout::BOX_HALF;
    for (i, a) in l.boxes.iter().enumerate() {
        for b in &l.boxes[i + 1..] {
            assert!((a[0] - b[0]).abs().max((a[1] - b[1]).abs()) > 2.0 * half);
        }
        for v in &l.vehicles {
            for p in [v.tractor.position, v.trailer.position] {
                let reach = layout::vehicle::TRACTOR_HALF[0] + half;
                assert!((a[0] - p[0]).hypot(a[1] - p[1]) > reach, "{a:?} {p:?}");
            }
        }
    }
    let [bottom, top, left, right] = l.walls;
    let inside = |p: [f64; 2]| {
        p[0] > left.center[0] + left.half[0] + 0.5
            && p[0] < right.center[0] - right.half[0] - 0.5
            && p[1] > bottom.center[1] + bottom.half[1] + 0.5
            && p[1] < top.center[1] - top.half[1] - 0.5
    };
    assert!(l.boxes.iter().all(|b| inside(*b)));
    assert!(l.vehicles.iter().all(|v| inside(v.trailer.position)));
}

#[test]
fn the_tiny_yard_runs_every_variant_and_watches_real_figures() {
    let r = tiny_report(150);
    let names: Vec<&str> = r.rows.iter().map(|row| row.variant.name()).collect();
    let all: Vec<&str> = Variant::ALL.iter().map(|v| v.name()).collect();
    assert_eq!(names, all);
    assert_eq!(r.timed_steps, 150);
    for row in &r.rows {
        let name = row.variant.name();
        assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
        assert_eq!(row.watch.steps, 150, "{name}");
        assert_eq!(row.rounds.len(), r.config.rounds, "{name}");
        assert!(
            row.rounds.iter().all(|v| v.is_some_and(|x| x > 0.0)),
            "{name}"
        );
        let w = row.watch;
        let figures = [w.max_residual, w.max_joint_gap, w.max_penetration];
        assert!(
            figures.iter().all(|x| x.is_finite() && *x >= 0.0),
            "{name}: {w:?}"
        );
        let ratio = r.ratio(row.variant, Variant::Bare).unwrap();
        assert!(ratio.median.is_finite() && ratio.median > 0.0, "{name}");
    }
    let watch = |v| r.row(v).unwrap().watch;
    // The residual is read from the bodies, not imposed: with the knife edges removed the
    // steering turns the bodies and they slide sideways (measured 0.69 m/s), on the plugin's
    // they do not (measured 2.2e-16 m/s; the hitch's gap 5.4e-15 m).
    assert!(watch(Variant::Bare).max_residual > 0.1);
    assert!(watch(Variant::Geometric).max_residual < 1e-12);
    assert!(watch(Variant::Geometric).max_joint_gap < 1e-12);
    // The penetration is measured too: the first tractor meets a box at 2.4 s; the projection
    // meets it after rapier's step, inside it (measured 1.6e-2 m), the geometric step at its
    // time (measured 7.7e-6 m).
    assert!(watch(Variant::Projection).max_penetration > 1e-3);
    assert!(watch(Variant::Geometric).max_penetration < 1e-4);
}

/// `variant` watched over the whole of `config`'s run, which it must make without a failure.
fn runs_whole(config: &YardConfig, variant: Variant) -> Watch {
    let (w, failure) = watch_variant(config, variant).unwrap();
    let size = (config.rows, config.per_row);
    assert!(failure.is_none(), "{variant:?} {size:?}: {failure:?}");
    assert_eq!(w.steps, config.steps, "{variant:?} {size:?}");
    w
}

/// The geometric variant's untimed pass over `steps` of a yard of `rows` × `per_row`
/// vehicles: it makes every step, its knife edges and hitches hold to round-off, and its
/// deepest penetration stays below `penetration`.
fn geometric_runs(rows: usize, per_row: usize, steps: usize, penetration: f64) {
    geometric_runs_within(rows, per_row, steps, (1e-15, penetration));
}

/// [`geometric_runs`] with the knife edges' residual bounded by `residual` (m/s).
fn geometric_runs_within(
    rows: usize,
    per_row: usize,
    steps: usize,
    (residual, penetration): (f64, f64),
) {
    let config = YardConfig {
        rows,
        per_row,
        steps,
        ..YardConfig::default()
    };
    let w = runs_whole(&config, Variant::Geometric);
    assert!(w.max_residual < residual, "{rows} × {per_row}: {w:?}");
    assert!(w.max_joint_gap < 1e-13, "{rows} × {per_row}: {w:?}");
    assert!(w.max_penetration < penetration, "{rows} × {per_row}: {w:?}");
}

#[test]
fn the_geometric_step_runs_the_small_yards_that_it_failed_in() {
    // One row of 4 vehicles failed in step 324: Newton found no λ for the slide set the
    // active set tried next (a box jammed between a tractor and others, its held contacts
    // pulling), and now the set last solved stands. Two rows of 2 failed in step 543: a box
    // the held rows pressed into a wall, already in by 5.7e-6 m at a speed of 1e-323 m/s,
    // stopped each piece's search where it began (16 pieces), and now is passed by.
    // Measured: residuals 3.3e-16 m/s, gaps 2.9e-14 and 1.9e-14 m, penetrations 1.02e-2
    // and 1.27e-2 m; the bounds are 3×, 3× and about 1.6× those.
    geometric_runs(1, 4, 600, 0.02);
    geometric_runs(2, 2, 600, 0.02);
}

#[test]
fn the_geometric_step_makes_the_full_yards_steps_that_failed() {
    // The full yard failed in step 160: the warm start slid its friction rows with no force
    // yet (at +μN, the sign of 0), and Newton diverged there; now it starts again from rest,
    // every row holding. It failed in step 162 next: a tractor's side lay flat on a wall, held
    // at one corner; its other corner (its row the held corner's and the knife edge's) went
    // in by 1.5e-13 m, and the frictional law, once the velocities were on the joints, gave
    // it no impulse, 16 times over; now a law that gives none is a touch, and the corner is
    // passed by. (It failed in step 168 next: see below.) Measured over 163 steps: residual 3.3e-16 m/s,
    // gap 4.0e-14 m, penetration 1.9e-3 m; the bounds 3×, 2.5× and 2×.
    geometric_runs(10, 10, 163, 4e-3);
}

#[test]
fn a_contact_held_where_the_held_rows_fix_its_slip_is_held_without_friction() {
    // Two rows of 3 vehicles failed in step 553, one row of 8 in step 588: a box jammed by a
    // tractor (on its knife edge, held on a wall with friction) against the wall, both its
    // contacts held with friction: 4 rows on the box's 3 freedoms, dependent at the next
    // step. Now a contact whose friction row the held rows already fix is held without it.
    // Measured: residuals 3.3e-16 and 1.03e-15 m/s (a speed of 1.5 m/s's round-off), gaps
    // 2.1e-14 and 2.9e-14 m, penetrations 9.1e-3 and 3.8e-2 m (the 1 × 8's over its last
    // 12 steps, two boxes rapier's contacts press); the bounds about 3×, 3× and 1.3–2.2×.
    // (The 2 × 3 yard failed in step 562 next, 16 impacts in one step; since the end also
    // solves the groups rapier's drift wakes (issue 22's sleep fix), it failed in step 512:
    // see the test below. Measured over its 600 steps now: residual 3.3e-16 m/s, gap
    // 2.1e-14 m, penetration 9.1e-3 m.)
    geometric_runs(2, 3, 600, 0.02);
    geometric_runs_within(1, 8, 600, (3e-15, 0.05));
}

#[test]
fn the_end_leaves_out_a_held_row_that_turned_dependent() {
    // The full yard failed in step 173: a box held on a tractor's side at two points (the
    // tractor's face on the box's corner and the box's face on the tractor's corner), which
    // slid into line along a normal over the step, dependent with the pair's friction row at
    // the end. The end projects onto J v = 0, the same set without the dependent held row,
    // and now leaves it out, its impulse 0. Measured over 247 steps (it failed in step 247
    // next: 16 impacts in one step, see below): residual 4.4e-16 m/s, gap 4.0e-14 m, penetration
    // 6.6e-3 m; the bounds about 3.4×, 2.5× and 1.5×.
    geometric_runs_within(10, 10, 247, (1.5e-15, 1e-2));
}

#[test]
fn a_contact_come_to_rest_that_the_held_rows_hold_is_passed_by() {
    // The full yard failed in step 247: a box's impact on a tractor left it at rest, its row
    // a combination of the held rows, so not held; the search stopped on it again at once,
    // 16 times, each impact closing 1e-14 times slower (the last one's round-off). Now it is
    // passed by for the rest of the step. Measured over 310 steps (it failed in step 310
    // next: the mid-step equations of a vehicle's group did not converge): residual 4.4e-16
    // m/s, gap 4.0e-14 m, penetration 9.7e-3 m; the bounds about 3.4×, 2.5× and 1.5×.
    geometric_runs_within(10, 10, 310, (1.5e-15, 1.5e-2));
}

#[test]
fn a_slide_set_that_cycles_leaves_the_last_set_solved() {
    // One row of 6 vehicles failed in step 431, the full yard in step 310: the mid-step
    // equations' active set cycled between every row holding (a held friction row's force
    // past its cone, the rows near dependent, λ near 1e6) and that row sliding (its slip
    // turning against its force). Now the last set solved stands, as where Newton finds no
    // λ. Measured: the 1 × 6 over 600 steps residual 3.3e-16 m/s, gap 2.9e-14 m, penetration
    // 6.4e-3 m; the full yard over 317 steps (it fails in step 317 next: see below)
    // 4.4e-16 m/s, 4.0e-14 m, 1.21e-2 m; the bounds about 3×, 3.4× and 1.6–3×.
    geometric_runs(1, 6, 600, 0.02);
    geometric_runs_within(10, 10, 317, (1.5e-15, 2e-2));
}

#[test]
fn a_piece_that_stops_where_it_began_fails_the_step_at_once() {
    // The full yard's step 317: box 155, held at a corner on box 105's face and not yet a
    // row of this step, went 3.6e-4 m into 105 (closing at 0.61 m/s); there parry names the
    // touch by 155's face and 105's corner as soon as the bodies move, a contact not held,
    // so each search from that point stopped at once (its gap −3.6e-4 m after 6e-18 s,
    // +3.8e-5 m at 0) and met nothing: 14 identical pieces, then ImpactsAccumulate. Now the
    // first such piece fails the step, naming the deepest contact's body.
    let config = YardConfig {
        steps: 318,
        ..YardConfig::default()
    };
    let (w, failure) = watch_variant(&config, Variant::Geometric).unwrap();
    let failure = failure.expect("the full yard's step 317");
    assert_eq!((failure.step, w.steps), (317, 317));
    assert!(
        failure.error.contains("stopped where it began"),
        "{failure:?}"
    );
    assert!(failure.error.contains("(155, 0)"), "{failure:?}");
}

#[test]
fn the_geometric_step_passes_a_second_corner_the_held_rows_hold() {
    // One row of 9 vehicles failed in step 216 (16 impacts in one step): a box held at one
    // corner on a box held on a wall, pushed by a tractor; its second corner, its row a
    // combination of the held rows, touched at each piece's end, took no impulse, and could
    // not be held. Now a pressed corner the held rows hold is passed by for the rest of the
    // step. Measured over 600 steps: residual 3.3e-16 m/s, gap 3.9e-14 m, penetration
    // 1.43e-2 m (the bound 1.4×).
    geometric_runs(1, 9, 600, 0.02);
}

#[test]
fn a_failed_step_is_reported_and_every_variant_is_timed_over_the_common_stretch() {
    // Over 5 s of the tiny yard; when this was written the geometric step failed in step 155
    // (its contact rows dependent), which this exercises; it holds whatever fails.
    let r = tiny_report(300);
    let made: Vec<usize> = r.rows.iter().map(|row| row.own_steps).collect();
    assert_eq!(r.timed_steps, *made.iter().min().unwrap());
    for row in &r.rows {
        match &row.failure {
            Some(f) => {
                assert_eq!((row.own_steps, row.watch.steps), (f.step, f.step));
                assert!((f.time - f.step as f64 * r.config.dt).abs() < 1e-12);
                assert!(!f.error.is_empty());
                assert!(r.whole_ratio(row.variant, Variant::Bare).is_none());
            }
            None => assert_eq!(row.own_steps, 300),
        }
        assert!(r.ratio(row.variant, Variant::Bare).is_some());
    }
}

#[test]
fn bench_yard_prints_its_record_and_writes_it_whole() {
    let dir = std::env::temp_dir().join(format!("nhfork-bench-yard-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let md = dir.join("yard.md");
    let o = nhfork(&["bench", "--yard", "--quick", "--md", md.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let written = std::fs::read_to_string(&md).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let printed = String::from_utf8_lossy(&o.stdout);
    for v in Variant::ALL {
        assert!(written.contains(&format!("| {} |", v.name())), "{written}");
    }
    assert!(written.contains("Commit ") && written.contains("Machine: "));
    assert!(written.contains("2 vehicles") && written.contains("20 boxes"));
    assert_eq!(printed, written);
}

#[test]
fn bench_yard_refuses_the_options_of_the_forks_bench() {
    for extra in [
        &["--counts", "1"][..],
        &["--methods", "rapier-motor-f64"],
        &["--samples", "0"],
    ] {
        let mut args = vec!["bench", "--yard", "--quick"];
        args.extend_from_slice(extra);
        let o = nhfork(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", text(&o));
        assert!(text(&o).contains("error: "), "{}", text(&o));
    }
}

#[test]
fn rapiers_contacts_keep_the_hitches_as_rapier_does() {
    // With the hitches in the plugin's solve, rapier's contact solve pushed tractor and
    // trailer apart alone and the hitches opened to 2.7e-2 m; left to rapier, they open as
    // in the bare world. Measured over the full yard's 600 steps: gap 3.06e-3 m (bare's
    // 3.04e-3), residual 4.2e-16 m/s; the bounds about 1.6× and 2.4×.
    let config = YardConfig::default();
    let w = runs_whole(&config, Variant::GeometricRapierContacts);
    assert!(w.max_joint_gap < 5e-3, "{w:?}");
    assert!(w.max_residual < 1e-15, "{w:?}");
}

#[test]
fn the_projection_makes_the_full_yards_step_whose_friction_sweeps_ran_out() {
    // The full yard's projection failed in step 342: seven contacts of packed boxes, whose
    // Gauss–Seidel sweeps still moved by 2.1e-8 after 1,000 (too many contacts to try every
    // mode). Now the modes the sweeps ended in are solved exactly and mended (a sticking
    // contact outside its cone set slipping), the answer checked against Coulomb's law. (It
    // failed in step 366 next, and for a while in step 345 first: see below.)
    let config = YardConfig {
        steps: 343,
        ..YardConfig::default()
    };
    runs_whole(&config, Variant::Projection);
}

#[test]
fn a_sticking_contact_outside_its_cone_slips_though_its_normal_impulse_pulls() {
    // The full yard's projection failed in step 345 (once its impacts acted at the settled
    // poses, issue 22's finding D): two corners of a box on one face, their tangential rows
    // alike to 8e-4, stuck with tangential impulses of ±15.1 against normal impulses of
    // 0.024 and −0.007; the mending set the pulling one apart, and it closed at 3.1e-2 m/s.
    // Now a sticking contact outside its cone slips first, and the law holds. (It failed in
    // step 366 next, the same body's friction: see below.)
    let config = YardConfig {
        steps: 346,
        ..YardConfig::default()
    };
    let w = runs_whole(&config, Variant::Projection);
    // Measured: 3.3e-16 m/s, 8.8e-13 m; bounds about 3× and 11×, the other yard tests'.
    assert!(w.max_residual < 1e-15, "{w:?}");
    assert!(w.max_joint_gap < 1e-11, "{w:?}");
}

#[test]
fn the_projection_solves_the_packed_contacts_whose_modes_it_could_not_mend() {
    // Four rows of 2 vehicles' projection failed in step 500 (the smallest yard that failed),
    // the full yard's in step 366: 7 contacts of packed boxes, two of them with tangential
    // rows nearly alike (D's block 28.14, 27.88, 27.63), whose stick takes opposed tangential
    // impulses of ±0.10 against normal ones of 0.004 and 0.002; the mending set the wrong one
    // slipping and found no answer. Now Lemke's pivoting on the complementarity problem solves
    // them, checked against Coulomb's law (at step 500 it sticks that contact and slips three
    // others). Measured over 600 steps: residuals 3.3e-16 m/s, gaps 7.3e-13 and 8.8e-13 m;
    // the bounds 3× and 11×, the other projection tests'. The penetration (0.16 and 0.18 m) is
    // rapier's step's, which the projection meets after.
    for (rows, per_row) in [(4, 2), (10, 10)] {
        let config = YardConfig {
            rows,
            per_row,
            ..YardConfig::default()
        };
        let w = runs_whole(&config, Variant::Projection);
        assert!(w.max_residual < 1e-15, "{rows} × {per_row}: {w:?}");
        assert!(w.max_joint_gap < 1e-11, "{rows} × {per_row}: {w:?}");
    }
}

#[test]
fn the_two_by_three_yards_step_512_releases_the_held_points_that_would_pull() {
    // The 2 × 3 yard failed in step 512: Newton on a group of 16 rows (two vehicles and a box
    // held at five points, three friction rows) found no λ from the warm start, nor from
    // rest (by 0.12 an iteration); with the friction rows' turn in its Jacobian it converged,
    // but to two held points pulling (−2.1e5 N against +1.9e5 N) that threw the bodies. Now
    // that solve's active set releases the point that pulls hardest (measured: then λ of
    // 6 N at most, another point pulling at −1.35 N, released next; the two lift off at 0.19
    // and 0.11 m/s), and keeps only sets whose forces obey Coulomb's law. Measured after step
    // 512: no held point pulls, no friction force beyond its cone (0 exactly: a sliding row's
    // force is its bound), the largest held force 2.2 N (the bound 10 N: 2e5 before).
    let config = YardConfig {
        rows: 2,
        per_row: 3,
        steps: 513,
        ..YardConfig::default()
    };
    let w = runs_whole(&config, Variant::Geometric);
    assert_eq!(w.held.pull, 0.0, "{w:?}");
    assert!(w.held.beyond_cone <= 0.0, "{w:?}");
    assert!(w.held.largest > 0.0 && w.held.largest < 10.0, "{w:?}");
    assert!(w.max_residual < 1e-15 && w.max_joint_gap < 1e-13, "{w:?}");
}
