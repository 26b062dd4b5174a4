//! Guards issue 14's row bullet: the rows of every model are built on other cores while the
//! run goes on and formatted in parallel, yet each model's CSV is the same bytes on 1 thread
//! and on 4, on
//! the paper's arm and on a 24-link one (whose bond graph takes the sparse path and whose
//! rigid model takes faer's dense LU).

use judge::{ModelSettings, Registry};
use space_robot::Scenario;
use space_robot::run::NoProgress;

/// Each built-in model's CSV of the first 5 s of stage I of `s`, on `threads` threads.
fn csvs_on(threads: usize, s: &Scenario) -> Vec<(String, String)> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let stage = s.stage("I").unwrap();
    pool.install(|| {
        Registry::builtin()
            .all(&ModelSettings::default())
            .iter()
            .map(|m| (m.id(), m.run(s, stage, &NoProgress).unwrap().trajectory.to_csv().unwrap()))
            .collect()
    })
}

#[test]
fn every_models_csv_is_the_same_on_one_thread_and_on_four() {
    for links in [6, 24] {
        let mut s = Scenario::paper_links(links).unwrap();
        s.duration = 5.0;
        let one = csvs_on(1, &s);
        assert_eq!(one.len(), 3);
        for ((id, a), (_, b)) in one.iter().zip(csvs_on(4, &s)) {
            assert_eq!(a.lines().count(), 502, "{id}: samples at 0, 0.01, …, 5 s, and the header");
            assert!(*a == b, "{links} links, {id}: the CSV depends on the thread count");
        }
    }
}
