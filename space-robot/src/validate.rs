//! Physical validation of a parsed scenario. Each check names its key and value; every
//! bound is a documented constant or budget of [`crate::scenario`].

use crate::error::ScenarioError;
use crate::math::{Real, Vec2, cross};
use crate::obstacles::{Obstacle, ShapeError};
use crate::robot::Kinematics;
use crate::robot::Robot;
use crate::scenario::*;
use crate::scenario::{MAX_START_OFFSET, MotionParams, ObstacleParams, Scenario, StageSchedule, StrategyParams};

type Result = std::result::Result<(), ScenarioError>;

/// `lo ≤ v ≤ hi`, finite.
fn in_range(key: &str, v: Real, lo: Real, hi: Real, unit: &str) -> Result {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        let bound = |x: Real| if x == 0.0 { "0".to_string() } else { format!("{x:e}") };
        Err(ScenarioError::invalid(key, v, format!("must be a finite number in [{}, {}] {unit}", bound(lo), bound(hi))))
    }
}

fn positive(key: &str, v: Real, hi: Real, unit: &str) -> Result {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(ScenarioError::invalid(key, v, format!("must be a finite number > 0 and at most {hi:e} {unit}")))
    }
}

fn non_negative(key: &str, v: Real, hi: Real, unit: &str) -> Result {
    in_range(key, v, 0.0, hi, unit)
}

fn size(key: &str, v: Real) -> Result {
    in_range(key, v, MIN_SIZE, MAX_SIZE, "m")
}

fn position(key: &str, p: &[Real]) -> Result {
    p.iter().enumerate().try_for_each(|(i, &x)| in_range(&format!("{key}[{i}]"), x, -MAX_POSITION, MAX_POSITION, "m"))
}

fn angle(key: &str, v: Real) -> Result {
    in_range(key, v, -MAX_ANGLE_DEG, MAX_ANGLE_DEG, "deg")
}

fn each(key: &str, v: &[Real], check: impl Fn(&str, Real) -> Result) -> Result {
    v.iter().enumerate().try_for_each(|(i, &x)| check(&format!("{key}[{i}]"), x))
}

fn per_link(key: &str, v: &[Real], n: usize) -> Result {
    if v.len() == n {
        Ok(())
    } else {
        Err(ScenarioError::invalid(key, v, format!("has {} entries; needs one per link ({n}, from links.length)", v.len())))
    }
}

fn name(key: &str, v: &str) -> Result {
    if v.trim().is_empty() {
        return Err(ScenarioError::invalid(key, v, "must not be empty"));
    }
    if v.chars().count() > MAX_NAME_CHARS {
        return Err(ScenarioError::invalid(key, v, format!("is longer than {MAX_NAME_CHARS} characters")));
    }
    if v.chars().any(char::is_control) {
        return Err(ScenarioError::invalid(key, v, "must not contain control characters"));
    }
    Ok(())
}

/// Checks a simulated time `d` (s) given as `key` (the scenario's `duration`, or a study's
/// flag such as `--convergence`): finite, in (0, `max`], a whole number of at least
/// [`MIN_SAMPLE_INTERVALS`] sample intervals, within the `samples` budget.
pub fn check_duration(key: &str, d: Real, sample_interval: Real, max: Real, limits: &Limits) -> Result {
    positive(key, d, max, "s")?;
    let ratio = d / sample_interval;
    if (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) {
        return Err(ScenarioError::invalid(key, d, format!("must be a whole number of sample_interval ({sample_interval} s)")));
    }
    if ratio.round() < MIN_SAMPLE_INTERVALS as Real {
        return Err(ScenarioError::invalid(
            key,
            d,
            format!("must span at least {MIN_SAMPLE_INTERVALS} sample intervals of {sample_interval} s"),
        ));
    }
    if ratio.round() + 1.0 > limits.max_samples as Real {
        return Err(ScenarioError::invalid(
            key,
            d,
            format!(
                "gives {:.0} samples of {sample_interval} s, over the limit of {} (raise it with --limit samples=N)",
                ratio.round() + 1.0,
                limits.max_samples
            ),
        ));
    }
    Ok(())
}

/// Checks every value of `s` against physical sense and `limits`.
pub fn validate(s: &Scenario, limits: &Limits) -> Result {
    name("name", &s.name)?;
    in_range("sample_interval", s.sample_interval, MIN_SAMPLE_INTERVAL, MAX_SAMPLE_INTERVAL, "s")?;
    check_duration("duration", s.duration, s.sample_interval, MAX_TIME, limits)?;

    let b = &s.base;
    in_range("base.mass", b.mass, MASS_RANGE.0, MASS_RANGE.1, "kg")?;
    in_range("base.inertia", b.inertia, INERTIA_RANGE.0, INERTIA_RANGE.1, "kg m²")?;
    each("base.size", &b.size, size)?;
    position("base.position", &b.position)?;
    angle("base.angle", b.angle)?;
    non_negative("base.joint1_offset", b.joint1_offset, MAX_SIZE, "m")?;

    let l = &s.links;
    let n = l.length.len();
    if n < 2 {
        return Err(ScenarioError::invalid("links.length", &l.length, "needs at least 2 links"));
    }
    if n > limits.max_links {
        return Err(ScenarioError::invalid(
            "links.length",
            format!("{n} entries"),
            format!("over the limit of {} links (raise it with --limit links=N)", limits.max_links),
        ));
    }
    each("links.length", &l.length, size)?;
    per_link("links.mass", &l.mass, n)?;
    each("links.mass", &l.mass, |k, v| in_range(k, v, MASS_RANGE.0, MASS_RANGE.1, "kg"))?;
    per_link("links.inertia", &l.inertia, n)?;
    each("links.inertia", &l.inertia, |k, v| in_range(k, v, INERTIA_RANGE.0, INERTIA_RANGE.1, "kg m²"))?;
    size("links.width", l.width)?;
    per_link("links.initial_angles", &l.initial_angles, n)?;
    each("links.initial_angles", &l.initial_angles, angle)?;
    non_negative("links.joint_damping", l.joint_damping, MAX_GAIN, "N m s/rad")?;

    positive("lock.kp", s.lock.kp, MAX_GAIN, "N m/rad")?;
    non_negative("lock.kd", s.lock.kd, MAX_GAIN, "N m s/rad")?;
    positive("tip_pid.kp", s.tip_pid.kp, MAX_GAIN, "N/m")?;
    non_negative("tip_pid.ki", s.tip_pid.ki, MAX_GAIN, "N/(m s)")?;
    non_negative("tip_pid.kd", s.tip_pid.kd, MAX_GAIN, "N s/m")?;
    positive("pads.stiffness", s.pads.stiffness, MAX_GAIN, "N/m")?;
    non_negative("pads.damping", s.pads.damping, MAX_GAIN, "N s/m")?;

    validate_trajectory(s)?;
    validate_obstacles(s, limits)?;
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
    for (i, p) in tr.control_points.iter().enumerate() {
        position(&format!("trajectory.control_points[{i}]"), p)?;
    }
    positive("trajectory.travel_time", tr.travel_time, MAX_TIME, "s")?;

    let robot = Robot::from_scenario(s);
    let mut kin = Kinematics::new(robot.n);
    kin.update(&robot, robot.initial_base, robot.initial_phi, &robot.initial_q);
    let reference = crate::control::Controller::from_scenario(s).reference;
    let start = reference.position(0.0);
    let offset = (start - kin.tip()).norm();
    if offset > MAX_START_OFFSET {
        return Err(ScenarioError::invalid(
            "trajectory.control_points[0]",
            tr.control_points[0],
            format!("is {offset:.3} m from the initial tip ({:.4}, {:.4}); the limit is {MAX_START_OFFSET} m", kin.tip().x, kin.tip().y),
        ));
    }
    let peak = (0..=200).map(|k| reference.velocity(tr.travel_time * k as Real / 200.0).norm()).fold(0.0, Real::max);
    if peak > MAX_PATH_SPEED {
        return Err(ScenarioError::invalid(
            "trajectory.travel_time",
            tr.travel_time,
            format!("makes the path's peak speed {peak:.3e} m/s, over {MAX_PATH_SPEED} m/s"),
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

fn validate_obstacles(s: &Scenario, limits: &Limits) -> Result {
    if s.obstacles.len() > MAX_OBSTACLES {
        return Err(ScenarioError::invalid("obstacles", format!("{} entries", s.obstacles.len()), format!("at most {MAX_OBSTACLES}")));
    }
    for (i, o) in s.obstacles.iter().enumerate() {
        let key = |k: &str| format!("obstacles[{i}].{k}");
        name(&key("name"), &o.name)?;
        if s.obstacles[..i].iter().any(|p| p.name == o.name) {
            return Err(ScenarioError::invalid(key("name"), &o.name, "is used by an earlier obstacle"));
        }
        position(&key("center"), &o.center)?;
        size(&key("barrier_radius"), o.barrier_radius)?;
        validate_shape(o, limits, &key)?;
        // The exact shape is built here once, by the same code every model and the audit
        // use, so that a shape parry refuses is refused up front.
        let built = Obstacle::from_params(o).map_err(|e| match e {
            ShapeError::Memory(m) => ScenarioError::OutOfMemory(m),
            ShapeError::Refused(reason) => ScenarioError::invalid(key("polygon"), &o.name, reason),
        })?;
        validate_motion(s, o, &built, &key)?;
    }
    Ok(())
}

/// An obstacle's shape: exactly one of a regular polygon and convex counter-clockwise vertices.
fn validate_shape(o: &ObstacleParams, limits: &Limits, key: &dyn Fn(&str) -> String) -> Result {
    match (&o.polygon, &o.vertices) {
        (Some(p), None) => {
            if p.sides < 3 || p.sides > limits.max_polygon_vertices {
                return Err(ScenarioError::invalid(
                    key("polygon.sides"),
                    p.sides,
                    format!("a polygon needs 3 to {} sides (raise the upper limit with --limit vertices=N)", limits.max_polygon_vertices),
                ));
            }
            size(&key("polygon.side"), p.side)?;
            angle(&key("polygon.rotation"), p.rotation)
        }
        (None, Some(v)) => {
            if v.len() > limits.max_polygon_vertices {
                return Err(ScenarioError::invalid(
                    key("vertices"),
                    format!("{} vertices", v.len()),
                    format!("at most {} (raise it with --limit vertices=N)", limits.max_polygon_vertices),
                ));
            }
            for (k, p) in v.iter().enumerate() {
                position(&key(&format!("vertices[{k}]")), p)?;
            }
            check_convex_ccw(&key("vertices"), v)
        }
        (Some(_), Some(_)) => Err(ScenarioError::invalid(key("polygon"), "polygon and vertices", "give one or the other, not both")),
        (None, None) => Err(ScenarioError::invalid(
            key("polygon"),
            "nothing",
            "give either polygon = { sides, side, rotation } or vertices = [[x, y], ...]",
        )),
    }
}

/// A moving obstacle: finite, its centre within ±MAX_POSITION over [0, duration], its
/// points no faster than MAX_OBSTACLE_SPEED.
fn validate_motion(s: &Scenario, o: &ObstacleParams, built: &Obstacle, key: &dyn Fn(&str) -> String) -> Result {
    if let Some(r) = o.rotation_rate {
        in_range(&key("rotation_rate"), r, -MAX_ROTATION_RATE_DEG, MAX_ROTATION_RATE_DEG, "deg/s")?;
    }
    let start = Vec2::new(o.center[0], o.center[1]);
    match &o.motion {
        None => {}
        Some(MotionParams::Linear { velocity }) => validate_linear(start, velocity, s.duration, key)?,
        Some(MotionParams::Orbit { center, period }) => validate_orbit(start, center, *period, key)?,
        Some(MotionParams::Waypoints { times, points }) => validate_waypoints(times, points, key)?,
    }
    let speed = built.motion.max_point_speed(built.radius());
    if speed.is_nan() || speed > MAX_OBSTACLE_SPEED {
        return Err(ScenarioError::invalid(
            key("motion"),
            &o.name,
            format!("moves a point of the obstacle at {speed:.3e} m/s, over {MAX_OBSTACLE_SPEED:e} m/s"),
        ));
    }
    Ok(())
}

/// A linear motion from `start`: its velocity bounded, its centre within ±MAX_POSITION until `duration`.
fn validate_linear(start: Vec2, velocity: &[Real; 2], duration: Real, key: &dyn Fn(&str) -> String) -> Result {
    each(&key("motion.velocity"), velocity, |k, v| in_range(k, v, -MAX_OBSTACLE_SPEED, MAX_OBSTACLE_SPEED, "m/s"))?;
    // Linear in time: the end of the run is the farthest point.
    let end = start + Vec2::new(velocity[0], velocity[1]) * duration;
    if end.x.abs().max(end.y.abs()) > MAX_POSITION {
        return Err(ScenarioError::invalid(
            key("motion.velocity"),
            velocity,
            format!("takes the centre to ({:.3e}, {:.3e}) m at t = {} s, beyond ±{MAX_POSITION:e} m", end.x, end.y, duration),
        ));
    }
    Ok(())
}

/// An orbit of `start` about `center`: its period bounded, the whole circle within ±MAX_POSITION.
fn validate_orbit(start: Vec2, center: &[Real; 2], period: Real, key: &dyn Fn(&str) -> String) -> Result {
    position(&key("motion.center"), center)?;
    if !(period.is_finite() && period.abs() >= MIN_PERIOD && period.abs() <= MAX_TIME) {
        return Err(ScenarioError::invalid(
            key("motion.period"),
            period,
            format!("must be finite with {MIN_PERIOD:e} ≤ |period| ≤ {MAX_TIME:e} s (its sign is the direction)"),
        ));
    }
    let r = (start - Vec2::new(center[0], center[1])).norm();
    if center[0].abs().max(center[1].abs()) + r > MAX_POSITION {
        return Err(ScenarioError::invalid(
            key("motion.center"),
            center,
            format!("an orbit of radius {r:.3e} m about it leaves ±{MAX_POSITION:e} m"),
        ));
    }
    Ok(())
}

/// Waypoints: one point per time, the times positive and strictly increasing.
fn validate_waypoints(times: &[Real], points: &[[Real; 2]], key: &dyn Fn(&str) -> String) -> Result {
    if times.is_empty() || times.len() > MAX_WAYPOINTS {
        return Err(ScenarioError::invalid(
            key("motion.times"),
            format!("{} entries", times.len()),
            format!("needs 1 to {MAX_WAYPOINTS} times"),
        ));
    }
    if points.len() != times.len() {
        return Err(ScenarioError::invalid(
            key("motion.points"),
            format!("{} entries", points.len()),
            format!("needs one point per time ({})", times.len()),
        ));
    }
    for (k, &t) in times.iter().enumerate() {
        positive(&key(&format!("motion.times[{k}]")), t, MAX_TIME, "s (the centre is at `center` at t = 0)")?;
        if k > 0 && t <= times[k - 1] {
            return Err(ScenarioError::invalid(
                key(&format!("motion.times[{k}]")),
                t,
                format!("times must increase strictly (the entry before is {})", times[k - 1]),
            ));
        }
    }
    for (k, p) in points.iter().enumerate() {
        position(&key(&format!("motion.points[{k}]")), p)?;
    }
    Ok(())
}

fn check_convex_ccw(key: &str, v: &[[Real; 2]]) -> Result {
    if v.len() < 3 {
        return Err(ScenarioError::invalid(key, v, "a polygon needs at least 3 vertices"));
    }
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

fn check_pair(key: &str, pair: [usize; 2], n: usize) -> Result {
    let [a, b] = pair;
    if a == b || !(1..=n).contains(&a) || !(1..=n).contains(&b) {
        return Err(ScenarioError::invalid(key, pair, format!("must be two distinct joints in 1..{n}")));
    }
    Ok(())
}

fn validate_stages(s: &Scenario, n: usize) -> Result {
    if s.stages.is_empty() {
        return Err(ScenarioError::invalid("stages", "[]", "needs at least one stage"));
    }
    for (i, st) in s.stages.iter().enumerate() {
        let key = |k: &str| format!("stages[{i}].{k}");
        name(&key("name"), &st.name)?;
        if st.name == "all" {
            return Err(ScenarioError::invalid(key("name"), &st.name, "\"all\" is reserved (--stage all)"));
        }
        if let Some(p) = s.stages[..i].iter().find(|p| p.name == st.name || p.folder_name() == st.folder_name()) {
            return Err(ScenarioError::invalid(
                key("name"),
                &st.name,
                format!("is used by an earlier stage, or maps to the same output folder '{}' as stage {:?}", st.folder_name(), p.name),
            ));
        }
        match &st.schedule {
            StageSchedule::Auto(sp) => validate_strategy(s, &key, sp, n)?,
            StageSchedule::Given(schedule) => {
                if schedule.len() > MAX_SWITCHES {
                    return Err(ScenarioError::invalid(
                        key("schedule"),
                        format!("{} entries", schedule.len()),
                        format!("at most {MAX_SWITCHES}"),
                    ));
                }
                let first = &schedule[0];
                if first.time != 0.0 {
                    return Err(ScenarioError::invalid(key("schedule[0].time"), first.time, "the first entry must be at time 0"));
                }
                for (k, sw) in schedule.iter().enumerate() {
                    check_pair(&key(&format!("schedule[{k}].active")), sw.active, n)?;
                    if !sw.time.is_finite() || sw.time < 0.0 || sw.time >= s.duration {
                        return Err(ScenarioError::invalid(
                            key(&format!("schedule[{k}].time")),
                            sw.time,
                            format!("must lie in [0, duration = {})", s.duration),
                        ));
                    }
                    if k > 0 && sw.time <= schedule[k - 1].time {
                        return Err(ScenarioError::invalid(
                            key(&format!("schedule[{k}].time")),
                            sw.time,
                            format!("times must increase strictly (the entry before is at {})", schedule[k - 1].time),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

fn validate_strategy(s: &Scenario, key: &dyn Fn(&str) -> String, sp: &StrategyParams, n: usize) -> Result {
    check_pair(&key("strategy.initial"), sp.initial, n)?;
    positive(&key("strategy.threshold"), sp.threshold, MAX_SIZE * MAX_SIZE, "m²")?;
    in_range(&key("strategy.horizon"), sp.horizon, s.sample_interval, MAX_TIME, "s (at least one sample interval)")?;
    positive(&key("strategy.check_interval"), sp.check_interval, MAX_TIME, "s")?;
    positive(&key("strategy.max_tracking_error"), sp.max_tracking_error, MAX_SIZE, "m")?;
    non_negative(&key("strategy.min_dwell"), sp.min_dwell, MAX_TIME, "s")?;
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
