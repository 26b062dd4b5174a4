//! The scenario's physical time scales, each named by its scenario key: what a run that is
//! too stiff for its integrator, or that blows up, is blamed on in its error message.
//!
//! Each time scale is a gain against the smallest inertia it acts on, at the initial
//! configuration: a lock against the smallest effective joint inertia 1/λ_max((M⁻¹)_θθ)
//! (base free, every joint free), the tip PID against the tip's smallest effective mass over
//! every pair ([`tip_effective_mass_in`]), a pad against the smallest reduced mass of the two
//! bodies it joins. They are estimates for a message, not a certified spectrum.

use crate::integrate::sci;
use crate::math::Real;
use crate::model::Model;
use crate::robot::{Kinematics, mass_matrix, tip_effective_mass_in};

/// One element's time scale.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeScale {
    /// The scenario key of the gain, e.g. `lock.kd`.
    pub key: &'static str,
    /// Its value.
    pub value: Real,
    /// Its unit.
    pub unit: &'static str,
    /// The time scale, s.
    pub seconds: Real,
    /// How it is formed, e.g. `I/K_D`.
    pub formula: &'static str,
    /// What it acts on, e.g. `the smallest effective joint inertia 0.46 kg m²`.
    pub on: String,
}

impl std::fmt::Display for TimeScale {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} {} ({} = {} s against {})", self.key, sci(self.value), self.unit, self.formula, four(self.seconds), self.on)
    }
}

/// `v` to four significant digits, in plain notation from 1e-3 to 1e4.
fn four(v: Real) -> String {
    if (1e-3..1e4).contains(&v.abs()) {
        format!("{}", format!("{v:.3e}").parse::<Real>().unwrap_or(v))
    } else {
        sci(format!("{v:.3e}").parse().unwrap_or(v))
    }
}

/// A spring's time scale √(inertia/K) (`damper`: a damper's inertia/D); none for a zero
/// gain.
fn scale(key: &'static str, gain: Real, unit: &'static str, inertia: Real, on: &str, damper: bool) -> Option<TimeScale> {
    let (seconds, formula) = if damper { (inertia / gain, "inertia/D") } else { ((inertia / gain).sqrt(), "√(inertia/K)") };
    (gain > 0.0).then(|| TimeScale { key, value: gain, unit, seconds, formula, on: on.to_string() })
}

/// The locks', the joint damping's and the tip PID's time scales: every model has them.
pub fn controller_time_scales(m: &Model) -> Vec<TimeScale> {
    let robot = &m.robot;
    let mut kin = Kinematics::new(robot.n);
    kin.update(robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
    let mm = mass_matrix(robot, &kin);
    let mut out = Vec::new();
    if let Some(inv) = mm.clone().try_inverse() {
        let joints = inv.view((3, 3), (robot.n, robot.n)).clone_owned();
        let largest = joints.symmetric_eigenvalues().max();
        if largest > 0.0 {
            let inertia = 1.0 / largest;
            let on = format!("the smallest effective joint inertia {} kg m²", four(inertia));
            let lock = m.controller.lock;
            out.extend(scale("lock.kp", lock.kp, "N m/rad", inertia, &on, false));
            out.extend(scale("lock.kd", lock.kd, "N m s/rad", inertia, &on, true));
            out.extend(scale("links.joint_damping", robot.joint_damping, "N m s/rad", inertia, &on, true));
        }
    }
    let n = robot.n;
    let tip_mass =
        (1..=n).flat_map(|a| (a + 1..=n).map(move |b| [a, b])).map(|p| tip_effective_mass_in(&mm, &kin, p)).fold(Real::INFINITY, Real::min);
    if tip_mass.is_finite() && tip_mass > 0.0 {
        let on = format!("the tip's smallest effective mass {} kg", four(tip_mass));
        let pid = m.controller.pid;
        out.extend(scale("tip_pid.kp", pid.kp, "N/m", tip_mass, &on, false));
        out.extend(scale("tip_pid.kd", pid.kd, "N s/m", tip_mass, &on, true));
    }
    out
}

/// The bond graph's pads: against the smallest reduced mass of two bodies a pad joins.
pub fn pad_time_scales(m: &Model) -> Vec<TimeScale> {
    let r = &m.robot;
    let mu = (1..=r.n).map(|j| r.body_mass(j - 1) * r.body_mass(j) / (r.body_mass(j - 1) + r.body_mass(j))).fold(Real::INFINITY, Real::min);
    let p = &m.scenario.pads;
    let on = format!("the smallest reduced mass of two padded bodies {} kg", four(mu));
    scale("pads.stiffness", p.stiffness, "N/m", mu, &on, false)
        .into_iter()
        .chain(scale("pads.damping", p.damping, "N s/m", mu, &on, true))
        .collect()
}

/// The shortest of `scales`.
pub fn fastest(scales: Vec<TimeScale>) -> Option<TimeScale> {
    scales.into_iter().filter(|s| s.seconds.is_finite()).min_by(|a, b| a.seconds.total_cmp(&b.seconds))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    #[test]
    fn the_stiffest_gain_is_the_one_raised() {
        let mut s = Scenario::paper();
        let paper = fastest(controller_time_scales(&Model::new(&s))).unwrap();
        // The paper's fastest is a lock's damping; a thousandfold tip damping overtakes it.
        assert_eq!(paper.key, "lock.kd", "{paper}");
        s.tip_pid.kd = 1e6;
        let f = fastest(controller_time_scales(&Model::new(&s))).unwrap();
        assert_eq!(f.key, "tip_pid.kd", "{f}");
        assert!(f.seconds < paper.seconds);
        assert_eq!(four(1.616603505), "1.617");
        assert_eq!(four(1.369463103e-13), "1.369e-13");
        s.pads.damping = 1e12;
        assert_eq!(fastest(pad_time_scales(&Model::new(&s))).unwrap().key, "pads.damping");
    }
}
