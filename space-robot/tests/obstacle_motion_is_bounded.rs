//! Guards the audit's between-sample certificate for moving obstacles (model.md §5.1): no
//! point of a moving obstacle moves farther than `max_point_speed` × Δt in any Δt, for every
//! kind of motion; and a waypoint path passes through its points at their times.

use proptest::prelude::*;
use space_robot::math::Vec2;
use space_robot::obstacles::{Motion, Path};

fn motion() -> impl Strategy<Value = Motion> {
    let v = (-2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y)| Vec2::new(x, y));
    let path = prop_oneof![
        Just(Path::Static),
        v.clone().prop_map(|velocity| Path::Linear { velocity }),
        (v.clone(), prop_oneof![-3.0..-0.05f64, 0.05..3.0f64]).prop_map(|(pivot, rate)| Path::Orbit { pivot, rate }),
        proptest::collection::vec((0.01..5.0f64, v.clone()), 1..6).prop_map(|steps| {
            let mut t = 0.0;
            let (times, points) = steps
                .into_iter()
                .map(|(dt, p)| {
                    t += dt;
                    (t, p)
                })
                .unzip();
            Path::Waypoints { times, points }
        }),
    ];
    (v, path, -3.0..3.0f64).prop_map(|(start, path, rotation_rate)| Motion { start, path, rotation_rate })
}

proptest! {
    #[test]
    fn no_point_outruns_the_speed_bound(m in motion(), t0 in 0.0..30.0f64, dt in 1e-3..2.0f64, corner in (-0.3..0.3f64, -0.3..0.3f64)) {
        let r = Vec2::new(corner.0, corner.1);
        let point = |t: f64| {
            let (s, c) = m.angle_at(t).sin_cos();
            m.center_at(t) + Vec2::new(c * r.x - s * r.y, s * r.x + c * r.y)
        };
        let moved = (point(t0 + dt) - point(t0)).norm();
        // 1e-12 m: round-off of the trigonometry over 30 s.
        prop_assert!(moved <= m.max_point_speed(r.norm()) * dt + 1e-12, "moved {moved} in {dt} s, bound {}", m.max_point_speed(r.norm()));
    }

    #[test]
    fn waypoints_are_passed_at_their_times(m in motion()) {
        if let Path::Waypoints { times, points } = &m.path {
            prop_assert_eq!(m.center_at(0.0), m.start);
            for (t, p) in times.iter().zip(points) {
                prop_assert!((m.center_at(*t) - p).norm() < 1e-12);
            }
            prop_assert_eq!(m.center_at(times[times.len() - 1] + 100.0), points[points.len() - 1]);
        }
    }
}
