//! Runs every stage of the paper scenario on both models, prints the verdicts and writes
//! the report to the directory given (default `target/compare-paper`).

use compare::harness::{CompareOptions, compare_all, exit_code, write_outputs};
use space_robot::Scenario;

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "target/compare-paper".into());
    let stages: Option<Vec<String>> = std::env::args().nth(2).map(|s| s.split(',').map(String::from).collect());
    let s = Scenario::paper();
    let t0 = std::time::Instant::now();
    let results = compare_all(&s, stages.as_deref(), &CompareOptions::default(), &|_, _, _| {}).expect("runs");
    println!("ran in {:.2} s", t0.elapsed().as_secs_f64());
    for r in &results {
        let c = &r.comparison;
        println!(
            "stage {}: agree {} judged until {:.2} lost {:?} ({:?}) parted {:?} max tip diff {:.3e}",
            r.stage, c.agree, c.judged_until, c.tracking_lost_at, c.tracking_lost_by, c.parted_at, c.max_tip_difference_full_run
        );
        for k in &c.criteria {
            println!("   {:<60} {:>12} tol {:<8} {} {}", k.name, k.value.map_or("-".into(), |v| format!("{v:.4e}")), k.tolerance, if k.pass { "pass" } else { "FAIL" }, k.detail);
        }
        for (name, a) in [("bond graph", &r.bondgraph_audit), ("rapier", &r.rapier_audit)] {
            println!("   audit {name}: {:?}", a.continuous);
            for o in &a.obstacles {
                println!(
                    "     {}: contacts {} min {:.4} at {:.2} ({}) barrier {} false alarms {} misses {}",
                    o.name,
                    space_robot::intervals::describe(&o.contacts),
                    o.min_clearance,
                    o.min_at,
                    compare::audit::body_label(o.closest_body),
                    space_robot::intervals::describe(&o.barrier.barrier),
                    space_robot::intervals::describe(&o.barrier.false_alarms),
                    space_robot::intervals::describe(&o.barrier.misses)
                );
            }
            println!("     self: {} min {:?}", space_robot::intervals::describe(&a.self_contacts), a.min_self_clearance);
        }
    }
    let t1 = std::time::Instant::now();
    let files = write_outputs(std::path::Path::new(&dir), &s, &results).expect("writes");
    println!("wrote {} files in {:.2} s", files.len(), t1.elapsed().as_secs_f64());
    std::process::exit(exit_code(&results));
}
