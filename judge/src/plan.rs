//! The one place where an automatic stage is planned and its plan spliced into the
//! scenario: the planner proposes from its checks at the samples, and the exact audit of
//! the plan's whole-stage run disposes. A plan is called clear only when the audit
//! certifies that run — between samples and against moving obstacles — exactly as
//! `compare` audits a model's run; otherwise it is [`PlanError::NotCertified`], "no clear
//! plan" (exit 1).

use engine::planner::{Plan, PlanContact, PlanError, Planner};
use space_robot::math::Real;
use space_robot::run::{Progress, SimulationError};
use space_robot::scenario::StrategyParams;
use space_robot::trajectory::Trajectory;
use space_robot::{Limits, Scenario};

use crate::audit::{AuditReport, AuditSettings, audit_sampled};

/// Plans stage `name` with `planner`'s look-aheads, then audits the plan's run over the
/// whole stage; a least-bad schedule's contacts are the audit's too.
pub fn plan_certified(
    planner: &dyn Planner,
    name: &str,
    strategy: &StrategyParams,
    audit: &AuditSettings,
    progress: &dyn Progress,
) -> Result<Plan, PlanError> {
    match planner.plan(name, strategy, progress) {
        Ok(mut plan) => {
            let a = audit_run(planner, &plan, audit)?;
            if a.report.certified_clear {
                return Ok(plan);
            }
            plan.contacts = contacts(&a.report, &a.trajectory);
            let unresolved = unresolved(&a.report);
            Err(PlanError::NotCertified { plan: Box::new(plan), unresolved })
        }
        Err(PlanError::NoAdmissiblePair { t, obstacle, best_pair, best_clearance, best_tracking, mut least_bad }) => {
            let a = audit_run(planner, &least_bad, audit)?;
            least_bad.contacts = contacts(&a.report, &a.trajectory);
            Err(PlanError::NoAdmissiblePair { t, obstacle, best_pair, best_clearance, best_tracking, least_bad })
        }
        Err(e) => Err(e),
    }
}

/// A plan's audited run: the audit and the trajectory it audited.
struct Audited {
    report: AuditReport,
    trajectory: Trajectory,
}

fn audit_run(planner: &dyn Planner, plan: &Plan, settings: &AuditSettings) -> Result<Audited, PlanError> {
    let trajectory = planner.run_plan(plan)?;
    // Our own run's geometry is finite unless the run diverged: say so as a divergence.
    let report = audit_sampled(planner.model(), &trajectory, settings, None).map_err(|e| {
        let t = trajectory.rows.last().map_or(0.0, |r| r.t);
        PlanError::Simulation(SimulationError::Diverged {
            t,
            variable: "the planned run's geometry".into(),
            reason: e.to_string(),
            cause: None,
        })
    })?;
    Ok(Audited { report, trajectory })
}

/// The audit's contacts, obstacle and self, each with the least clearance inside it, in
/// time order.
fn contacts(report: &AuditReport, tr: &Trajectory) -> Vec<PlanContact> {
    let mut out = Vec::new();
    for ob in &report.obstacles {
        let series = &ob.clearance_series;
        for iv in &ob.contacts {
            let least = least_in(iv.start, iv.end, tr.rows.iter().map(|r| r.t).zip(series.iter().copied()), ob.bodies.iter());
            out.push(PlanContact { obstacle: ob.name.clone(), start: iv.start, end: iv.end, least_clearance: least });
        }
    }
    for p in report.self_collision.iter().filter(|p| !p.contacts.is_empty()) {
        for iv in &p.contacts {
            let least = least_in(iv.start, iv.end, std::iter::empty(), std::iter::once(p));
            out.push(PlanContact { obstacle: format!("self: {}", p.label), start: iv.start, end: iv.end, least_clearance: least });
        }
    }
    out.sort_by(|a, b| a.start.total_cmp(&b.start));
    out
}

/// The least clearance inside [start, end]: over the sampled values given and the pairs'
/// least values and between-sample contacts that fall inside.
fn least_in<'a>(
    start: Real,
    end: Real,
    samples: impl Iterator<Item = (Real, Real)>,
    pairs: impl Iterator<Item = &'a crate::audit::PairAudit>,
) -> Real {
    let inside = |t: Real| t >= start - 1e-9 && t <= end + 1e-9;
    let sampled = samples.filter(|(t, _)| inside(*t)).map(|(_, c)| c).fold(Real::INFINITY, Real::min);
    pairs
        .flat_map(|p| std::iter::once((p.min_at, p.min_clearance)).chain(p.between_samples.iter().map(|b| (b.min_at, b.min_clearance))))
        .filter(|(t, _)| inside(*t))
        .map(|(_, c)| c)
        .fold(sampled, Real::min)
}

/// Every unresolved part and coarse span of the audit, (start, end), in time order.
fn unresolved(report: &AuditReport) -> Vec<(Real, Real)> {
    let mut out: Vec<(Real, Real)> = report.pairs().flat_map(|p| p.unresolved.iter().map(|u| (u.0, u.1))).collect();
    out.extend(report.coarse.iter().map(|c| (c.start, c.end)));
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Plans every automatic stage of `s` (or only `only`) with `planner`, in scenario order,
/// each certified by the audit ([`plan_certified`]) within `limits`; `progress(stage, t)`
/// follows each.
pub fn plan_each(
    s: &Scenario,
    only: Option<&str>,
    planner: &dyn Planner,
    limits: &Limits,
    progress: &(dyn Fn(&str, Real) + Sync),
) -> Vec<(String, Result<Plan, PlanError>)> {
    let auto = s.stages.iter().filter(|st| only.is_none_or(|o| o == st.name)).filter_map(|st| Some((st, st.strategy()?)));
    auto.map(|(st, strategy)| {
        let name = st.name.as_str();
        (st.name.clone(), plan_certified(planner, name, strategy, &AuditSettings::within(limits), &|t: Real| progress(name, t)))
    })
    .collect()
}

/// `s` with stage `plan.stage` replaced by the planned schedule.
pub fn splice(s: &Scenario, plan: &Plan) -> Scenario {
    splice_all(s, std::slice::from_ref(plan))
}

/// `s` with every planned stage replaced by its schedule.
pub fn splice_all(s: &Scenario, plans: &[Plan]) -> Scenario {
    let mut out = s.clone();
    for p in plans {
        if let Some(st) = out.stages.iter_mut().find(|st| st.name == p.stage) {
            *st = p.stage();
        }
    }
    out
}
