//! The solver knobs of a command (`--integrator`, `--dt`, `--rtol`, `--atol`, `--substeps`
//! on the command line, the same names in Python) turned into the models' settings, once,
//! with every check made before anything runs.

use engine::integrate::{Method, Tolerances};
use space_robot::run::SimulationError;
use space_robot::{Limits, Model, Scenario};

use crate::registry::ModelSettings;

/// The ODE models' integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Adaptive BDF (stiff; default).
    #[default]
    Bdf,
    /// Adaptive ESDIRK3(4) (stiff).
    Esdirk34,
    /// Adaptive explicit Tsit5(4).
    Tsit45,
    /// Fixed-step RK4 (its step is `dt`, default 5e-6 s).
    Rk4,
}

impl Integrator {
    /// Every integrator: its name (`--integrator`, Python's `integrator=`) and a line for help
    /// texts, the default first.
    pub const ALL: [(&'static str, Integrator, &'static str); 4] = [
        ("bdf", Integrator::Bdf, "Adaptive BDF (stiff; default)"),
        ("esdirk34", Integrator::Esdirk34, "Adaptive ESDIRK3(4) (stiff)"),
        ("tsit45", Integrator::Tsit45, "Adaptive explicit Tsit5(4)"),
        ("rk4", Integrator::Rk4, "Fixed-step RK4 (needs --dt)"),
    ];

    /// The integrator named `name`, or why not (naming every integrator).
    pub fn from_name(name: &str) -> Result<Self, String> {
        Self::ALL.iter().find(|(n, ..)| *n == name).map(|&(_, i, _)| i).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|(n, ..)| *n).collect();
            format!("expected one of {}", names.join(", "))
        })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, i, _)| *i == self).map_or("bdf", |(n, ..)| n)
    }
}

/// The knobs as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knobs {
    /// The ODE models' integrator; default BDF.
    pub integrator: Integrator,
    /// RK4's fixed step, or else a stepping model's (Rapier's) time step, s; default none.
    pub dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators, in [1e-13, 1e-2]; default 1e-8.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrators, in [1e-15, 1e-3]; default 1e-10.
    pub atol: f64,
    /// A stepping model's solver substeps per step; default 1.
    pub substeps: usize,
}

impl Default for Knobs {
    fn default() -> Self {
        let t = Tolerances::default();
        Self { integrator: Integrator::Bdf, dt: None, rtol: t.rtol, atol: t.atol, substeps: 1 }
    }
}

/// The settings the knobs give, and what the user should be told about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// Every model's settings.
    pub settings: ModelSettings,
    /// Warnings and notes, one line each (e.g. a step beyond Rapier's stability limit).
    pub notes: Vec<String>,
}

fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> SimulationError {
    SimulationError::BadSetting { key: key.into(), value: value.to_string(), reason: reason.into() }
}

impl Knobs {
    /// The ODE models' method.
    pub fn method(&self) -> Method {
        let tol = Tolerances::new(self.rtol, self.atol);
        match self.integrator {
            Integrator::Bdf => Method::Bdf(tol),
            Integrator::Esdirk34 => Method::Esdirk34(tol),
            Integrator::Tsit45 => Method::Tsit45(tol),
            Integrator::Rk4 => Method::Rk4 { dt: self.dt.unwrap_or(5e-6) },
        }
    }

    /// The settings for `stage` of `s` (`None`: every stage). `steps`: whether a model that
    /// takes a fixed step (Rapier) runs. Refused: tolerances out of their bounds, a `dt` that
    /// nothing run takes or that is not a positive number, fixed-step work beyond the `steps`
    /// budget of `limits`.
    pub fn resolve(&self, s: &Scenario, stage: Option<&str>, steps: bool, limits: &Limits) -> Result<Resolved, SimulationError> {
        let method = self.method().within(limits);
        method.check(s.sample_interval)?;
        if self.substeps == 0 {
            return Err(invalid("--substeps", 0, "must be at least 1"));
        }
        let rk4 = self.integrator == Integrator::Rk4;
        if let Some(dt) = self.dt {
            if !steps && !rk4 {
                let name = method.label().split(' ').next().unwrap_or("").to_string();
                return Err(invalid(
                    "--dt",
                    dt,
                    format!(
                        "--integrator {name} chooses its own steps and nothing else run takes one; set its accuracy with --rtol and --atol, or use --integrator rk4 (a fixed step) or the rapier model"
                    ),
                ));
            }
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(invalid("--dt", format!("{dt:e}"), "must be a finite number > 0"));
            }
        }
        let max_steps = limits.max_steps;
        if let Method::Rk4 { dt } = method
            && s.duration / dt > max_steps as f64
        {
            let reason = format!(
                "RK4 needs {:.3e} steps for {} s, over the limit of {max_steps} (raise it with --limit steps=N)",
                s.duration / dt,
                s.duration
            );
            return Err(invalid("--dt", dt, reason));
        }
        let step = self.dt.filter(|_| steps && !rk4);
        let mut notes = Vec::new();
        if let Some(dt) = step {
            notes.extend(rapier_warning(s, stage, dt));
        }
        if rk4 && self.dt.is_some() && steps {
            let model = Model::new(s);
            let default = rapier_model::StepSettings::for_stage(&model, &pairs(s, stage)).dt;
            notes.push(format!("note: --dt sets RK4's step; Rapier keeps its default {default} s"));
        }
        let settings = ModelSettings { method, step, substeps: Some(self.substeps), max_steps: Some(max_steps) };
        Ok(Resolved { settings, notes })
    }
}

/// Every pair the stage (or every stage) of `s` can drive.
fn pairs(s: &Scenario, stage: Option<&str>) -> Vec<[usize; 2]> {
    let mut v: Vec<[usize; 2]> =
        s.stages.iter().filter(|st| stage.is_none_or(|n| n == st.name)).flat_map(|st| st.pairs(s.n_links())).collect();
    v.sort();
    v.dedup();
    v
}

/// A warning when Rapier's step `dt` is beyond the explicit tip controller's stability limit.
fn rapier_warning(s: &Scenario, stage: Option<&str>, dt: f64) -> Option<String> {
    let model = Model::new(s);
    let pairs = pairs(s, stage);
    let limit = rapier_model::stability_limit(&model, &pairs);
    let default = rapier_model::StepSettings::for_stage(&model, &pairs).dt;
    (dt > limit).then(|| {
        format!(
            "warning: --dt = {dt} s is beyond the explicit tip controller's stability limit 2 m_eff/K_D = {limit:.3e} s of this scenario; Rapier will likely diverge (default here: {default:.3e} s)"
        )
    })
}
