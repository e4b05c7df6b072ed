//! The registry: one colour per method, the engine methods' names and schemes.

mod stepped;

use nhfork::engine::Scheme;
use nhfork::method::method_rgb;
use nhfork::methods::all_methods;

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
        assert!(m.fixed_step && !m.inertial_only(), "{}", m.name);
    }
}

#[test]
fn every_method_runs_some_system_and_the_sleighs_are_named() {
    use nhfork::methods::MethodName;
    use nhfork::scenario::SystemKind;
    for m in all_methods() {
        assert!(!m.systems().is_empty(), "{} runs nothing", m.name);
        assert!(
            m.applies_to(SystemKind::Fork),
            "{}: every method runs the fork",
            m.name
        );
        for kind in SystemKind::ALL {
            assert_eq!(m.builder(kind).is_some(), m.systems().contains(&kind));
        }
    }
    let sleigh = MethodName::list_for(SystemKind::Sleigh);
    for name in ["closed-form", "chaplygin", "mclachlan-perlmutter"] {
        let m = MethodName::find(name).unwrap();
        assert!(m.applies_to(SystemKind::Sleigh), "{name}");
        assert!(sleigh.contains(name), "{sleigh}");
    }
    // The bodies have no closed form among the methods; the reference and (4.18) run them.
    let bodies = MethodName::list_for(SystemKind::Bodies);
    for name in ["chaplygin", "mclachlan-perlmutter"] {
        assert_eq!(MethodName::find(name).unwrap().systems(), SystemKind::ALL);
        assert!(bodies.contains(name), "{bodies}");
    }
    assert!(
        !MethodName::find("closed-form")
            .unwrap()
            .applies_to(SystemKind::Bodies)
    );
    for name in ["chaplygin-rk4", "vakonomic"] {
        assert!(
            !MethodName::find(name)
                .unwrap()
                .applies_to(SystemKind::Sleigh),
            "{name}"
        );
        assert!(!sleigh.contains(name), "{sleigh}");
    }
}

/// The loader checks a file's names against the scenario layer's list; the registry builds
/// them. Each name of the list has one entry, in the same order, building it on its systems.
#[test]
fn the_registry_builds_every_name_a_scenario_may_hold_and_no_other() {
    use nhfork::scenario::KNOWN_METHODS;
    let registered: Vec<&str> = all_methods().iter().map(|m| m.name).collect();
    let known: Vec<&str> = KNOWN_METHODS.iter().map(|k| k.name).collect();
    assert_eq!(registered, known);
    for (m, k) in all_methods().iter().zip(KNOWN_METHODS) {
        assert_eq!(m.systems(), k.systems, "{}", m.name);
        assert_eq!(m.known(), Some(k), "{}", m.name);
    }
}

#[test]
fn check_says_why_a_method_cannot_run_a_scene() {
    use nhfork::methods::MethodName;
    let sleigh = crate::common::scenario(&crate::common::sleigh_text("", ""));
    let incline = crate::common::scenario(&crate::common::sleigh_text(
        "methods = [\"chaplygin\"]",
        "\n[forces]\ngravity = [0.0, -1.0]\n",
    ));
    let vakonomic = MethodName::find("vakonomic").unwrap();
    let why = vakonomic.check(&sleigh.system).unwrap_err();
    assert!(
        why.contains("does not apply to the sleigh") && why.contains("runs the fork"),
        "{why}"
    );
    let closed = MethodName::find("closed-form").unwrap();
    assert!(closed.check(&sleigh.system).is_ok());
    let why = closed.check(&incline.system).unwrap_err();
    assert!(
        why.contains("closed form") && why.contains("forces"),
        "{why}"
    );
}
