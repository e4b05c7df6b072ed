//! Planar rigid bodies with knife edges, revolute joints, springs, gravity, walls and disk
//! colliders: the crate's third system (`system = "bodies"`).
//!
//! A [`BodiesScene`] holds bodies by index (each with a unique name), knife edges, revolutes,
//! springs, gravity, walls and a restitution, checked once by [`BodiesScene::new`]
//! ([`BodiesError`] names the offending entry). A dynamic body i has q_i = (x, y, θ) at its
//! centre of mass and M_i = diag(m, m, I); a fixed body is an infinite mass that keeps its
//! pose. The dofs are the dynamic bodies' (x, y, θ), in body order ([`BodiesScene::dof`]).
//! Here perp(a) = (−a_y, a_x), R = R(θ), and a body point p (body frame, from the centre of
//! mass) is at r + R p with velocity v + ω perp(R p) ([`BodyState::point_velocity`]).
//!
//! # The constraints
//!
//! All velocity constraints stack as J(q) v = 0 ([`jacobian`], rows in the order of
//! [`constraint_rows`]); a fixed body's part of a row is dropped (its velocity is zero).
//!
//! - **Knife edge** on body i at p with unit blade b (normalised by the scene) and
//!   n = R perp(b): n · (v + ω perp(R p)) = 0. Rotations keep dot products and commute with
//!   perp, so n · perp(R p) = perp(b) · perp(p) = b · p, independent of θ: the row is
//!   [nᵀ, b · p], as the sleigh's ([`crate::sleigh::constraint_row`]). Since ṅ = ω perp(n) and
//!   b · p is constant, J̇ v = ω perp(n) · v ([`jacobian_dot_v`]).
//! - **Revolute** between bodies i and j with anchors a_i, a_j: r_i + R_i a_i = r_j + R_j a_j.
//!   Its time derivative gives the two rows [I₂, perp(R_i a_i)] on i and −[I₂, perp(R_j a_j)]
//!   on j. With d(R a)/dt = ω perp(R a) and perp(perp(x)) = −x,
//!   d(perp(R a))/dt = −ω R a, so J̇ v = −ω_i² R_i a_i + ω_j² R_j a_j.
//!
//! The knife edges' residuals n · v_P ([`knife_edge_residuals`]) and the revolutes' gaps
//! |r_i + R_i a_i − r_j − R_j a_j| ([`revolute_gaps`]) are what the integrations keep only up to
//! their errors. The scene refuses a revolute whose anchors start more than
//! [`REVOLUTE_START_GAP`] apart.
//!
//! # The forces and the energy
//!
//! Gravity m g at each centre of mass. A spring between body points P_i = r_i + R_i a_i and
//! P_j, with d = P_j − P_i, pulls i with f = k (|d| − L₀) d/|d| at P_i (torque (R_i a_i) × f)
//! and j with −f at P_j ([`loads`], [`applied_forces`]). Its potential ½ k (|d| − L₀)² has
//! gradient −f at P_i (d|d|/dP_i = −d/|d|), which confirms the sign. The energy
//! ([`total_energy`]) is E = Σ ½ m |v|² + ½ I ω² − m g · r + Σ ½ k (|d| − L₀)².
//!
//! # The equations of motion
//!
//! Lagrange–d'Alembert: M v̇ = F + Jᵀ λ, with λ such that the constraints' rate vanishes,
//! J v̇ + J̇ v = 0 (index 1):
//!
//! ```text
//! λ = −(J M⁻¹ Jᵀ)⁻¹ (J M⁻¹ F + J̇ v),     v̇ = M⁻¹ (F + Jᵀ λ)          ([`accelerations`]).
//! ```
//!
//! The reaction Jᵀ λ does no work on J v = 0, so E is conserved. The equations impose the
//! constraints' rate, not the constraints, and the holonomic rows (revolutes) impose only the
//! velocity of the gap: the integration keeps J v and the gaps at zero only up to its error,
//! which the reference ([`crate::reference::bodies`]) reports rather than corrects.
//! J M⁻¹ Jᵀ is factored by Cholesky ([`factor`]); a pivot below [`RANK_TOLERANCE`] of its
//! diagonal is a dependent row, reported with the rows ([`RankLoss`]), never a NaN.
//!
//! For one body with one knife edge these are the sleigh's equations
//! ([`crate::sleigh::SleighEquations`]). A body on a revolute to a fixed pivot at its body
//! point a = (−l, 0), with gravity (0, −g), has r = pivot + l (cos θ, sin θ): the constraint
//! force does no work about the pivot and J θ̈ = −m g l cos θ with J = I + m l², the compound
//! pendulum.
//!
//! # The initial velocities
//!
//! A scenario's velocities need not satisfy J v = 0. [`project_velocities`] moves them to the
//! nearest feasible ones in the kinetic metric: minimising ½ (v' − v)ᵀ M (v' − v) subject to
//! J v' = 0 gives M (v' − v) = Jᵀ μ and J v' = 0, so
//! v' = v − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J v. It reports how far each body's velocity moved.
//!
//! # Impacts
//!
//! A disk is centred on its body's centre of mass ([`Contact`]): against a wall with normal n
//! the contact row is G = [nᵀ, 0] on the body; between the disks of i and j, with n the unit
//! vector from i to j, G = [−nᵀ on i, nᵀ on j] (no torque). G u is the normal separation
//! speed. As in the walls of the fork ([`crate::fork::impact`]), the impulse lies in the span
//! of Jᵀ and Gᵀ and leaves J u⁺ = 0, G u⁺ = −e G u⁻: with W = M⁻¹ − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J M⁻¹
//! taken through every knife edge and joint,
//!
//! ```text
//! u⁺ = u⁻ − (1 + e) (G u⁻) / (G W Gᵀ) W Gᵀ          ([`impact`]).
//! ```
//!
//! W is the M-orthogonal projector onto J v = 0 times M⁻¹, so J W = 0 (J u⁺ = J u⁻) and
//! G W Gᵀ ≥ 0; the kinetic energy changes by −(1 − e²) (G u⁻)² / (2 G W Gᵀ), none at e = 1.
//!
//! # Resting and sliding contact
//!
//! A closed contact that pushes is held as one more row ([`accelerations_in_contact`]). Its
//! gap φ (n · (r − p) − ρ on a wall; |r_j − r_i| − ρ_i − ρ_j for two disks) has φ̇ = G v, so
//! holding φ = 0 at index 1 adds G v̇ + Ġ v = 0 to the rows: with the stack K = [J; G_A] of the
//! knife edges, the revolutes and the active contacts,
//!
//! ```text
//! M v̇ = F + Jᵀ λ + G_Aᵀ μ,    (λ, μ) = −(K M⁻¹ Kᵀ)⁻¹ (K M⁻¹ F + K̇ v),
//! ```
//!
//! Ġ v = 0 on a wall (G is constant) and (|Δv|² − (n · Δv)²)/|d| between disks
//! ([`contact_row_dot_v`]). μ is the normal force along G, so the contact pushes while
//! μ ≥ 0 ([`normal_forces`]); where μ would turn negative the wall would pull, and the
//! unilateral contact lets go instead: the row leaves the stack and the gap opens. Without the
//! row, φ̈ = G v̇ + Ġ v = −(G W Gᵀ) μ (W of [`impact`], through J alone), so from where μ
//! crosses 0 the gap's acceleration grows from 0 with the sign of −μ: the gap opens as the cube
//! of the time after the release. An impact of another contact meanwhile goes through the
//! active rows as through J ([`impact_in_contact`]): G_A u⁺ = G_A u⁻ = 0.
//!
//! # Blades that skid
//!
//! A knife edge may have a lateral force limit F ([`KnifeEdge::max_lateral_force`]), Coulomb's
//! law on the blade: its force along the row is λ with |λ| ≤ F while it holds (w = J_k v = 0),
//! and −F sign(w) while it slides. Each limited blade has a mode ([`BladeMode`]). A holding
//! blade's row is one of J's; a skidding one's leaves J and its force joins the applied ones:
//!
//! ```text
//! M v̇ = F + Σ_skid J_kᵀ (−F_k s_k) + J_hᵀ λ,    λ = −(J_h M⁻¹ J_hᵀ)⁻¹ (J_h M⁻¹ F' + J̇_h v),
//! ```
//!
//! J_h the rows that hold, F' the applied and friction forces together, s_k = sign w_k
//! ([`accelerations_skidding`]). On one row the force it needs decides: with a the positive
//! J_k M⁻¹ J_kᵀ, the force −F s gives ẇ = −a (λ + F s), λ the force that would hold it, so
//! where |λ| > F the slip grows with s = −sign λ; that is the sign a blade starts to skid with
//! ([`settle_modes`]). While it skids the energy falls at the friction's power
//! Σ (−F_k s_k) w_k = −Σ F_k |w_k| ([`friction_power`]): the holding rows do no work.
//!
//! A limited blade's row is left out of the start's projection ([`project_velocities`]): no
//! finite force stops a slip at once, so a blade that starts sliding skids
//! ([`start_modes`]). An impact's law still takes every row of J, skidding or not, as the
//! plugin's impacts do: J u⁺ = J u⁻ keeps each slip.
//!
//! # Drives and steering
//!
//! A [`Drive`] on body i is a force f(t) in the body frame at its body point p, and a torque
//! τ(t): the load R f at r + R p, with the torque τ + (R p) × (R f) about the centre of mass
//! ([`drive_load`]), f and τ linear in t between the schedule's rows. A [`Steering`] holds a
//! revolute's relative angle θ_j − θ_i at δ(t) (a smooth step between rows, C¹) by one more
//! row, ω_j − ω_i = δ̇(t) ([`ConstraintRow::Steering`]): a constant J, so its J̇ v is 0 and
//! the index-1 equations take J v̇ = δ̈(t) (the row's entry of [`jacobian_dot_v`] is −δ̈). The
//! rows are then J v = c(t) ([`row_targets`]: δ̇ for a steering, 0 for the others), and the
//! start's projection takes the nearest velocities with J v = c(0). The angle itself is held at
//! velocity level only, as the revolutes' gaps are. The equations now read the time, which
//! [`BodiesState::time`] carries (the last entry of [`BodiesState::to_vector`] in a timed
//! scene, [`BodiesScene::is_timed`]). The drives and a moving steering do work, so the energy
//! is not conserved: the metrics compare it with the reference's at the same time. The scene
//! refuses a schedule that is empty, not finite, or whose times do not start at 0 and
//! increase, and a steering the start does not satisfy to [`STEER_START_GAP`].
//!
//! # Where this departs from the shared notes
//!
//! The notes' formulas are the ones derived here. Two things they leave open are decided:
//! springs whose anchors coincide exert no force (d/|d| has no direction there), and disks
//! that start overlapping are refused ([`BodiesError::CollidersOverlap`]), as a disk starting in a
//! wall is, since the reference detects a contact by its gap turning negative. The notes'
//! sliding contact is the section above; when it starts and ends is the reference's
//! ([`crate::reference::bodies`]).

mod active;
mod constraints;
mod contacts;
mod equations;
mod error;
mod forces;
mod scene;
mod schedule;
mod skid;
mod state;
mod validate;
mod wall;

pub use active::{
    accelerations_in_contact, contact_row_dot_v, impact_in_contact, normal_forces, rhs_in_contact,
};
pub use constraints::{
    Projection, RANK_TOLERANCE, VelocityMove, constraint_rows, factor, factor_rows, jacobian,
    jacobian_dot_v, knife_edge_residuals, knife_edge_slip_angles, project_velocities,
    revolute_gaps, row_targets,
};
pub use contacts::{
    Contact, NoImpact, contact_gap, contact_normal, contact_row, contacts, disk_gap, impact,
};
pub use equations::{Accelerations, accelerations, rhs};
pub use error::{BodiesError, ConstraintRow, RankLoss, Table};
pub use forces::{
    Load, applied_forces, drive_load, kinetic_energy, loads, potential_energy, spring_force,
    spring_force_between, spring_load, total_energy,
};
pub use scene::{BodiesScene, BodiesSpec, Body, KnifeEdge, Revolute, Spring};
pub use schedule::{Drive, SteerAngle, Steering};
pub use skid::{
    BladeMode, accelerations_skidding, friction_forces, friction_power, holding,
    normal_forces_skidding, rhs_skidding, settle_modes, start_modes,
};
pub use state::{BodiesState, BodyState, TrackedPoint, perp, rotate, tracked_points};
pub use validate::{REVOLUTE_START_GAP, STEER_START_GAP, schedule_fault};
pub use wall::Wall;
