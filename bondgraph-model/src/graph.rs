//! The bond graph of the robot as data: every element, every bond with its power direction
//! and causal stroke, printable as Graphviz DOT and checkable for consistent causality.
//! [`crate::equations`] is this graph's state equations, derived by hand.
//!
//! Per body k (0 the base): 1-junctions `1:vx_k`, `1:vy_k`, `1:w_k` with their I elements.
//! Per joint j and axis c ∈ {x, y}: a 0-junction `0:pad c_j` sums the attachment-point
//! velocities (body flows and MTFs of modulus ∓r from the rotations) into the pad's flow; the
//! pad's 1-junction carries its C, and a 0-junction with an MTF (modulus ∓δ, ω of the parent)
//! gives the parent-relative rate to its R. Per joint a 0-junction `0:θ_j` forms the relative
//! rotation, whose 1-junction carries the controller's MSe and the joint damping R.
//!
//! ```
//! let g = bondgraph_model::graph::BondGraph::of_robot(&space_robot::robot::Robot::from_scenario(&space_robot::Scenario::paper()), 5e4, 1e4);
//! g.check_causality().unwrap();
//! assert!(g.to_dot().starts_with("digraph"));
//! ```

use std::fmt::Write as _;

use space_robot::math::Real;
use space_robot::robot::Robot;

/// Kinds of bond-graph element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Inertia (momentum store).
    I,
    /// Compliance (displacement store).
    C,
    /// Resistance.
    R,
    /// Modulated effort source.
    MSe,
    /// Modulated transformer.
    Mtf,
    /// Common-effort junction.
    Zero,
    /// Common-flow junction.
    One,
}

/// One element.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Unique name.
    pub name: String,
    /// Its kind.
    pub kind: Kind,
    /// Its parameter or modulus, with units.
    pub parameter: String,
}

/// Which end of a bond carries the causal stroke: the end whose element receives effort.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// At `from`.
    From,
    /// At `to`.
    To,
}

/// A bond; power flows from `from` to `to`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bond {
    /// Element index.
    pub from: usize,
    /// Element index.
    pub to: usize,
    /// Causal stroke.
    pub stroke: Stroke,
}

/// A whole bond graph.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BondGraph {
    /// Elements.
    pub elements: Vec<Element>,
    /// Bonds.
    pub bonds: Vec<Bond>,
}

/// A causality rule broken at an element.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("element {element}: {reason}")]
pub struct CausalityError {
    /// Element name.
    pub element: String,
    /// What is wrong.
    pub reason: String,
}

impl BondGraph {
    fn add(&mut self, name: String, kind: Kind, parameter: String) -> usize {
        self.elements.push(Element { name, kind, parameter });
        self.elements.len() - 1
    }

    fn bond(&mut self, from: usize, to: usize, stroke: Stroke) {
        self.bonds.push(Bond { from, to, stroke });
    }

    /// The graph of a robot with pads of stiffness `k` (N/m) and damping `r` (N s/m).
    pub fn of_robot(robot: &Robot, k: Real, r: Real) -> Self {
        let mut g = BondGraph::default();
        let body = |b: usize| if b == 0 { "base".to_string() } else { format!("link{b}") };
        let mut v = Vec::new(); // [vx, vy, w] junction per body
        for b in 0..=robot.n {
            let (m, inertia) = (robot.body_mass(b), robot.body_inertia(b));
            let mut js = [0; 3];
            for (a, axis) in ["vx", "vy", "w"].iter().enumerate() {
                let j = g.add(format!("1:{axis}_{}", body(b)), Kind::One, String::new());
                let param = if a < 2 { format!("m = {m} kg") } else { format!("J = {inertia} kg m²") };
                let i = g.add(format!("I:{axis}_{}", body(b)), Kind::I, param);
                g.bond(j, i, Stroke::To); // integral causality: I receives effort
                js[a] = j;
            }
            v.push(js);
        }
        for jt in 1..=robot.n {
            let (p, c) = (jt - 1, jt);
            for (a, axis) in ["x", "y"].iter().enumerate() {
                let zero = g.add(format!("0:pad {axis}_{jt}"), Kind::Zero, String::new());
                // Body translations: flow into the pad from the parent, out to the child.
                g.bond(v[p][a], zero, Stroke::From);
                g.bond(zero, v[c][a], Stroke::To);
                // Rotations through the lever arms: MTF moduli set by the body angles.
                let sign = if a == 0 { "-r_y" } else { "+r_x" };
                let mp = g.add(format!("MTF:arm {axis} parent_{jt}"), Kind::Mtf, format!("{sign} of the parent arm (ψ_{p})"));
                g.bond(v[p][2], mp, Stroke::From);
                g.bond(mp, zero, Stroke::From);
                let mc = g.add(format!("MTF:arm {axis} child_{jt}"), Kind::Mtf, format!("{sign} of the child arm (ψ_{c})"));
                g.bond(zero, mc, Stroke::To);
                g.bond(mc, v[c][2], Stroke::To);
                // Pad: C on the deflection; R on the parent-relative rate.
                let one = g.add(format!("1:pad {axis}_{jt}"), Kind::One, String::new());
                g.bond(zero, one, Stroke::From);
                let cc = g.add(format!("C:pad {axis}_{jt}"), Kind::C, format!("1/K = 1/{k} m/N"));
                g.bond(one, cc, Stroke::From);
                let q = g.add(format!("0:pad rel {axis}_{jt}"), Kind::Zero, String::new());
                g.bond(one, q, Stroke::From);
                let mq = g.add(format!("MTF:pad {axis}_{jt}"), Kind::Mtf, format!("{} (δ_{jt})", if a == 0 { "+δ_y" } else { "-δ_x" }));
                g.bond(v[p][2], mq, Stroke::From);
                g.bond(mq, q, Stroke::From);
                let rr = g.add(format!("R:pad {axis}_{jt}"), Kind::R, format!("R = {r} N s/m"));
                g.bond(q, rr, Stroke::From);
            }
            let w = g.add(format!("0:θ_{jt}"), Kind::Zero, String::new());
            g.bond(v[p][2], w, Stroke::From);
            g.bond(w, v[c][2], Stroke::To);
            let t = g.add(format!("1:θ̇_{jt}"), Kind::One, String::new());
            g.bond(w, t, Stroke::From);
            let se = g.add(format!("MSe:τ_{jt}"), Kind::MSe, "controller torque (model.md §2)".into());
            g.bond(se, t, Stroke::To);
            let rb = g.add(format!("R:joint_{jt}"), Kind::R, format!("b = {} N m s/rad", robot.joint_damping));
            g.bond(t, rb, Stroke::From);
        }
        g
    }

    /// Checks integral causality of every I and C, one effort input per 0-junction and one
    /// flow input per 1-junction, and consistent MTFs.
    pub fn check_causality(&self) -> Result<(), CausalityError> {
        for (i, e) in self.elements.iter().enumerate() {
            // For each bond at this element: does it receive effort here?
            let ends: Vec<bool> = self
                .bonds
                .iter()
                .filter_map(|b| {
                    if b.from == i {
                        Some(b.stroke == Stroke::From)
                    } else if b.to == i {
                        Some(b.stroke == Stroke::To)
                    } else {
                        None
                    }
                })
                .collect();
            let efforts_in = ends.iter().filter(|&&x| x).count();
            let err = |reason: String| Err(CausalityError { element: e.name.clone(), reason });
            match e.kind {
                Kind::I if ends != [true] => return err("an I must receive effort on its one bond (integral causality)".into()),
                Kind::C if ends != [false] => return err("a C must receive flow on its one bond (integral causality)".into()),
                Kind::MSe if ends != [false] => return err("a source of effort must impose effort".into()),
                Kind::R if ends.len() != 1 => return err("an R has one bond".into()),
                Kind::Zero if efforts_in != 1 => return err(format!("a 0-junction needs exactly one effort input, has {efforts_in}")),
                Kind::One if ends.len() - efforts_in != 1 => {
                    return err(format!("a 1-junction needs exactly one flow input, has {}", ends.len() - efforts_in));
                }
                Kind::Mtf if ends.len() != 2 || efforts_in != 1 => {
                    return err("an MTF passes causality through: one effort in, one out".into());
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The part of the graph at joint `j`: its pad, rotation and torque elements and the
    /// junctions and I elements of the two bodies it joins.
    pub fn around_joint(&self, j: usize) -> BondGraph {
        let body = |b: usize| if b == 0 { "base".to_string() } else { format!("link{b}") };
        let (p, c) = (body(j - 1), body(j));
        let keep: Vec<bool> = self
            .elements
            .iter()
            .map(|e| e.name.ends_with(&format!("_{j}")) || e.name.ends_with(&format!("_{p}")) || e.name.ends_with(&format!("_{c}")))
            .collect();
        let index: Vec<Option<usize>> = keep
            .iter()
            .scan(0, |k, &x| {
                Some(x.then(|| {
                    *k += 1;
                    *k - 1
                }))
            })
            .collect();
        BondGraph {
            elements: self.elements.iter().zip(&keep).filter(|(_, k)| **k).map(|(e, _)| e.clone()).collect(),
            bonds: self.bonds.iter().filter_map(|b| Some(Bond { from: index[b.from]?, to: index[b.to]?, stroke: b.stroke })).collect(),
        }
    }

    /// Graphviz DOT: power half-arrows at the `to` end, causal strokes as bars.
    pub fn to_dot(&self) -> String {
        let mut s = String::from("digraph bondgraph {\n  rankdir=LR;\n  node [shape=plaintext, fontname=\"DejaVu Sans\"];\n");
        for (i, e) in self.elements.iter().enumerate() {
            let label = if e.parameter.is_empty() { e.name.clone() } else { format!("{}\\n{}", e.name, e.parameter) };
            let _ = writeln!(s, "  e{i} [label=\"{label}\"];");
        }
        for b in &self.bonds {
            let (head, tail) = match b.stroke {
                Stroke::To => ("teelvee", "none"),
                Stroke::From => ("lvee", "tee"),
            };
            let _ = writeln!(s, "  e{} -> e{} [dir=both, arrowhead={head}, arrowtail={tail}];", b.from, b.to);
        }
        s.push_str("}\n");
        s
    }
}
