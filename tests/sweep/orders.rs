//! The fitted orders on the paper scene.

use nhfork::sweep::default_dts;

use super::{comparisons, sweep};

/// On paper.toml over the default dts (1/30 · 2^-k, k = 0..7), each method's fitted order is
/// within 0.3 of its theoretical order, over the points the fit rule selects.
///
/// The f32 fits of motor and projection are checked too: their errors (1e-1 … 1e-3) stay far
/// above f32 round-off over the first five or six steps, which the rule keeps. The f32 fit of
/// geometric is not meaningful: its error meets f32 round-off (about 3e-5) by dt = 1/120 and
/// then grows as dt shrinks, so the rule keeps too few points. It is only required not to give
/// a wrong order.
#[test]
fn fitted_orders_on_the_paper_scene_match_theory() {
    let expected = [
        ("rapier-motor-f64", 1.0),
        ("rapier-motor-f32", 1.0),
        ("rapier-projection-f64", 1.0),
        ("rapier-projection-f32", 1.0),
        ("rapier-geometric-f64", 2.0),
        ("chaplygin-rk4", 4.0),
        ("mclachlan-perlmutter", 2.0),
    ];
    let mut methods: Vec<&str> = expected.iter().map(|(m, _)| *m).collect();
    methods.push("rapier-geometric-f32");
    let report = sweep(&comparisons("paper.toml"), &methods, &default_dts(), &[]);
    for (method, p) in expected {
        let fit = report.orders.iter().find(|o| o.method == method).unwrap();
        let got = fit
            .order
            .unwrap_or_else(|| panic!("{method}: no order fitted over {:?}", fit.dts));
        assert!(
            (got - p).abs() <= 0.3,
            "{method}: fitted order {got:.3}, expected {p} ± 0.3 (over dt {:?})",
            fit.dts
        );
    }
    // f64 first-order and second-order methods are in range at every dt of the list.
    for method in [
        "rapier-motor-f64",
        "rapier-projection-f64",
        "rapier-geometric-f64",
    ] {
        let fit = report.orders.iter().find(|o| o.method == method).unwrap();
        assert_eq!(fit.dts.len(), 8, "{method}: {:?}", fit.dts);
    }
    // RK4 reaches f64 round-off (about 1e-12) after a few halvings; the rule stops before it.
    let rk4 = report
        .orders
        .iter()
        .find(|o| o.method == "chaplygin-rk4")
        .unwrap();
    assert!(rk4.dts.len() < 8, "{:?}", rk4.dts);
    if let Some(p) = report.order_of("rapier-geometric-f32") {
        assert!((p - 2.0).abs() <= 0.3, "rapier-geometric-f32: fitted {p}");
    }
}

/// With forces, the scene's reference is DOP853 at 1e-12, which RK4 reaches at small dt; the
/// rule leaves out the points that close to the reference's own accuracy, so the fit is
/// still RK4's order.
#[test]
fn the_fit_leaves_out_points_at_the_accuracy_of_an_adaptive_reference() {
    let report = sweep(
        &comparisons("spring.toml"),
        &["chaplygin-rk4"],
        &default_dts(),
        &[],
    );
    let fit = &report.orders[0];
    let p = fit.order.unwrap();
    assert!((p - 4.0).abs() <= 0.3, "fitted {p} over {:?}", fit.dts);
    // The smallest step's error is at the reference's accuracy, not RK4's.
    let last = report.points.last().unwrap().measured().unwrap();
    // Measured 7.3e-12; bound a third of it, 2e-12.
    assert!(last.max_position_error > 2e-12, "{last:?}");
    assert!(!fit.dts.contains(&default_dts()[7]), "{:?}", fit.dts);
}
