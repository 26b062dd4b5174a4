//! Guards `RigidModel::mass_matrix_at` and `RigidModel::free_accelerations`, the two
//! functions an outside engine checks (docs/model.md §11): each equals an independent path
//! of this workspace at seeded random states of the 6- and 24-link arms.

use nalgebra::{DMatrix, DVector};
use rigid_model::RigidModel;
use space_robot::Scenario;
use space_robot::math::{Real, Vec2};
use space_robot::robot::{Kinematics, mass_matrix};

/// A seeded generator (splitmix64) of numbers in [-1, 1).
struct Seeded(u64);

impl Seeded {
    fn next(&mut self) -> Real {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * (z >> 11) as Real / (1u64 << 53) as Real - 1.0
    }
    fn vec(&mut self, n: usize, scale: Real) -> Vec<Real> {
        (0..n).map(|_| scale * self.next()).collect()
    }
    fn three(&mut self, scale: Real) -> [Real; 3] {
        [scale * self.next(), scale * self.next(), scale * self.next()]
    }
}

/// One random state: base pose, joint angles, base velocity, joint rates, joint torques.
struct State {
    base: [Real; 3],
    q: Vec<Real>,
    base_velocity: [Real; 3],
    qdot: Vec<Real>,
    tau: Vec<Real>,
}

fn state(rng: &mut Seeded, n: usize) -> State {
    State { base: rng.three(2.0), q: rng.vec(n, 1.5), base_velocity: rng.three(0.5), qdot: rng.vec(n, 1.0), tau: rng.vec(n, 20.0) }
}

fn relative_difference(a: &DMatrix<Real>, b: &DMatrix<Real>) -> Real {
    (a - b).amax() / b.amax()
}

fn model(links: usize) -> RigidModel {
    RigidModel::new(&Scenario::paper_links(links).unwrap())
}

#[test]
fn mass_matrix_at_equals_the_body_jacobian_definition() {
    let mut rng = Seeded(1);
    for links in [6, 24] {
        let m = model(links);
        let mut kin = Kinematics::new(links);
        for _ in 0..20 {
            let s = state(&mut rng, links);
            kin.update(&m.model.robot, Vec2::new(s.base[0], s.base[1]), s.base[2], &s.q);
            let want = mass_matrix(&m.model.robot, &kin);
            let got = m.mass_matrix_at(s.base, &s.q);
            // Two exact sums of the same O(n) body terms, each entry rounded at ε ≈ 2.2e-16
            // per term; entries of the composite path come from inertias about the world
            // origin (|X| ≤ 2 m), which cancel by up to ~|X|² m/I: 1e-12 leaves 100× margin.
            let rel = relative_difference(&got, &want);
            assert!(rel < 1e-12, "{links} links: relative difference {rel:e}");
        }
    }
}

#[test]
fn mass_matrix_at_does_not_depend_on_the_base_position() {
    let mut rng = Seeded(2);
    let m = model(6);
    let s = state(&mut rng, 6);
    let moved = [s.base[0] + 0.7, s.base[1] - 1.3, s.base[2]];
    // X and Y are cyclic: M is a function of φ and θ alone, up to the round-off of the
    // composite inertias about the world origin (see above).
    let rel = relative_difference(&m.mass_matrix_at(moved, &s.q), &m.mass_matrix_at(s.base, &s.q));
    assert!(rel < 1e-12, "relative difference {rel:e}");
}

#[test]
fn free_accelerations_equal_the_composite_rigid_body_path() {
    let mut rng = Seeded(3);
    for links in [6, 24] {
        let m = model(links);
        for _ in 0..20 {
            let s = state(&mut rng, links);
            let got = m.free_accelerations(s.base, &s.q, s.base_velocity, &s.qdot, &s.tau);
            let coordinates: Vec<Real> = s.base.iter().chain(&s.q).copied().collect();
            let rates: Vec<Real> = s.base_velocity.iter().chain(&s.qdot).copied().collect();
            let x = m.state_from_rates(&coordinates, &rates, Vec2::zeros());
            let mut ws = m.workspace();
            m.mass_matrix(&x, &mut ws);
            m.rates(&x, &mut ws);
            m.bias(&mut ws);
            let d = links + 3;
            let mass = DMatrix::from_row_slice(d, d, &ws.mass_matrix);
            let q_force = DVector::from_fn(d, |i, _| if i < 3 { 0.0 } else { s.tau[i - 3] });
            let want = mass.cholesky().unwrap().solve(&(q_force - DVector::from_column_slice(&ws.qddot)));
            // Both exact algorithms; the Cholesky solve of an M of condition below ~1e6
            // loses at most ~1e-10 relative (as in rigid_physics.rs).
            let rel = (&got - &want).amax() / want.amax();
            assert!(rel < 1e-10, "{links} links: relative difference {rel:e}");
        }
    }
}

#[test]
fn joint_torques_do_not_act_on_the_base() {
    // The base is unactuated: M (q̈(τ) − q̈(0)) = (0, 0, 0, τ), whatever the velocities.
    let mut rng = Seeded(4);
    let m = model(24);
    let s = state(&mut rng, 24);
    let driven = m.free_accelerations(s.base, &s.q, s.base_velocity, &s.qdot, &s.tau);
    let free = m.free_accelerations(s.base, &s.q, s.base_velocity, &s.qdot, &[0.0; 24]);
    let force = m.mass_matrix_at(s.base, &s.q) * (driven - free);
    let scale = s.tau.iter().fold(0.0, |a: Real, t| a.max(t.abs()));
    // Round-off of two articulated-body solves times M (entries up to ~200 kg m): 1e-10
    // of the largest torque is far above it and far below any torque leaking into the base.
    for i in 0..3 {
        assert!(force[i].abs() < 1e-10 * scale, "base row {i}: {:e} N", force[i]);
    }
    for j in 0..24 {
        assert!((force[3 + j] - s.tau[j]).abs() < 1e-10 * scale, "joint {}: {} vs τ {}", j + 1, force[3 + j], s.tau[j]);
    }
}

#[test]
fn free_accelerations_leave_out_the_joint_damping() {
    let mut rng = Seeded(5);
    let mut damped = Scenario::paper();
    damped.links.joint_damping = 7.0;
    let (plain, damped) = (model(6), RigidModel::new(&damped));
    let s = state(&mut rng, 6);
    assert!(s.qdot.iter().all(|v| *v != 0.0), "damping shows only at non-zero joint rates");
    let a = plain.free_accelerations(s.base, &s.q, s.base_velocity, &s.qdot, &s.tau);
    let b = damped.free_accelerations(s.base, &s.q, s.base_velocity, &s.qdot, &s.tau);
    assert_eq!(a, b, "tau is every generalised force: the scenario's b must not enter");
}
