//! One colour per method, the same in every chart and every recording: a colour pair by
//! scheme (ColorBrewer "Paired": the f64 flavour dark, the f32 flavour light) and distinct
//! colours for the reference solvers, so that a method can be found by its colour.

/// The colour of a method in every chart and every recording.
pub fn method_rgb(method: &str) -> (u8, u8, u8) {
    let light = method.ends_with("-f32");
    let pick = |dark: (u8, u8, u8), pale: (u8, u8, u8)| if light { pale } else { dark };
    let scheme = method.trim_end_matches("-f32").trim_end_matches("-f64");
    match scheme {
        "chaplygin" => (60, 60, 60),
        "chaplygin-rk4" => (177, 89, 40),
        "closed-form" => (128, 128, 128),
        "mclachlan-perlmutter" => (0, 158, 115),
        "vakonomic" => (230, 159, 0),
        "rapier-motor" => pick((31, 120, 180), (166, 206, 227)),
        "rapier-chetayev" => pick((106, 61, 154), (202, 178, 214)),
        "rapier-projection" => pick((51, 160, 44), (178, 223, 138)),
        "rapier-geometric" => pick((227, 26, 28), (251, 154, 153)),
        _ => (150, 150, 150),
    }
}
