//! Physical validation of a parsed scenario (SPEC §9). Each check names its key and value.

use crate::error::ScenarioError;
use crate::kinematics::Kinematics;
use crate::math::{Real, Vec2, cross};
use crate::robot::Robot;
use crate::scenario::{MAX_START_OFFSET, Scenario};

type Result = std::result::Result<(), ScenarioError>;

fn positive(key: &str, v: Real) -> Result {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(ScenarioError::invalid(key, v, "must be a finite number > 0")) }
}

fn non_negative(key: &str, v: Real) -> Result {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(ScenarioError::invalid(key, v, "must be a finite number >= 0")) }
}

fn finite(key: &str, v: &[Real]) -> Result {
    if v.iter().all(|x| x.is_finite()) { Ok(()) } else { Err(ScenarioError::invalid(key, v, "must be finite")) }
}

fn each_positive(key: &str, v: &[Real]) -> Result {
    v.iter().enumerate().try_for_each(|(i, &x)| positive(&format!("{key}[{i}]"), x))
}

fn per_link(key: &str, v: &[Real], n: usize) -> Result {
    if v.len() == n {
        Ok(())
    } else {
        Err(ScenarioError::invalid(key, v, format!("has {} entries; needs one per link ({n}, from links.length)", v.len())))
    }
}

/// Checks every value of `s`.
pub fn validate(s: &Scenario) -> Result {
    positive("duration", s.duration)?;
    positive("sample_interval", s.sample_interval)?;
    let ratio = s.duration / s.sample_interval;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) {
        return Err(ScenarioError::invalid(
            "duration",
            s.duration,
            format!("must be a whole number of sample_interval ({})", s.sample_interval),
        ));
    }

    let b = &s.base;
    positive("base.mass", b.mass)?;
    positive("base.inertia", b.inertia)?;
    each_positive("base.size", &b.size)?;
    finite("base.position", &b.position)?;
    finite("base.angle", &[b.angle])?;
    non_negative("base.joint1_offset", b.joint1_offset)?;

    let l = &s.links;
    let n = l.length.len();
    if n < 2 {
        return Err(ScenarioError::invalid("links.length", &l.length, "needs at least 2 links"));
    }
    each_positive("links.length", &l.length)?;
    per_link("links.mass", &l.mass, n)?;
    each_positive("links.mass", &l.mass)?;
    per_link("links.inertia", &l.inertia, n)?;
    each_positive("links.inertia", &l.inertia)?;
    positive("links.width", l.width)?;
    per_link("links.initial_angles", &l.initial_angles, n)?;
    finite("links.initial_angles", &l.initial_angles)?;
    non_negative("links.joint_damping", l.joint_damping)?;

    positive("lock.kp", s.lock.kp)?;
    non_negative("lock.kd", s.lock.kd)?;
    positive("tip_pid.kp", s.tip_pid.kp)?;
    non_negative("tip_pid.ki", s.tip_pid.ki)?;
    non_negative("tip_pid.kd", s.tip_pid.kd)?;
    positive("pads.stiffness", s.pads.stiffness)?;
    non_negative("pads.damping", s.pads.damping)?;

    validate_trajectory(s)?;
    validate_obstacles(s)?;
    validate_stages(s, n)
}

fn validate_trajectory(s: &Scenario) -> Result {
    let tr = &s.trajectory;
    if tr.kind != "bezier3" {
        return Err(ScenarioError::invalid("trajectory.kind", &tr.kind, "the only kind is \"bezier3\""));
    }
    if tr.control_points.len() != 4 {
        return Err(ScenarioError::invalid(
            "trajectory.control_points",
            &tr.control_points,
            format!("a cubic Bézier needs 4 control points, not {}", tr.control_points.len()),
        ));
    }
    finite("trajectory.control_points", &tr.control_points.concat())?;
    positive("trajectory.travel_time", tr.travel_time)?;

    let robot = Robot::from_scenario(s);
    let mut kin = Kinematics::new(robot.n);
    kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
    let reference = crate::controller::Controller::from_scenario(s).reference;
    let start = reference.position(0.0);
    let offset = (start - kin.tip()).norm();
    if offset > MAX_START_OFFSET {
        return Err(ScenarioError::invalid(
            "trajectory.control_points[0]",
            tr.control_points[0],
            format!("is {offset:.3} m from the initial tip ({:.4}, {:.4}); the limit is {MAX_START_OFFSET} m", kin.tip().x, kin.tip().y),
        ));
    }
    // The base moves little (it is much heavier than the arm), so reach is judged from the
    // initial joint 1; a path point beyond the sum of the link lengths cannot be reached.
    let j1 = kin.joint(1);
    for k in 0..=200 {
        let t = tr.travel_time * k as Real / 200.0;
        let p = reference.position(t);
        if (p - j1).norm() > robot.reach() {
            return Err(ScenarioError::invalid(
                "trajectory.control_points",
                &tr.control_points,
                format!(
                    "the path reaches ({:.3}, {:.3}) at t = {t:.2} s, {:.3} m from joint 1, beyond the arm's reach of {:.3} m",
                    p.x,
                    p.y,
                    (p - j1).norm(),
                    robot.reach()
                ),
            ));
        }
    }
    Ok(())
}

fn validate_obstacles(s: &Scenario) -> Result {
    for (i, o) in s.obstacles.iter().enumerate() {
        let key = |k: &str| format!("obstacles[{i}].{k}");
        if o.name.trim().is_empty() {
            return Err(ScenarioError::invalid(key("name"), &o.name, "must not be empty"));
        }
        if s.obstacles[..i].iter().any(|p| p.name == o.name) {
            return Err(ScenarioError::invalid(key("name"), &o.name, "is used by an earlier obstacle"));
        }
        finite(&key("center"), &o.center)?;
        positive(&key("barrier_radius"), o.barrier_radius)?;
        match (&o.polygon, &o.vertices) {
            (Some(p), None) => {
                if p.sides < 3 {
                    return Err(ScenarioError::invalid(key("polygon.sides"), p.sides, "a polygon needs at least 3 sides"));
                }
                positive(&key("polygon.side"), p.side)?;
                finite(&key("polygon.rotation"), &[p.rotation])?;
            }
            (None, Some(v)) => check_convex_ccw(&key("vertices"), v)?,
            (Some(_), Some(_)) => {
                return Err(ScenarioError::invalid(key("polygon"), "polygon and vertices", "give one or the other, not both"));
            }
            (None, None) => {
                return Err(ScenarioError::invalid(
                    key("polygon"),
                    "nothing",
                    "give either polygon = { sides, side, rotation } or vertices = [[x, y], ...]",
                ));
            }
        }
    }
    Ok(())
}

fn check_convex_ccw(key: &str, v: &[[Real; 2]]) -> Result {
    if v.len() < 3 {
        return Err(ScenarioError::invalid(key, v, "a polygon needs at least 3 vertices"));
    }
    finite(key, &v.concat())?;
    let p: Vec<Vec2> = v.iter().map(|a| Vec2::new(a[0], a[1])).collect();
    for k in 0..p.len() {
        let (a, b, c) = (p[k], p[(k + 1) % p.len()], p[(k + 2) % p.len()]);
        if cross(b - a, c - b) <= 0.0 {
            return Err(ScenarioError::invalid(
                key,
                v,
                format!("must be counter-clockwise and strictly convex (turn at vertex {} is not to the left)", (k + 1) % p.len()),
            ));
        }
    }
    Ok(())
}

fn validate_stages(s: &Scenario, n: usize) -> Result {
    if s.stages.is_empty() {
        return Err(ScenarioError::invalid("stages", "[]", "needs at least one stage"));
    }
    for (i, st) in s.stages.iter().enumerate() {
        let key = |k: &str| format!("stages[{i}].{k}");
        if st.name.trim().is_empty() || st.name == "all" {
            return Err(ScenarioError::invalid(key("name"), &st.name, "must be a non-empty name other than \"all\""));
        }
        if s.stages[..i].iter().any(|p| p.name == st.name) {
            return Err(ScenarioError::invalid(key("name"), &st.name, "is used by an earlier stage"));
        }
        if let Some(sp) = &st.strategy {
            if !st.is_auto() {
                return Err(ScenarioError::invalid(key("strategy"), "a table", "only a stage with schedule = \"auto\" takes a strategy"));
            }
            validate_strategy(s, &key, sp, n)?;
            continue;
        }
        let Some(first) = st.schedule.first() else {
            return Err(ScenarioError::invalid(key("schedule"), "auto", "schedule = \"auto\" needs a strategy table ([stages.strategy])"));
        };
        if first.time != 0.0 {
            return Err(ScenarioError::invalid(key("schedule[0].time"), first.time, "the first entry must be at time 0"));
        }
        for (k, sw) in st.schedule.iter().enumerate() {
            let [a, b] = sw.active;
            if a == b || !(1..=n).contains(&a) || !(1..=n).contains(&b) {
                return Err(ScenarioError::invalid(
                    key(&format!("schedule[{k}].active")),
                    sw.active,
                    format!("must be two distinct joints in 1..{n}"),
                ));
            }
            if !sw.time.is_finite() || sw.time >= s.duration {
                return Err(ScenarioError::invalid(
                    key(&format!("schedule[{k}].time")),
                    sw.time,
                    format!("must lie in [0, duration = {})", s.duration),
                ));
            }
            if k > 0 && sw.time <= st.schedule[k - 1].time {
                return Err(ScenarioError::invalid(
                    key(&format!("schedule[{k}].time")),
                    sw.time,
                    format!("times must increase strictly (the entry before is at {})", st.schedule[k - 1].time),
                ));
            }
        }
    }
    Ok(())
}

fn validate_strategy(s: &Scenario, key: &dyn Fn(&str) -> String, sp: &crate::scenario::StrategyParams, n: usize) -> Result {
    let [a, b] = sp.initial;
    if a == b || !(1..=n).contains(&a) || !(1..=n).contains(&b) {
        return Err(ScenarioError::invalid(key("strategy.initial"), sp.initial, format!("must be two distinct joints in 1..{n}")));
    }
    positive(&key("strategy.threshold"), sp.threshold)?;
    positive(&key("strategy.horizon"), sp.horizon)?;
    positive(&key("strategy.check_interval"), sp.check_interval)?;
    positive(&key("strategy.max_tracking_error"), sp.max_tracking_error)?;
    non_negative(&key("strategy.min_dwell"), sp.min_dwell)?;
    let r = sp.check_interval / s.sample_interval;
    if (r - r.round()).abs() > 1e-9 * r.max(1.0) || r.round() < 1.0 {
        return Err(ScenarioError::invalid(
            key("strategy.check_interval"),
            sp.check_interval,
            format!("must be a whole number of sample_interval ({})", s.sample_interval),
        ));
    }
    Ok(())
}
