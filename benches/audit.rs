//! The streaming audit of a 100,001-row trajectory: the paper's stage III sampled every
//! 6e-4 s by the bond graph, read from CSV text (parsing, exact clearances of 29 pairs per
//! row and the between-sample certificate).

use bondgraph_model::{BondGraphModel, Method, simulate};
use criterion::{Criterion, criterion_group, criterion_main};
use judge::audit::{AuditSettings, audit_reader};
use space_robot::run::NoProgress;
use space_robot::trajectory::{ReadOptions, SampleReader};
use space_robot::{Model, Scenario};

fn audit_100k(c: &mut Criterion) {
    let mut s = Scenario::paper();
    s.sample_interval = 6e-4;
    let out = simulate(&BondGraphModel::new(&s), s.stage("III").unwrap(), Method::default(), &NoProgress).unwrap();
    let text = out.trajectory.to_csv().unwrap();
    assert_eq!(out.trajectory.rows.len(), 100_001);
    let model = Model::new(&s);
    let mut g = c.benchmark_group("audit");
    g.sample_size(10);
    g.bench_function("stage III, 100k rows from CSV", |b| {
        b.iter(|| {
            let r = SampleReader::new(text.as_bytes(), model.robot.n, model.obstacles.len(), &ReadOptions::default()).unwrap();
            audit_reader(&model, r, &AuditSettings::default()).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, audit_100k);
criterion_main!(benches);
