//! The fork of Zeković (2008), the model every method shares: state, constraints, forces,
//! energy, first integrals and reactions. The reference side and the engine side meet here and
//! at [`crate::method`].
//!
//! These docs are the physics the crate relies on. Each formula is derived here; where the
//! paper (D.N. Zeković, "Analysis of the motion of a non-holonomic mechanical system",
//! J. Appl. Math. Mech. 72 (2008), from Prikl. Mat. Mekh. 72(5), 721–726,
//! doi:10.1016/j.jappmathmech.2008.11.012) prints something else, the difference is stated
//! under [misprints](#the-papers-claims-and-misprints), and `nhfork claims` measures it.
//! Section 4's vakonomic equations are derived in [`crate::reference::vakonomic`].
//!
//! # Configuration and constraints
//!
//! Two point masses, M1 (mass m1, position r1) and M2 (m2, r2), move in a plane; the paper
//! takes m1 = m2 = 1. A weightless rigid fork carries two knife edges at right angles.
//!
//! ```text
//! ξ = |r2 − r1|,          φ = atan2(y2 − y1, x2 − x1),      r2 = r1 + ξ e_r
//! e_r = (cos φ, sin φ),   e_φ = (−sin φ, cos φ)   (e_r turned by +90°)
//! ```
//!
//! [`e_r`] and [`e_phi`] give the unit vectors, [`ForkState::xi`] and [`ForkState::phi`] the
//! coordinates. The constraints:
//!
//! - the knife edge at M1 lies across the rod: **v1 · e_r = 0** (the first of the paper's
//!   (1.2), ẋ1 cos φ + ẏ1 sin φ = 0);
//! - the knife edge at M2 lies along the rod: **v2 · e_φ = 0** (the second of (1.2), which the
//!   paper misprints: ẋ2 sin φ − ẏ2 cos φ = 0).
//!
//! The configuration (x1, y1, ξ, φ) has four coordinates and the constraints leave two
//! independent velocities, ξ̇ and φ̇. The constraints do not integrate to relations between the
//! coordinates (the bracket of the two allowed directions of motion, ∂_ξ and
//! ∂_φ + ξ sin φ ∂_x1 − ξ cos φ ∂_y1, is sin φ ∂_x1 − cos φ ∂_y1, not a combination of them):
//! the system is nonholonomic.
//!
//! The paper's (1.1), **v1 · v2 = 0** (the velocities stay perpendicular), follows from the
//! two knife edges, since v1 ∥ e_φ and v2 ∥ e_r. The converse holds only where a velocity does
//! not vanish: with v1 · e_r = 0, v1 = a e_φ and v1 · v2 = a (v2 · e_φ), so (1.1) gives the
//! knife edge at M2 only while v1 ≠ 0; with v2 · e_φ = 0 it gives the knife edge at M1 only
//! while v2 ≠ 0. On the line (v1 = 0) and on the circle (v2 = 0) of the
//! [special cases](#special-cases), (1.1) leaves the other velocity free. That is why the
//! `rapier-chetayev` method (the knife edge at M1 and (1.1)) loses rank as v1 → 0.
//! [`Residuals`] holds all three.
//!
//! # Velocities on the constraints
//!
//! Differentiating r2 = r1 + ξ e_r, with ė_r = φ̇ e_φ and ė_φ = −φ̇ e_r, gives for any
//! velocities v2 − v1 = ξ̇ e_r + ξφ̇ e_φ, so ξ̇ = e_r · (v2 − v1) and u = ξφ̇ = e_φ · (v2 − v1)
//! ([`ForkState::xi_dot`], [`ForkState::u`]). On the constraints v1 ∥ e_φ and v2 ∥ e_r, and
//! the e_φ component of v2 − v1 is then −v1 · e_φ = u:
//!
//! ```text
//! v1 = −u e_φ,   u = ξφ̇        i.e. ẋ1 = ξφ̇ sin φ,  ẏ1 = −ξφ̇ cos φ   (the paper's (2.2))
//! v2 = ξ̇ e_r
//! ```
//!
//! M1 moves across the rod at speed |u| and M2 along it at speed |ξ̇|. u is signed: the paper's
//! (2.1) writes √(ẋ1² + ẏ1²) for ẋ1 sin φ − ẏ1 cos φ = u, which holds only while u ≥ 0.
//! [`PaperCoords::to_state`] builds these velocities.
//!
//! # Kinetic energy
//!
//! ```text
//! T  = ½ m1 |v1|² + ½ m2 |v2|²
//! T* = ½ m1 (ξφ̇)² + ½ m2 ξ̇²      (T on the constraints; the paper's (2.3), m1 = m2 = 1)
//! ```
//!
//! [`kinetic_energy`] computes T, which equals T* on the constraints. Neither T* nor the
//! constraint coefficients (ẋ1, ẏ1 in terms of ξ, φ, ξ̇, φ̇) depend on x1, y1: the fork is a
//! Chaplygin system, as the paper says of its inertial motion.
//!
//! # Equations of motion
//!
//! The virtual displacements obey the constraints: δr1 = α e_φ and δr2 = β e_r with α, β free
//! (in the coordinates, δr1 = −ξ δφ e_φ and δr2 = δξ e_r). Lagrange–d'Alembert,
//! Σ (m_i a_i − F_i) · δr_i = 0 with applied forces F1 on M1 and F2 on M2, takes the e_φ
//! component of M1's equation and the e_r component of M2's. On the constraints the
//! accelerations are
//!
//! ```text
//! a1 = −u̇ e_φ + u φ̇ e_r,         a2 = ξ̈ e_r + ξ̇ φ̇ e_φ
//! ```
//!
//! so that, with the kinematics, the motion is six first-order equations for the state
//! (x1, y1, ξ, φ, ξ̇, u) ([`PaperCoords`]), the reduced Chaplygin equations:
//!
//! ```text
//! ẋ1 = u sin φ,   ẏ1 = −u cos φ,   dξ/dt = ξ̇,   φ̇ = u / ξ
//! m2 ξ̈ = F2 · e_r
//! m1 u̇ = −F1 · e_φ
//! ```
//!
//! Without forces these are the paper's ξ̈ = 0 and (ξφ̇)˙ = 0, which it obtains from
//! Chaplygin's equations (2.4). Chetayev's rule for (1.1), v2 · δr1 + v1 · δr2 = 0, together
//! with the knife edge at M1 (δr1 ∥ e_φ), gives δr2 ∥ e_r while v1 ≠ 0: the same virtual
//! displacements, hence the same motion. The equations are singular at ξ = 0, where the masses
//! [meet](#the-meeting-of-the-masses). [`crate::reference::Chaplygin`] is their right-hand side.
//!
//! # Reactions
//!
//! The constraint forces are R_i = m_i a_i − F_i. Ideal constraints exert no force along the
//! directions they allow (e_φ at M1, e_r at M2): those components are the two equations of
//! motion above. What is left is
//!
//! ```text
//! R1 = (m1 u φ̇ − F1 · e_r) e_r,        R2 = (m2 ξ̇ φ̇ − F2 · e_φ) e_φ
//! ```
//!
//! Each is perpendicular to its blade, so **R1 · R2 = 0** (the paper's §1) and each does no
//! work on its mass (R1 · v1 = R2 · v2 = 0). Without forces R1 = (m1 u²/ξ) e_r and
//! R2 = (m2 ξ̇ u/ξ) e_φ, which grow as 1/ξ when the masses approach; on the paper's data
//! (m1 = m2, u = ξ̇) R2 is R1 turned by a right angle. [`reactions`] computes them, and
//! `nhfork run` reports each method's reactions against them along the reference.
//!
//! # Inertial motion: the closed form
//!
//! With no forces, **ξ̇ = C1** and **ξφ̇ = C2** are first integrals (the paper's (2.5);
//! [`Integrals`]), so each mass keeps its speed (|v1| = |C2|, |v2| = |C1|) and
//! T* = ½ m1 C2² + ½ m2 C1². For any initial data (ξ0 > 0, φ0, C1, C2, r1(0)), while
//! ξ(t) > 0:
//!
//! ```text
//! ξ(t)  = ξ0 + C1 t
//! φ(t)  = φ0 + (C2/C1) ln(1 + C1 t/ξ0)                       (→ φ0 + C2 t/ξ0 as C1 → 0)
//! r1(t) = r1(0) + C2/(C1² + C2²) · ( ξ (C1 sin φ − C2 cos φ) − ξ0 (C1 sin φ0 − C2 cos φ0),
//!                                   −ξ (C1 cos φ + C2 sin φ) + ξ0 (C1 cos φ0 + C2 sin φ0) )
//! r2(t) = r1(t) + ξ(t) e_r(φ(t))
//! ```
//!
//! φ integrates φ̇ = C2/(ξ0 + C1 t). For r1: with ξ̇ = C1 and ξφ̇ = C2, the time derivative of
//! the bracket is (C1² + C2²)(sin φ, −cos φ), so ṙ1 = C2 (sin φ, −cos φ) = −C2 e_φ as the
//! constraints require, for every C1, C2 not both zero (both zero: rest), C1 = 0 included. The
//! paper's (2.6) is the same φ, with C3 = φ0 − (C2/C1) ln ξ0. The code writes
//! φ = φ0 + (C2 t/ξ0) · ln(1 + x)/x with x = C1 t/ξ0 (`ln_1p`), continuous through C1 = 0.
//! [`crate::reference::ClosedForm`] is this motion.
//!
//! ## Special cases
//!
//! The paper's §2 names two:
//!
//! - **the circle**, ξ̇0 = 0 (C1 = 0): ξ = ξ0, M2 at rest, M1 uniformly on the circle of radius
//!   ξ0 about it, φ̇ = C2/ξ0 (`comparisons/circle.toml`);
//! - **the line**, φ̇0 = 0 (C2 = 0): φ = φ0, M1 at rest, M2 uniformly along the fixed line
//!   M1M2 (`comparisons/line.toml`).
//!
//! ## The meeting of the masses
//!
//! If C1 < 0 the masses meet at **t\* = ξ0/|C1|**. As ξ → 0, φ = φ0 + (C2/C1) ln(ξ/ξ0)
//! diverges and φ̇ = C2/ξ grows without bound: M1 winds round M2 infinitely often, on a path of
//! finite length |C2| t* (r1 tends to the formula's value at ξ = 0), and the reactions grow as
//! 1/ξ. With forces ξ can reach 0 as well. The equations are singular there, so every method
//! stops with a report, never a panic or NaN: a [`crate::method::StopReason::MassesMeet`] once
//! ξ ≤ [`MEETING_FRACTION`] · ξ0, which the closed form reaches at t* (1 − MEETING_FRACTION)
//! (`comparisons/collapse.toml` meets at t = 2). [`meeting_ahead`] and [`contact_ahead`] are
//! the lookaheads of the fixed-step methods.
//!
//! # The paper's example
//!
//! ξ0 = 1, ξ̇0 = 1, φ0 = 0, φ̇0 = 1 (so C1 = C2 = 1), m1 = m2 = 1. The paper does not state
//! r1(0); its law at t = 0, corrected, gives r1(0) = (−1/2, −1/2) (`comparisons/paper.toml`).
//! Then ξ = t + 1, φ = ln(t + 1), and the closed form is
//!
//! ```text
//! x1 =  ((t+1)/2) (sin ln(t+1) − cos ln(t+1)),   x2 = x1 + (t+1) cos ln(t+1)
//! y1 = −((t+1)/2) (sin ln(t+1) + cos ln(t+1)),   y2 = y1 + (t+1) sin ln(t+1)
//! ```
//!
//! The paper prints e^(t+1) for the factor t + 1 = e^(ln(t+1)): see below.
//!
//! # Forced scenes
//!
//! [`Forces`] holds the scenes' applied forces: uniform gravity and a spring between the
//! masses. With forces there is no closed form; the reference is DOP853 on the equations of
//! motion. The reactions do no work and the constraints do not depend on time, so the energy
//! T* + V is conserved ([`Forces::energy`]).
//!
//! - **Gravity** g, a vector in the plane (a tilted table; `comparisons/gravity.toml` has
//!   g = (0, −0.5)): F1 = m1 g, F2 = m2 g, V = −(m1 g · r1 + m2 g · r2). Neither ξ̇ nor ξφ̇ is
//!   conserved: ξ̈ = g · e_r and u̇ = −g · e_φ.
//! - **Spring** of stiffness k and rest length L: F2 = −k (ξ − L) e_r = −F1,
//!   V = ½ k (ξ − L)². F1 lies along the rod, so u = ξφ̇ stays constant, while
//!   m2 ξ̈ = −k (ξ − L): ξ oscillates harmonically about L at ω = √(k/m2)
//!   (`comparisons/stiff-spring.toml`: k = 360000, m2 = 1, ω = 600 rad/s).
//!
//! # The paper's claims and misprints
//!
//! `nhfork claims` ([`crate::claims`]) measures each claim, numbered as here, on the paper's
//! data, its special cases and random data, with and without the corrections below:
//!
//! 1. §1: (1.1) and (1.2) are dependent, and R1 · R2 = 0;
//! 2. §2, (2.5): ξ̇ and ξφ̇ are first integrals;
//! 3. §2: (2.6) and the printed laws of motion of M1 and M2;
//! 4. §2: the special cases ξ̇0 = 0 (the circle) and φ̇0 = 0 (the line);
//! 5. §3: the two linear integrals as printed, L*, "P4 = (Q3)²Q̇4 = const, i.e. ξ²φ̇ = const"
//!    and "P4 = (Q̇3) = const, i.e. ξ̇ = const";
//! 6. §4: the actual motion makes Hamilton's action stationary (the vakonomic motion, of the
//!    Euler–Lagrange equations of L + λ_ν f^ν, is the actual one) in the two particular
//!    motions φ = const and ξ̇ = 0, and not otherwise.
//!
//! Misprints and errors, and their impact:
//!
//! - **(1.2)**, second equation: printed ẋ1 sin φ − ẏ2 cos φ = 0, meant
//!   ẋ2 sin φ − ẏ2 cos φ = 0 (−v2 · e_φ = 0). As printed it mixes the two masses, and with the
//!   first of (1.2) it does not give (1.1). The crate uses the corrected form.
//! - **(1.1) with one of (1.2)**: the paper says either can be used; the other follows only
//!   while v1 ≠ 0 (with the first) and v2 ≠ 0 (with the second): not on the line nor on the
//!   circle ([above](#configuration-and-constraints)).
//! - **(2.1)**: √(ẋ1² + ẏ1²) stands for ẋ1 sin φ − ẏ1 cos φ = ξφ̇, true only while ξφ̇ ≥ 0.
//!   No impact on the equations, which use the signed form (noted here; `nhfork claims` does
//!   not check it).
//! - **The laws of motion** (§2): printed e^(t+1)/2 for (t+1)/2. The printed curves start at
//!   r1(0) = −(e/2)(1, 1), break the constraints (at t = 0, v2 · e_φ = 1 − e) and are
//!   (e⁶ − 6)/√2 ≈ 281 m off the motion at t = 5, for both masses; (2.6) itself is right.
//! - **§3, the first linear integral**: printed (q3−q1)(q̇4−q̇2) + (q4−q2)(q̇3−q̇1) = const,
//!   with q = (x1, y1, x2, y2). With d = r2 − r1, the integral is (d × ḋ)/ξ = ξφ̇, i.e. − for
//!   +, divided by ξ = |d| as the second integral is. As printed it is the derivative of
//!   (q3−q1)(q4−q2); with − but without ÷ξ it is ξ²φ̇; neither is constant. The second integral,
//!   (d · ḋ)/ξ = ξ̇, is right.
//! - **§3, L\***: printed ½(Q̇1² + Q̇2²) + ½(Q̇3Q̇4)², meant ½(Q̇1² + Q̇2²) + ½(Q3Q̇4)² with
//!   (Q1, Q2) = r2, Q3 = ξ, Q4 = φ: T on the constraints. The paper's H*, with P4²/(2 Q3²),
//!   agrees with the corrected L*.
//! - **§3, "P4 = (Q3)²Q̇4 = const, i.e. ξ²φ̇ = const"**: false. Without forces
//!   d(ξ²φ̇)/dt = ξ̇ · ξφ̇, zero only when ξ̇ = 0 or φ̇ = 0; on the paper's data ξ²φ̇ = t + 1.
//!   The integral is ξφ̇ = P4/Q3 (claim 2). `nhfork claims` measures the drift of
//!   [`Integrals::xi2_phi_dot`].
//! - **§3, "P4 = (Q̇3) = const, i.e. ξ̇ = const"**: the momentum of the cyclic Q3 is P3; the
//!   statement is right under its proper name.
//! - **§4, λ from (4.3)**: printed λ3 = C1 − ẋ2, λ4 = C2 − ẏ2 (fresh constants, not those of
//!   (2.5)). Without forces (4.3) integrates to λ = C − p with p = m1 v1 + m2 v2, the total
//!   momentum: the paper drops m1 v1 (in the chart (4.7) it prints C0 − ẋ1, C1 − ẏ1, dropping
//!   m2 v2, which is harmless there since v2 · e_φ = 0). Corrected, (4.6) reads
//!   C1 sin φ − C2 cos φ = m1 ξφ̇ rather than = 0; the conclusion φ = const stands.
//! - **§4, the circle** ξ̇ = 0: not a vakonomic motion for any multipliers. The first of (4.5)
//!   needs λ3 sin φ − λ4 cos φ = 0 while φ turns, i.e. C1 sin φ − C2 cos φ = m1 ξφ̇ ≠ 0 for
//!   all t, which no constants satisfy; a motion that stays on ξ = const does not make the
//!   constraints (4.7) integrable. Claim 6 holds for φ = const only.
//!   [`crate::reference::vakonomic`] has the equations; `nhfork claims` integrates them.

mod forces;
mod impact;
mod invariants;
mod meeting;
mod state;
mod walls;

pub use forces::{Forces, Spring, kinetic_energy};
pub use impact::{
    Impact, ImpactEvent, NoImpact, Touching, constrained_inverse_mass, impact, knife_rows,
};
pub use invariants::{Integrals, Residuals, reactions};
pub use meeting::{MEETING_FRACTION, UNRESOLVED_FRACTION, contact_ahead, meeting_ahead};
pub use meeting::{MeetingAhead, meeting_or_unresolved};
pub use state::{ForkState, Masses, PaperCoords, e_phi, e_r, unwrap_angle};
pub use walls::{Wall, Walls};
