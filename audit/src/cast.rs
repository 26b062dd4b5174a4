//! parry's nonlinear shape cast between two sample poses: a hint of where a contact may be,
//! never trusted alone (its time of impact is checked by the true signed distance).

use parry2d_f64::query::{NonlinearRigidMotion, ShapeCastStatus, cast_shapes_nonlinear};
use parry2d_f64::shape::Shape;
use space_robot::glam_adapter::{pose, to_glam};
use space_robot::math::{Real, Vec2};

use crate::auditor::Auditor;
use crate::motion::{Config, wrap};
use crate::pairs::PairKind;

/// Largest turn of a shape over an interval for which the cast is tried, rad: its work
/// grows without bound with the turn; the search alone is exact.
const MAX_CAST_TURN: Real = 0.5;

/// What one cast is charged to the search budget, evaluations (its three probes and more).
const CAST_COST: u64 = 8;

/// A point of contact the cast found and the signed distance confirmed: (fraction of the
/// interval, clearance < 0, the cast's time of impact from the interval start, s).
pub(crate) type CastHit = (Real, Real, Real);

impl Auditor<'_> {
    /// The cast of `pair` over [`Auditor::span`], confirmed at its time of impact or just
    /// past it; `None` when it is skipped, misses, or is not confirmed.
    pub fn confirmed_cast(&mut self, a: &Config, b: &Config, pair: PairKind) -> Option<CastHit> {
        let dt = self.span.1 - self.span.0;
        if !(dt > 0.0) || self.max_turn(a, b, dt, pair) > MAX_CAST_TURN {
            return None;
        }
        // A cast is charged to the search budget like a few evaluations, so that none runs
        // once the budget is spent.
        if !self.pay(pair, CAST_COST) {
            return None;
        }
        let toi = self.cast(a, b, dt, pair)?;
        // The cast stops at first touch; probe a little past it as well.
        for s in [toi / dt, (toi / dt + 1e-3).min(1.0), (toi / dt + 1e-2).min(1.0)] {
            let c = self.clearance_at(a, b, s, pair);
            if c < 0.0 {
                self.stats.cast_hits_confirmed += 1;
                return Some((s, c, toi));
            }
        }
        None
    }

    /// The largest turn of either shape of `pair` from a to b over `dt`, rad.
    fn max_turn(&mut self, a: &Config, b: &Config, dt: Real, pair: PairKind) -> Real {
        let (t0, t1, model) = (self.span.0, self.span.1, self.model);
        let mut turn = |k: usize| -> Real {
            self.set(a, t0);
            let a0 = self.kin.body_pose(k).1;
            self.set(b, t1);
            wrap(self.kin.body_pose(k).1 - a0).abs()
        };
        match pair {
            PairKind::Obstacle { body, obstacle } => {
                let spin = (model.shapes.obstacle_motions[obstacle].rotation_rate * dt).abs();
                turn(body).max(spin)
            }
            PairKind::SelfPair { a: ka, b: kb } => turn(ka).max(turn(kb)),
        }
    }

    /// The motion of body k from its pose at a (t0) to its pose at b (t1), rigid.
    fn body_motion(&mut self, a: &Config, b: &Config, dt: Real, k: usize) -> NonlinearRigidMotion {
        let (t0, t1) = self.span;
        self.set(a, t0);
        let (c0, a0) = self.kin.body_pose(k);
        self.set(b, t1);
        let (c1, a1) = self.kin.body_pose(k);
        NonlinearRigidMotion::new(pose(c0, a0), to_glam(Vec2::zeros()), to_glam((c1 - c0) / dt), wrap(a1 - a0) / dt)
    }

    /// Obstacle `o`'s motion linearised over the span (the cast is only a hint; the search
    /// uses its true pose at every time).
    fn obstacle_motion(&self, o: usize, dt: Real) -> NonlinearRigidMotion {
        let (t0, t1) = self.span;
        let sh = &self.model.shapes;
        let om = &sh.obstacle_motions[o];
        if om.is_static() {
            return NonlinearRigidMotion::constant_position(sh.obstacle_pose(o, t0));
        }
        let (c0, c1) = (om.center_at(t0), om.center_at(t1));
        NonlinearRigidMotion::new(sh.obstacle_pose(o, t0), to_glam(Vec2::zeros()), to_glam((c1 - c0) / dt), om.rotation_rate)
    }

    /// parry's cast of the pair; its time of impact from the span's start, s, if in [0, dt].
    fn cast(&mut self, a: &Config, b: &Config, dt: Real, pair: PairKind) -> Option<Real> {
        self.stats.casts += 1;
        let model = self.model;
        let sh = &model.shapes;
        let (m1, g1, m2, g2): (NonlinearRigidMotion, &dyn Shape, NonlinearRigidMotion, &dyn Shape) = match pair {
            PairKind::Obstacle { body, obstacle } => {
                (self.body_motion(a, b, dt, body), &sh.bodies[body], self.obstacle_motion(obstacle, dt), &sh.obstacles[obstacle])
            }
            PairKind::SelfPair { a: ka, b: kb } => {
                (self.body_motion(a, b, dt, ka), &sh.bodies[ka], self.body_motion(a, b, dt, kb), &sh.bodies[kb])
            }
        };
        match cast_shapes_nonlinear(&m1, g1, &m2, g2, 0.0, dt, true) {
            Ok(Some(hit)) if hit.time_of_impact.is_finite() && (0.0..=dt).contains(&hit.time_of_impact) => {
                self.stats.cast_hits += 1;
                if !matches!(hit.status, ShapeCastStatus::Converged) {
                    self.stats.cast_hits_not_converged += 1;
                }
                Some(hit.time_of_impact)
            }
            _ => None,
        }
    }
}
