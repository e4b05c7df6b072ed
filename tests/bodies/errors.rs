//! Every refusal of `BodiesScene::new`, each naming its table entry.

use nalgebra::Vector2;
use nhfork::bodies::{BodiesError, BodiesScene, BodiesSpec, ConstraintRow, Revolute, Table};

use super::{joined_train, knife, train};

fn refused(spec: BodiesSpec) -> BodiesError {
    BodiesScene::new(spec).expect_err("the scene is refused")
}

#[test]
fn the_train_itself_is_accepted() {
    let scene = BodiesScene::new(train()).unwrap();
    assert_eq!(
        (scene.dof_count(), scene.body_index("trailer")),
        (6, Some(1))
    );
    // The blade [2, 0.1] is normalised.
    assert!((scene.knife_edges()[1].blade.norm() - 1.0).abs() < 1e-15);
}

#[test]
fn a_mass_not_positive_and_finite_is_refused() {
    for value in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut spec = train();
        spec.bodies[1].mass = value;
        let e = refused(spec);
        assert!(matches!(e, BodiesError::Mass { body: 1, .. }), "{e:?}");
        assert_eq!(e.entry(), Some((Table::Body, 1)));
        assert!(e.to_string().contains("mass"), "{e}");
    }
}

#[test]
fn an_inertia_not_positive_and_finite_is_refused() {
    for value in [0.0, -0.1, f64::NAN] {
        let mut spec = train();
        spec.bodies[0].inertia = value;
        let e = refused(spec);
        assert!(matches!(e, BodiesError::Inertia { body: 0, .. }), "{e:?}");
        assert!(e.to_string().starts_with("body 0: inertia"), "{e}");
    }
}

#[test]
fn a_knife_edge_on_a_fixed_body_is_refused() {
    let mut spec = train();
    spec.bodies[1].fixed = true;
    let e = refused(spec);
    assert_eq!(
        e,
        BodiesError::KnifeEdgeOnFixedBody {
            knife_edge: 1,
            body: 1
        }
    );
    assert_eq!(e.entry(), Some((Table::KnifeEdge, 1)));
}

#[test]
fn a_zero_blade_is_refused() {
    let mut spec = train();
    spec.knife_edges[0].blade = Vector2::zeros();
    let e = refused(spec);
    assert!(
        matches!(e, BodiesError::Blade { knife_edge: 0, .. }),
        "{e:?}"
    );
    assert_eq!(e.entry(), Some((Table::KnifeEdge, 0)));
}

#[test]
fn revolute_anchors_apart_at_the_start_are_refused_with_their_distance() {
    let scene = joined_train();
    let mut spec = train();
    spec.bodies = scene.bodies().to_vec();
    spec.revolutes = scene.revolutes().to_vec();
    // 2e-9 apart: beyond the 1e-9 allowed. 5e-10 is accepted.
    spec.bodies[1].position.y += 5e-10;
    assert!(BodiesScene::new(spec.clone()).is_ok());
    spec.bodies[1].position.y += 1.5e-9;
    let e = refused(spec);
    let BodiesError::RevoluteGap {
        revolute: 0,
        distance,
        allowed: 1e-9,
    } = e
    else {
        panic!("{e:?}");
    };
    assert!((distance - 2e-9).abs() < 1e-15, "{distance:e}");
    assert!(
        e.to_string().contains(&format!("{distance:e} apart")),
        "{e}"
    );
}

#[test]
fn a_disk_that_starts_inside_a_wall_is_refused() {
    let mut spec = train();
    // The wall is y = −3; a disk of radius 3.5 at the origin reaches y = −3.5.
    spec.bodies[0].radius = Some(3.5);
    let e = refused(spec);
    let BodiesError::ColliderInWall {
        body: 0,
        wall: 0,
        gap,
    } = e
    else {
        panic!("{e:?}");
    };
    assert!((gap + 0.5).abs() < 1e-12, "{gap}");
}

#[test]
fn disks_that_start_overlapping_are_refused() {
    let mut spec = train();
    spec.bodies[0].radius = Some(0.5);
    spec.bodies[1].radius = Some(0.5);
    let e = refused(spec);
    assert!(
        matches!(e, BodiesError::CollidersOverlap { bodies: [0, 1], .. }),
        "{e:?}"
    );
}

#[test]
fn a_spring_stiffness_not_positive_is_refused() {
    for value in [0.0, -4.0, f64::NAN] {
        let mut spec = train();
        spec.springs[0].stiffness = value;
        let e = refused(spec);
        assert!(
            matches!(e, BodiesError::Stiffness { spring: 0, .. }),
            "{e:?}"
        );
        assert_eq!(e.entry(), Some((Table::Spring, 0)));
    }
}

#[test]
fn a_body_index_out_of_range_is_refused_in_every_table() {
    let mut spec = train();
    spec.knife_edges[1].body = 5;
    let e = refused(spec);
    assert_eq!(
        e,
        BodiesError::BodyIndex {
            table: Table::KnifeEdge,
            entry: 1,
            index: 5,
            bodies: 2
        }
    );
    let mut spec = train();
    spec.revolutes.push(Revolute {
        bodies: [0, 7],
        anchors: [Vector2::zeros(); 2],
    });
    assert_eq!(refused(spec).entry(), Some((Table::Revolute, 0)));
    let mut spec = train();
    spec.springs[0].bodies = [9, 0];
    let e = refused(spec);
    assert_eq!(e.entry(), Some((Table::Spring, 0)));
    assert!(
        e.to_string()
            .contains("body index 9 is out of range (2 bodies)"),
        "{e}"
    );
}

#[test]
fn a_duplicate_name_is_refused() {
    let mut spec = train();
    spec.bodies[1].name = "tractor".into();
    let e = refused(spec);
    assert!(
        matches!(
            e,
            BodiesError::DuplicateName {
                body: 1,
                first: 0,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn dependent_rows_at_the_start_are_refused_naming_the_row() {
    let mut spec = train();
    // A second blade along the first, at a point across it: the same row.
    spec.knife_edges.push(knife(0, [0.2, 0.3], [3.0, 0.0]));
    let e = refused(spec);
    let BodiesError::DependentRows(loss) = &e else {
        panic!("{e:?}");
    };
    assert_eq!(loss.rows, [ConstraintRow::KnifeEdge(2)]);
    assert!(e.to_string().contains("knife_edge 2"), "{e}");
}

#[test]
fn a_lateral_force_limit_not_positive_and_finite_is_refused() {
    for value in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut spec = train();
        spec.knife_edges[1].max_lateral_force = Some(value);
        let e = refused(spec);
        assert!(
            matches!(e, BodiesError::LateralForce { knife_edge: 1, .. }),
            "{e:?}"
        );
        assert_eq!(e.entry(), Some((Table::KnifeEdge, 1)));
        assert!(e.to_string().contains("max_lateral_force"), "{e}");
    }
    let mut spec = train();
    spec.knife_edges[1].max_lateral_force = Some(0.5);
    assert!(BodiesScene::new(spec).is_ok());
}
