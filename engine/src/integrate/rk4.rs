//! Classical fixed-step RK4, steps shortened to land on samples and switches.

use super::ode_model::{InitialCondition, OdeModel};
use super::recorder::{Recorder, Segment, TIME_EPS};
use crate::math::Real;
use crate::run::{RunStats, SimulationError};

pub(super) fn run<M: OdeModel + ?Sized>(
    m: &M,
    ic: &InitialCondition,
    segs: &[Segment],
    dt: Real,
    rec: &mut Recorder<M>,
) -> Result<(RunStats, InitialCondition), SimulationError> {
    let n = m.state_len();
    let mut x = ic.x.clone();
    let mut modes = ic.modes.clone();
    let mut ws = m.workspace();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut stats = RunStats::default();
    let mut t = ic.t;
    for &(t_end, switch, last) in segs {
        if let Some(pair) = switch {
            modes.switch_to(pair, &m.joint_angles(&x));
        }
        loop {
            while rec.due(t, true).is_some() && rec.due(t_end, last).is_some() {
                let s = rec.next_time().unwrap();
                rec.record(s, &x, &modes)?;
            }
            if t >= t_end - TIME_EPS {
                break;
            }
            // Land on the next sample or the segment's end, whichever comes first.
            let target = rec.next_time().map_or(t_end, |s| s.min(t_end));
            let h = dt.min(target - t);
            let target_hit = (target - t - h).abs() < TIME_EPS;
            m.rhs(t, &x, &modes, &mut ws, &mut k1);
            axpy(&mut tmp, &x, 0.5 * h, &k1);
            m.rhs(t + 0.5 * h, &tmp, &modes, &mut ws, &mut k2);
            axpy(&mut tmp, &x, 0.5 * h, &k2);
            m.rhs(t + 0.5 * h, &tmp, &modes, &mut ws, &mut k3);
            axpy(&mut tmp, &x, h, &k3);
            m.rhs(t + h, &tmp, &modes, &mut ws, &mut k4);
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t = if target_hit { target } else { t + h };
            stats.steps += 1;
            stats.rhs_evals += 4;
            m.check_state(t, &x)?;
        }
        t = t_end;
    }
    Ok((stats, InitialCondition { t, x, modes }))
}

/// out = x + a y.
fn axpy(out: &mut [Real], x: &[Real], a: Real, y: &[Real]) {
    for i in 0..out.len() {
        out[i] = x[i] + a * y[i];
    }
}
