//! Composite Gauss–Legendre quadrature of a planar velocity, for the closed form's position.

use std::num::NonZeroUsize;

use gauss_quad::legendre::GaussLegendre;
use nalgebra::Vector2;

/// Nodes per panel. The integrand is analytic in a strip about the real axis at least
/// π/(2|Ω|) wide (module docs), and a panel is 1/(4|Ω|) long, so 10 nodes converge far below
/// round-off.
const NODES: usize = 10;

/// At most this angle (rad) turned per panel, at the fastest spin of the motion.
const TURN_PER_PANEL: f64 = 0.25;

/// Gauss–Legendre on equal panels at most `panel` long.
pub struct Composite {
    rule: GaussLegendre,
    panel: f64,
}

impl Composite {
    /// For a motion that turns at most `rate` rad/s (∞-long panels at rate 0).
    pub fn for_rate(rate: f64) -> Self {
        Self {
            rule: GaussLegendre::new(NonZeroUsize::new(NODES).expect("NODES > 0")),
            panel: TURN_PER_PANEL / rate.abs(),
        }
    }

    /// ∫ₐᵇ f(t) dt.
    pub fn integrate(&self, a: f64, b: f64, f: impl Fn(f64) -> Vector2<f64>) -> Vector2<f64> {
        let panels = ((b - a).abs() / self.panel).ceil().max(1.0);
        let h = (b - a) / panels;
        let nodes = self.rule.as_node_weight_pairs();
        let mut sum = Vector2::zeros();
        for j in 0..panels as u64 {
            let mid = a + (j as f64 + 0.5) * h;
            let panel: Vector2<f64> = nodes.iter().map(|&(x, w)| w * f(mid + 0.5 * h * x)).sum();
            sum += 0.5 * h * panel;
        }
        sum
    }
}
