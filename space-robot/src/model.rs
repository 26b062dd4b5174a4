//! [`Model`]: everything read-only that a run needs, built once from a scenario, and the
//! sampler that turns a model state into a CSV row identically for both models.

use crate::control::Controller;
use crate::control::JointModes;
use crate::math::{Real, Vec2};
use crate::obstacles::Obstacle;
use crate::obstacles::Shapes;
use crate::obstacles::pseudo_distance;
use crate::robot::Kinematics;
use crate::robot::Robot;
use crate::robot::SystemMomentum;
use crate::scenario::Scenario;
use crate::trajectory::{ObstacleColumns, Row};

/// The read-only model of one scenario.
#[derive(Debug, Clone)]
pub struct Model {
    /// The scenario it was built from.
    pub scenario: Scenario,
    /// Geometry and inertia.
    pub robot: Robot,
    /// Gains and reference.
    pub controller: Controller,
    /// Obstacles in scenario order.
    pub obstacles: Vec<Obstacle>,
    /// Exact shapes of the bodies and obstacles.
    pub shapes: Shapes,
}

/// The pose of the robot at one sample, as a model reports it.
#[derive(Debug, Clone, Copy)]
pub struct SampleState<'a> {
    /// s.
    pub t: Real,
    /// Base CM, m.
    pub base: Vec2,
    /// Base angle φ, rad.
    pub phi: Real,
    /// Relative joint angles θ, rad.
    pub q: &'a [Real],
    /// The model's own tip, m (the bond graph's includes the pad deflections).
    pub tip: Vec2,
    /// The model's total momenta.
    pub momentum: SystemMomentum,
}

impl Model {
    /// Builds the model of a validated scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let robot = Robot::from_scenario(scenario);
        let obstacles = Obstacle::all(scenario);
        let shapes = Shapes::new(&robot, &obstacles);
        Self { scenario: scenario.clone(), controller: Controller::from_scenario(scenario), robot, obstacles, shapes }
    }

    /// The CSV row of a sample: pseudo-distances and clearances from the rigid kinematics of
    /// the base pose and joint angles. Writes `kin`.
    pub fn sample(&self, s: &SampleState, modes: &JointModes, kin: &mut Kinematics) -> Row {
        kin.update(&self.robot, s.base, s.phi, s.q);
        self.sample_posed(s, modes, kin)
    }

    /// [`Model::sample`] with `kin` already at the sample's pose (base, φ, θ): a model whose
    /// own pass updated it spares the second update.
    pub fn sample_posed(&self, s: &SampleState, modes: &JointModes, kin: &Kinematics) -> Row {
        Row {
            t: s.t,
            base: s.base,
            phi: s.phi,
            q: s.q.to_vec(),
            tip: s.tip,
            reference: self.controller.reference.position(s.t),
            obstacles: self.obstacle_columns(kin, s.t),
            active: modes.active,
            momentum: Some(s.momentum.linear),
            angular_momentum: Some(s.momentum.angular),
            extra: Vec::new(),
        }
    }

    /// Every row's obstacle columns computed anew for this model's obstacles from the row's
    /// own pose (time, base, φ, θ), as [`Model::sample`] computes them: the rows a run of the
    /// same robot with these obstacles gives, bit for bit (obstacles exert no force, so the
    /// poses are the same). A campaign shares one run between cases that differ only in
    /// their obstacles this way. Rows are restated in parallel, each from its own pose.
    pub fn restate_obstacles(&self, rows: &mut [Row]) {
        use rayon::prelude::*;
        rows.par_chunks_mut(256).for_each(|chunk| {
            let mut kin = Kinematics::new(self.robot.n);
            for r in chunk {
                kin.update(&self.robot, r.base, r.phi, &r.q);
                r.obstacles = self.obstacle_columns(&kin, r.t);
            }
        });
    }

    /// Pseudo-distances and clearances of every obstacle at `kin`, obstacles at time t.
    pub fn obstacle_columns(&self, kin: &Kinematics, t: Real) -> Vec<ObstacleColumns> {
        self.obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| ObstacleColumns {
                pseudo: pseudo_distance::at_joints(kin, o, t),
                pseudo_arm: pseudo_distance::along_arm(kin, o, t),
                clearance: self.shapes.robot_clearance(kin, i, t),
            })
            .collect()
    }
}
