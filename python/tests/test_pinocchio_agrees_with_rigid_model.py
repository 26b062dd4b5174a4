"""Outside implementations of rigid-body dynamics check the rigid model (issue 25).

Pinocchio loads the exported URDF and MuJoCo the exported MJCF of the paper's robot (6
links) and of its 24-link cut (`xcheck scenario --links 24`). At seeded random states,
Pinocchio's joint-space mass matrix (CRBA) and forward dynamics (ABA), and MuJoCo's mass
matrix (`mj_fullM` after `mj_forward`), equal the rigid model's
(`RigidModel::mass_matrix_at`, `RigidModel::free_accelerations`) to 1e-10 relative.

Coordinates (docs/model.md section 11): ours are q = (X, Y, phi, theta_1..n), qdot =
(Xdot, Ydot, phidot, thetadot), the base CM velocity in world axes. MuJoCo's qpos/qvel are
exactly these. Pinocchio's planar joint has nq = 4 (X, Y, cos phi, sin phi) and nv = 3 with
the linear velocity in the base (local) frame, and each continuous joint nq = 2 (cos, sin),
nv = 1. With qdot = T v, T = diag(R(phi), 1, I): M_pin = T^T M T, tau_pin = T^T Q, and
qddot = T a_pin + phidot (-Ydot, Xdot, 0, ...).

Tolerance: every quantity compared is computed by exact algorithms in f64 on both sides, so
they differ by round-off only: sums of O(n) body terms for M (about n * 1e-16 relative), and
for the accelerations a solve with M, whose condition number on these arms stays below about
1e5, so about 1e-11. 1e-10 relative (to the largest entry) leaves a margin of ten and is a
millionth of the smallest physical error (a wrong CM offset or inertia changes entries by
percent). Run with `pytest -s` to see the largest relative differences.
"""

import numpy as np
import pinocchio as pin
import mujoco
import pytest

import xcheck

# See the module docstring.
RELATIVE_TOLERANCE = 1e-10
# Random states per arm.
STATES = 20


def _relative(got, want):
    return float(np.max(np.abs(got - want)) / np.max(np.abs(want)))


def _report(what, links, worst):
    print(f"\n{what}, {links} links: largest relative difference {worst:.3e} over {STATES} states")


def _random_state(rng, n):
    base = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi)])
    q = rng.uniform(-np.pi, np.pi, n)
    base_velocity = rng.uniform(-0.5, 0.5, 3)
    qdot = rng.uniform(-1, 1, n)
    tau = rng.uniform(-20, 20, n)
    return base, q, base_velocity, qdot, tau


class PinocchioRobot:
    """The exported URDF in Pinocchio, and the maps between its coordinates and ours."""

    def __init__(self, links):
        self.n = links
        self.model = pin.buildModelFromXML(xcheck.export_urdf(xcheck.Scenario.paper(links=links)))
        self.model.gravity = pin.Motion.Zero()
        self.data = self.model.createData()
        planar = self.model.joints[self.model.getJointId("base_planar")]
        self.base_q, self.base_v = planar.idx_q, planar.idx_v
        joints = [self.model.joints[self.model.getJointId(f"joint{j}")] for j in range(1, links + 1)]
        self.joint_q = [j.idx_q for j in joints]
        self.joint_v = [j.idx_v for j in joints]

    def configuration(self, base, q):
        x = np.zeros(self.model.nq)
        x[self.base_q : self.base_q + 4] = [base[0], base[1], np.cos(base[2]), np.sin(base[2])]
        for iq, theta in zip(self.joint_q, q):
            x[iq : iq + 2] = [np.cos(theta), np.sin(theta)]
        return x

    def velocity_map(self, phi):
        """T with qdot_ours = T v_pinocchio (rows ours, columns Pinocchio's v)."""
        t = np.zeros((self.n + 3, self.model.nv))
        c, s = np.cos(phi), np.sin(phi)
        t[0:2, self.base_v : self.base_v + 2] = [[c, -s], [s, c]]
        t[2, self.base_v + 2] = 1.0
        for j, iv in enumerate(self.joint_v):
            t[3 + j, iv] = 1.0
        return t

    def mass_matrix(self, base, q):
        m = pin.crba(self.model, self.data, self.configuration(base, q))
        return np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle


@pytest.mark.parametrize("links", [6, 24])
def test_pinocchio_reads_a_planar_base_one_joint_per_link_and_the_scenarios_mass(links):
    robot = PinocchioRobot(links)
    scenario = xcheck.Scenario.paper(links=links)
    assert (robot.model.nq, robot.model.nv) == (4 + 2 * links, 3 + links)
    assert robot.model.joints[robot.model.getJointId("base_planar")].shortname() == "JointModelPlanar"
    # M[0, 0] of the rigid model is the total mass (the base CM's x rate moves every body).
    ours = xcheck.dynamics.mass_matrix(scenario, [0.0, 0.0, 0.0], np.zeros(links))
    total = sum(inertia.mass for inertia in robot.model.inertias)
    assert abs(total - ours[0, 0]) <= RELATIVE_TOLERANCE * ours[0, 0]


@pytest.mark.parametrize("links", [6, 24])
def test_pinocchio_mass_matrix_equals_the_rigid_models(links):
    robot = PinocchioRobot(links)
    scenario = xcheck.Scenario.paper(links=links)
    rng = np.random.default_rng(2500 + links)
    worst = 0.0
    for _ in range(STATES):
        base, q, *_ = _random_state(rng, links)
        t = robot.velocity_map(base[2])
        want = t.T @ xcheck.dynamics.mass_matrix(scenario, base, q) @ t
        worst = max(worst, _relative(robot.mass_matrix(base, q), want))
    _report("Pinocchio CRBA vs rigid M(q)", links, worst)
    assert worst < RELATIVE_TOLERANCE


@pytest.mark.parametrize("links", [6, 24])
def test_pinocchio_forward_dynamics_equals_the_rigid_models(links):
    robot = PinocchioRobot(links)
    scenario = xcheck.Scenario.paper(links=links)
    rng = np.random.default_rng(2600 + links)
    worst = 0.0
    for _ in range(STATES):
        base, q, base_velocity, qdot, tau = _random_state(rng, links)
        t = robot.velocity_map(base[2])
        rates = np.concatenate([base_velocity, qdot])
        forces = np.concatenate([np.zeros(3), tau])
        a = pin.aba(robot.model, robot.data, robot.configuration(base, q), t.T @ rates, t.T @ forces)
        ours = xcheck.dynamics.free_accelerations(scenario, base, q, base_velocity, qdot, tau)
        # qddot = T a + Tdot v, Tdot v = phidot (-Ydot, Xdot, 0, ...); T is orthogonal.
        transport = np.zeros(links + 3)
        transport[0:2] = base_velocity[2] * np.array([-base_velocity[1], base_velocity[0]])
        worst = max(worst, _relative(a, t.T @ (ours - transport)))
    _report("Pinocchio ABA vs rigid free accelerations", links, worst)
    assert worst < RELATIVE_TOLERANCE


def _full_mass_matrix(model, data):
    full = np.zeros((model.nv, model.nv))
    if hasattr(data, "qM"):  # MuJoCo 3: mj_fullM(m, dst, qM)
        mujoco.mj_fullM(model, full, data.qM)
    else:  # MuJoCo 4: mj_fullM(m, d, dst)
        mujoco.mj_fullM(model, data, full)
    return full


def _mujoco(links):
    return mujoco.MjModel.from_xml_string(xcheck.export_mjcf(xcheck.Scenario.paper(links=links)))


@pytest.mark.parametrize("links", [6, 24])
def test_mujoco_reads_the_planar_base_a_motor_per_joint_no_gravity_and_no_contact(links):
    model = _mujoco(links)
    assert (model.nq, model.nv, model.nu) == (links + 3, links + 3, links)
    assert [model.joint(i).name for i in range(model.njnt)] == ["base_x", "base_y", "base_angle"] + [
        f"joint{j}" for j in range(1, links + 1)
    ]
    assert list(model.opt.gravity) == [0.0, 0.0, 0.0]
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not np.any(model.geom_contype) and not np.any(model.geom_conaffinity)


@pytest.mark.parametrize("links", [6, 24])
def test_mujoco_mass_matrix_equals_the_rigid_models(links):
    model = _mujoco(links)
    data = mujoco.MjData(model)
    scenario = xcheck.Scenario.paper(links=links)
    names = ["base_x", "base_y", "base_angle"] + [f"joint{j}" for j in range(1, links + 1)]
    qpos = [model.joint(name).qposadr[0] for name in names]
    dof = [model.joint(name).dofadr[0] for name in names]
    rng = np.random.default_rng(2700 + links)
    worst = 0.0
    for _ in range(STATES):
        base, q, *_ = _random_state(rng, links)
        data.qpos[qpos] = np.concatenate([base, q])
        mujoco.mj_forward(model, data)
        full = _full_mass_matrix(model, data)
        worst = max(worst, _relative(full[np.ix_(dof, dof)], xcheck.dynamics.mass_matrix(scenario, base, q)))
    _report("MuJoCo mj_fullM vs rigid M(q)", links, worst)
    assert worst < RELATIVE_TOLERANCE
