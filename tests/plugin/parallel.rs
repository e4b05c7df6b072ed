//! With the `parallel` feature: the joints' groups solved on rayon's pool give what the
//! caller's thread gives, bit for bit.

use nalgebra::Vector2;
use nhfork::engine::f64::fork::RapierForks;
use nhfork::engine::{RapierSettings, Scheme};
use nhfork::fork::{Forces, Masses, PaperCoords, Spring};

/// 300 forks (300 groups, above the default threshold of 256) under a spring, whose field
/// the workers evaluate, with unequal masses; `parallel_from` groups go to the pool.
fn world(scheme: Scheme, parallel_from: usize) -> RapierForks {
    let initial = PaperCoords {
        x1: -0.5,
        y1: -0.5,
        xi: 1.0,
        phi: 0.3,
        xi_dot: 1.0,
        u: 1.0,
    }
    .to_state();
    let forces = Forces {
        gravity: Vector2::new(0.3, -1.0),
        spring: Some(Spring {
            stiffness: 4.0,
            rest_length: 1.0,
        }),
    };
    let masses = Masses { m1: 1.0, m2: 2.5 };
    let settings = RapierSettings::default();
    let mut w = RapierForks::from_model(
        masses,
        forces,
        &initial,
        &settings,
        Some(scheme),
        0.001,
        300,
    );
    w.solver_mut().set_parallel_from(parallel_from);
    w
}

#[test]
fn groups_on_the_pool_give_the_callers_threads_results_bit_for_bit() {
    // Fails if a worker's scratch carries anything from another group, if a group's slices
    // of the buffers are cut at the wrong place, or if the parallel path skips a stage's
    // write (the kicks, the impulses, λ). Both worlds step in the same two-thread pool, so
    // rapier's own part is the same.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for scheme in [Scheme::Geometric, Scheme::Projection, Scheme::Chetayev] {
        let (mut serial, mut parallel) = (world(scheme, usize::MAX), world(scheme, 1));
        pool.install(|| {
            for _ in 0..300 {
                serial.step().unwrap();
                parallel.step().unwrap();
            }
        });
        for k in 0..serial.count() {
            let (a, b) = (serial.state(k), parallel.state(k));
            assert_eq!(
                [a.r1, a.r2, a.v1, a.v2],
                [b.r1, b.r2, b.v1, b.v2],
                "{scheme:?}, fork {k}"
            );
        }
        // The forks moved (a world that did not step would pass the comparison).
        let moved = (serial.state(0).r1 - world(scheme, 1).state(0).r1).norm();
        assert!(moved > 0.1, "{scheme:?}: moved {moved}");
    }
}
