//! How each method is drawn: a colour by scheme (ColorBrewer "Paired": the f64 flavour dark,
//! the f32 flavour light), circles for f64 and the reference solvers, triangles for f32.
//! Every colour differs, so a method's curve can be found by its colour.

/// The text font: a generic family, so that no font is loaded here and the SVG viewer draws
/// the text with its own sans-serif font.
pub const FONT: &str = "sans-serif";

/// The colour of a method on every chart and in the sweep's recording.
pub fn method_rgb(method: &str) -> (u8, u8, u8) {
    let light = method.ends_with("-f32");
    let pick = |dark: (u8, u8, u8), pale: (u8, u8, u8)| if light { pale } else { dark };
    let scheme = method.trim_end_matches("-f32").trim_end_matches("-f64");
    match scheme {
        "chaplygin" => (60, 60, 60),
        "chaplygin-rk4" => (177, 89, 40),
        "closed-form" => (128, 128, 128),
        "rapier-motor" => pick((31, 120, 180), (166, 206, 227)),
        "rapier-chetayev" => pick((106, 61, 154), (202, 178, 214)),
        "rapier-projection" => pick((51, 160, 44), (178, 223, 138)),
        "rapier-geometric" => pick((227, 26, 28), (251, 154, 153)),
        _ => (150, 150, 150),
    }
}

/// The colour as SVG writes it (`#1F78B4`), for finding a method's elements in a chart.
pub fn method_svg_color(method: &str) -> String {
    let (r, g, b) = method_rgb(method);
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// True where a method's points are triangles (f32), false for circles.
pub fn triangle_marker(method: &str) -> bool {
    method.ends_with("-f32")
}
