//! The registry: one colour per method, the engine methods' names and schemes.

use nhfork::engine::Scheme;
use nhfork::method::{all_methods, method_rgb};

#[test]
fn every_method_has_a_colour_of_its_own() {
    let mut seen = std::collections::BTreeMap::new();
    for m in all_methods() {
        let c = method_rgb(m.name);
        assert_ne!(c, (150, 150, 150), "{} has the fallback grey", m.name);
        if let Some(other) = seen.insert(c, m.name) {
            panic!("{} and {other} share the colour {c:?}", m.name);
        }
    }
}

#[test]
fn an_engine_methods_name_says_its_scheme_and_precision() {
    for m in all_methods() {
        let Some(e) = m.engine else {
            assert!(!m.name.starts_with("rapier-"), "{}", m.name);
            continue;
        };
        let word = match e.scheme {
            Scheme::Motor => "motor",
            Scheme::Projection => "projection",
            Scheme::Chetayev => "chetayev",
            Scheme::Geometric => "geometric",
        };
        assert_eq!(m.name, format!("rapier-{word}-{}", e.precision.suffix()));
        assert!(m.fixed_step && !m.inertial_only, "{}", m.name);
    }
}
