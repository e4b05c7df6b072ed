//! How each method is drawn: its colour ([`crate::method::method_rgb`]), circles for f64 and
//! the reference solvers, triangles for f32.

pub use crate::method::method_rgb;

/// The text font: a generic family, so that no font is loaded here and the SVG viewer draws
/// the text with its own sans-serif font.
pub const FONT: &str = "sans-serif";

/// The colour as SVG writes it (`#1F78B4`), for finding a method's elements in a chart.
pub fn method_svg_color(method: &str) -> String {
    let (r, g, b) = method_rgb(method);
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// True where a method's points are triangles (f32), false for circles.
pub fn triangle_marker(method: &str) -> bool {
    method.ends_with("-f32")
}
