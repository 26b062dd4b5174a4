//! The audit engine of one model: the kinematics workspace, the reach bounds behind the
//! displacement certificate, and the signed clearance of a pair at a configuration and time.

use std::sync::atomic::{AtomicBool, Ordering};

use parry2d_f64::math::Pose;
use space_robot::Model;
use space_robot::math::Real;
use space_robot::robot::Kinematics;

use crate::motion::{Config, wrap};
use crate::pairs::PairKind;
use crate::report::ContinuousStats;
use crate::settings::AuditSettings;

/// Shapes, workspaces and reach bounds of one model; counts its own work.
pub(crate) struct Auditor<'a> {
    pub model: &'a Model,
    pub kin: Kinematics,
    /// Scratch configuration of [`Auditor::clearance_at`].
    scratch: Config,
    /// ρ_k: bound on the distance of a point of body k from the base CM.
    rho_base: Vec<Real>,
    /// ρ_{jk}: bound on the distance of a point of link k from joint j (`[k][j-1]`).
    rho_joint: Vec<Vec<Real>>,
    /// The largest ρ_k, m.
    reach: Real,
    /// P_k: the length of links 1..k, m (P_0 = 0).
    prefix: Vec<Real>,
    /// The farthest point from the origin of an obstacle that stays where it is, m.
    static_far: Real,
    pub settings: AuditSettings,
    pub stats: ContinuousStats,
    /// Time of the configuration in `kin`, s: where the obstacles are.
    t: Real,
    /// The poses at `kin` and `t` of the bodies, then of the obstacles, each computed when
    /// first asked for ([`Auditor::pose`]).
    poses: Vec<Option<Pose>>,
    /// The time of the sample in `kin`, when it holds a sample's configuration
    /// ([`Auditor::set_sample`]); `None` after any other [`Auditor::set`].
    sample_at: Option<Real>,
    /// (t0, t1) of the interval under a between-sample check.
    pub span: (Real, Real),
    /// Bound on the speed of any point of obstacle i, m/s (0 for a static one).
    obstacle_speed: Vec<Real>,
    /// Evaluations left to the between-sample search, obstacle pairs and self pairs
    /// ([`AuditSettings::max_search_evaluations`]).
    search_left: [u64; 2],
    /// Set by the caller to stop the audit (Ctrl-C in Python): the search ends at its next
    /// evaluation and the audit fails with [`crate::AuditError::Cancelled`].
    pub stop: Option<&'a AtomicBool>,
}

impl<'a> Auditor<'a> {
    pub fn new(model: &'a Model, settings: AuditSettings) -> Self {
        let r = &model.robot;
        let n = r.n;
        let half_diag = 0.5 * (r.base_size[0].powi(2) + r.base_size[1].powi(2)).sqrt();
        let mut rho_base = vec![half_diag];
        let mut rho_joint = vec![Vec::new()];
        for k in 1..=n {
            let to_k: Real = r.length[..k].iter().sum();
            rho_base.push(r.joint1_offset + to_k + 0.5 * r.link_width);
            rho_joint.push((1..=k).map(|j| r.length[j - 1..k].iter().sum::<Real>() + 0.5 * r.link_width).collect());
        }
        let obstacle_speed: Vec<Real> = model.obstacles.iter().map(|o| o.motion.max_point_speed(o.radius())).collect();
        Self {
            model,
            reach: rho_base.iter().copied().fold(0.0, Real::max),
            static_far: (0..model.obstacles.len())
                .filter(|&i| obstacle_speed[i] == 0.0)
                .map(|i| model.shapes.obstacle_motions[i].center_at(0.0).norm() + model.shapes.obstacle_radii[i])
                .fold(0.0, Real::max),
            prefix: std::iter::once(0.0)
                .chain(r.length.iter().scan(0.0, |p, l| {
                    *p += l;
                    Some(*p)
                }))
                .collect(),
            kin: Kinematics::new(n),
            scratch: Config::zeros(n),
            rho_base,
            rho_joint,
            settings,
            stats: ContinuousStats::default(),
            t: 0.0,
            poses: vec![None; n + 1 + model.obstacles.len()],
            sample_at: None,
            span: (0.0, 0.0),
            obstacle_speed,
            search_left: [settings.max_search_evaluations; 2],
            stop: None,
        }
    }

    /// Whether the caller asked the audit to stop.
    pub fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// The robot at configuration c and the obstacles at time t. With
    /// [`Auditor::set_kinematics`], the only way `kin` changes, so that the pose cache and
    /// [`Auditor::set_sample`] stay true.
    pub fn set(&mut self, c: &Config, t: Real) {
        self.kin.update(&self.model.robot, c.base, c.phi, &c.q);
        self.t = t;
        self.poses.fill(None);
        self.sample_at = None;
    }

    /// [`Auditor::set`] from the robot's kinematics already computed, at time t.
    pub fn set_kinematics(&mut self, kin: &Kinematics, t: Real) {
        self.kin.copy_from(kin);
        self.t = t;
        self.poses.fill(None);
        self.sample_at = None;
    }

    /// [`Auditor::set`] to the sample at time t (sample times increase, so t names it), unless
    /// `kin` already holds it.
    pub fn set_sample(&mut self, c: &Config, t: Real) {
        if self.sample_at != Some(t) {
            self.set(c, t);
            self.sample_at = Some(t);
        }
    }

    /// Pose `i` at the configuration and time last [`Auditor::set`]: body i for i ≤ n,
    /// obstacle i − n − 1 past it.
    fn pose(&mut self, i: usize) -> Pose {
        let n_body = self.model.robot.n + 1;
        let sh = &self.model.shapes;
        let (kin, t) = (&self.kin, self.t);
        *self.poses[i].get_or_insert_with(|| if i < n_body { sh.body_pose(kin, i) } else { sh.obstacle_pose(i - n_body, t) })
    }

    /// The signed clearance of `pair` at the configuration and time last [`Auditor::set`], m.
    pub fn clearance(&mut self, pair: PairKind) -> Real {
        self.stats.distance_evals += 1;
        match pair {
            PairKind::Obstacle { body, obstacle } => {
                let (b, o) = (self.pose(body), self.pose(self.model.robot.n + 1 + obstacle));
                self.model.shapes.posed_body_clearance(&b, body, &o, obstacle)
            }
            PairKind::SelfPair { a, b } => {
                let (pa, pb) = (self.pose(a), self.pose(b));
                self.model.shapes.posed_body_body_clearance(&pa, a, &pb, b)
            }
        }
    }

    /// A lower bound on [`Auditor::clearance`] of `pair`, without the exact distance, m.
    pub fn bound(&self, pair: PairKind) -> Real {
        let sh = &self.model.shapes;
        match pair {
            PairKind::Obstacle { body, obstacle } => {
                sh.body_clearance_bound(&self.kin, body, obstacle, sh.obstacle_motions[obstacle].center_at(self.t))
            }
            PairKind::SelfPair { a, b } => sh.body_body_clearance_bound(&self.kin, a, b),
        }
    }

    /// The size of the coordinates at configuration c and time t, m: the base's distance from
    /// the origin, the robot's reach and the farthest point of an obstacle.
    pub fn scale(&self, c: &Config, t: Real) -> Real {
        let sh = &self.model.shapes;
        let far = |i: usize| sh.obstacle_motions[i].center_at(t).norm() + sh.obstacle_radii[i];
        let moving = (0..sh.obstacle_motions.len()).filter(|&i| self.obstacle_speed[i] > 0.0);
        c.base.norm() + self.reach + moving.map(far).fold(self.static_far, Real::max)
    }

    /// Clearance of `pair` at fraction s of [`Auditor::span`] between configurations a and b.
    pub fn clearance_at(&mut self, a: &Config, b: &Config, s: Real, pair: PairKind) -> Real {
        let mut c = std::mem::replace(&mut self.scratch, Config::zeros(0));
        a.lerp_into(b, s, &mut c);
        let (t0, t1) = self.span;
        self.set(&c, t0 + s * (t1 - t0));
        self.scratch = c;
        self.clearance(pair)
    }

    /// Per body k, the max displacement of any point from a to b under linear interpolation,
    /// into `d`: D_k = |Δbase| + |Δφ| ρ_k + Σ_{j ≤ k} |Δq_j| ρ_{jk}; and the same *relative to
    /// the base* into `d_base`: Σ_{j ≤ k} |Δq_j| ρ_{jk} (0 for the base). A self pair's
    /// clearance does not change when the whole robot moves rigidly, so its bound is taken in
    /// the base's frame: a base that jumps far between samples does not make the search of a
    /// self pair longer. `turns` is scratch for the joints' |Δq_j|.
    pub fn displacements(&self, a: &Config, b: &Config, turns: &mut Vec<Real>, d: &mut [Real], d_base: &mut [Real]) {
        turns.clear();
        turns.extend(a.q.iter().zip(&b.q).map(|(qa, qb)| wrap(qb - qa).abs()));
        let (moved, turned) = ((b.base - a.base).norm(), wrap(b.phi - a.phi).abs());
        for k in 0..d.len() {
            let mut dk = moved + turned * self.rho_base[k];
            for j in 1..=k {
                dk += turns[j - 1] * self.rho_joint[k][j - 1];
            }
            d[k] = dk;
            d_base[k] = (1..=k).map(|j| turns[j - 1] * self.rho_joint[k][j - 1]).sum();
        }
    }

    /// Per body k, T_k = Σ_{j ≤ k} |Δq_j| (rad) into `turn_sum` and U_k = Σ_{j ≤ k} |Δq_j| P_{j−1}
    /// (rad m) into `moment_sum`, from the joints' turns of an interval
    /// ([`Auditor::displacements`]): what [`Auditor::pair_reach`] needs.
    pub fn turn_sums(&self, turns: &[Real], turn_sum: &mut [Real], moment_sum: &mut [Real]) {
        (turn_sum[0], moment_sum[0]) = (0.0, 0.0);
        for k in 1..turn_sum.len() {
            turn_sum[k] = turn_sum[k - 1] + turns[k - 1];
            moment_sum[k] = moment_sum[k - 1] + turns[k - 1] * self.prefix[k - 1];
        }
    }

    /// Bound on how much `pair`'s clearance changes over an interval of `dt` with per-body
    /// displacements `d` and turn sums `turn_sum`, `moment_sum` ([`Auditor::turn_sums`]), m.
    /// An obstacle pair's is [`Auditor::pair_displacement`]'s. A self pair's is the motion of
    /// link b relative to body a, which only the joints between them move:
    /// Σ_{a < j ≤ b} |Δq_j| ρ_{jb} = (P_b + w/2)(T_b − T_a) − (U_b − U_a), since
    /// ρ_{jb} = P_b − P_{j−1} + w/2. Joints that turn elsewhere in the arm do not count.
    pub fn pair_reach(&self, d: &[Real], turn_sum: &[Real], moment_sum: &[Real], pair: PairKind, dt: Real) -> Real {
        match pair {
            PairKind::Obstacle { .. } => self.pair_displacement(d, d, pair, dt),
            PairKind::SelfPair { a, b } => {
                let lever = self.prefix[b] + 0.5 * self.model.robot.link_width;
                (lever * (turn_sum[b] - turn_sum[a]) - (moment_sum[b] - moment_sum[a])).max(0.0)
            }
        }
    }

    /// Max displacement of any point of either shape of `pair` over an interval of `dt`,
    /// from the per-body bounds `d` and `d_base` ([`Auditor::displacements`]) and, for an
    /// obstacle, its point-speed bound × dt.
    /// Every part shrinks in proportion on any sub-interval (the robot's coordinates move
    /// linearly in time, the obstacle's speed bound holds at every time), which the search's
    /// certificate relies on.
    pub fn pair_displacement(&self, d: &[Real], d_base: &[Real], pair: PairKind, dt: Real) -> Real {
        match pair {
            PairKind::Obstacle { body, obstacle } => d[body] + self.obstacle_speed[obstacle] * dt,
            PairKind::SelfPair { a, b } => d_base[a] + d_base[b],
        }
    }

    /// Takes up to `want` evaluations from the search budget of `pair`'s kind; the number
    /// granted.
    pub fn take_budget(&mut self, pair: PairKind, want: u64) -> u64 {
        let k = kind_index(pair);
        let granted = want.min(self.search_left[k]);
        self.search_left[k] -= granted;
        granted
    }

    /// Notes that the search budget stopped a search in the current interval (the first
    /// time is reported).
    pub fn note_budget_spent(&mut self) {
        self.stats.search_budget_spent_at.get_or_insert(self.span.0);
    }

    /// Pays `cost` evaluations whole from the budget of `pair`'s kind, or nothing (noting
    /// the budget spent); whether it paid. For the fixed-cost parts: a cast, a refinement.
    pub fn pay(&mut self, pair: PairKind, cost: u64) -> bool {
        let granted = self.take_budget(pair, cost);
        if granted < cost {
            self.return_budget(pair, granted);
            self.note_budget_spent();
        }
        granted == cost
    }

    /// Gives back evaluations granted by [`Auditor::take_budget`] and not spent.
    pub fn return_budget(&mut self, pair: PairKind, unspent: u64) {
        self.search_left[kind_index(pair)] += unspent;
    }
}

/// 0 for obstacle pairs, 1 for self pairs: each kind has its own search budget, so that the
/// audit is the same whether the two kinds run on one thread or two.
fn kind_index(pair: PairKind) -> usize {
    match pair {
        PairKind::Obstacle { .. } => 0,
        PairKind::SelfPair { .. } => 1,
    }
}
