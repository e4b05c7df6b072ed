//! A fork file with walls on the command line: `--methods` and the bench follow the loader's
//! rule (only the methods that handle walls run them).

use super::{nhfork, temp_dir, text};
use crate::common::WALLS;

#[test]
fn run_refuses_methods_that_do_not_handle_walls_and_the_bench_times_every_rapier_method() {
    let d = temp_dir("walls");
    std::fs::write(d.join("walls.toml"), WALLS).unwrap();
    let o = nhfork(
        &["run", "walls.toml", "--methods", "mclachlan-perlmutter"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("`mclachlan-perlmutter` does not handle walls yet"),
        "{}",
        text(&o)
    );
    let o = nhfork(&["run", "walls.toml", "--methods", "closed-form"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("wall-free"), "{}", text(&o));
    // The bench times every rapier method on walls: the motors in rapier's solve, the others
    // with the contacts in the joints' solve.
    let o = nhfork(&["bench", "walls.toml", "--quick"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    assert!(
        out.contains("rapier-motor-f64") && out.contains("rapier-geometric-f64"),
        "{out}"
    );
}
