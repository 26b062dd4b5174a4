//! The trajectory CSV is written to its file while its chunks are formatted on the pool
//! (`Trajectory::write_csv_file`): the file holds exactly `to_csv`'s bytes whether the parts
//! were formatted on the pool (called from outside it) or one after another (called inside
//! it), and a value that cannot be written leaves no file and no temporary file behind.

use space_robot::math::Vec2;
use space_robot::trajectory::{ObstacleColumns, Row, Trajectory};
use space_robot::{TEMP_PREFIX, TrajectoryError};

/// `n` rows whose values run through every magnitude the text writer treats apart (plain,
/// tiny with an exponent, integers), with a model column: many formatting chunks.
fn trajectory(n: usize) -> Trajectory {
    let rows = (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            let x = (i as f64 * 0.37).sin();
            Row {
                t,
                base: Vec2::new(x * 1e-3, -x * 1e-17),
                phi: x,
                q: vec![x, 2.0 * x, i as f64, 1e21 * x],
                tip: Vec2::new(3.0 - x, 1.0 + x),
                reference: Vec2::new(2.892, 1.115),
                obstacles: vec![ObstacleColumns { pseudo: x * x, pseudo_arm: 0.1 + x, clearance: -x }],
                active: [1 + i % 3, 4 + i % 2],
                momentum: Some(Vec2::new(x * 1e-15, 0.0)),
                angular_momentum: Some(-x * 1e-16),
                extra: vec![x.abs() * 1e-9],
            }
        })
        .collect();
    Trajectory { rows, extra_columns: vec!["pad_deflection_max".into()] }
}

/// The names in `dir`.
fn names(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
}

#[test]
fn the_file_holds_to_csvs_bytes_formatted_on_the_pool_or_in_turn() {
    let tr = trajectory(3001);
    let text = tr.to_csv().unwrap();
    assert_eq!(text.lines().count(), 3002);
    let dir = tempfile::tempdir().unwrap();
    // From the test's own thread: chunks on the global pool, written as they come in.
    let pooled = dir.path().join("pooled.csv");
    tr.write_csv_file(&pooled).unwrap();
    assert!(std::fs::read_to_string(&pooled).unwrap() == text, "formatted on the pool");
    // Inside a pool (a run in a sweep): one chunk after another.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let in_turn = dir.path().join("in_turn.csv");
    pool.install(|| tr.write_csv_file(&in_turn)).unwrap();
    assert!(std::fs::read_to_string(&in_turn).unwrap() == text, "formatted in turn");
}

#[test]
fn a_nan_in_a_late_chunk_leaves_the_old_file_and_no_temporary_file() {
    let mut tr = trajectory(3001);
    tr.rows[2500].obstacles[0].clearance = f64::NAN;
    tr.rows[2900].tip.x = f64::INFINITY;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    std::fs::write(&path, "old").unwrap();
    let err = tr.write_csv_file(&path).unwrap_err();
    match &err {
        TrajectoryError::NonFinite { t, column } => {
            assert_eq!((*t, column.as_str()), (tr.rows[2500].t, "clearance_1"), "the earliest bad row is named");
        }
        e => panic!("expected NonFinite, got {e:?}"),
    }
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(names(dir.path()), ["run.csv"], "no {TEMP_PREFIX} file is left");
}
