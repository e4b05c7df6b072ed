//! A fork file with walls on the command line: `--methods` and the bench follow the loader's
//! rule (only the methods that handle walls run them).

use super::{nhfork, temp_dir, text};
use crate::common::WALLS;

#[test]
fn run_and_bench_refuse_methods_that_do_not_handle_walls() {
    let d = temp_dir("walls");
    std::fs::write(d.join("walls.toml"), WALLS).unwrap();
    let o = nhfork(
        &["run", "walls.toml", "--methods", "rapier-projection-f64"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("`rapier-projection-f64` does not handle walls yet"),
        "{}",
        text(&o)
    );
    let o = nhfork(&["run", "walls.toml", "--methods", "closed-form"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("wall-free"), "{}", text(&o));
    let args = [
        "bench",
        "walls.toml",
        "--quick",
        "--methods",
        "rapier-geometric-f64",
    ];
    let o = nhfork(&args, &d);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
    assert!(
        text(&o).contains("does not handle walls yet"),
        "{args:?}: {}",
        text(&o)
    );
    // By default the bench times the methods that run walls: the motors, in rapier's solve.
    let o = nhfork(&["bench", "walls.toml", "--quick"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    assert!(
        out.contains("rapier-motor-f64") && !out.contains("rapier-geometric"),
        "{out}"
    );
}
