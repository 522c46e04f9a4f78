"""slither's rigid-body dynamics next to MuJoCo's on the same model.

The model is `slither export mjcf` (``RigidBodySim.mjcf()``): the same
masses, centres of mass, inertias, joint axes, limits and friction. What
differs is only the choice of coordinates, mapped here once:

* Positions. MuJoCo's ``qpos`` is [head position (3), head quaternion
  (w, x, y, z) (4), 11 joint angles]; slither keeps the same numbers
  (its quaternion is nalgebra's (i, j, k, w) inside, (w, x, y, z) at the
  Python boundary).
* Speeds. slither's u is [ω, v] of the head *in head coordinates* (v: the
  velocity of the head origin), then the joint rates. MuJoCo's free joint
  takes the linear velocity in the *world* frame first, then the angular
  velocity in the body frame: ``qvel = T u`` with T = [[0, R], [I, 0]] on
  the head block (R: head → world) and the identity on the joints.
* Mass matrix and forces. Kinetic energy and power are frame-independent,
  so ``M_slither = Tᵀ M_mujoco T`` and forces map by ``τ_slither = Tᵀ τ_mujoco``.
* Accelerations. slither's head acceleration is the spatial acceleration in
  head coordinates; the world acceleration of the head origin is
  R (a_lin + ω × v). Hence ``qacc = T u̇ + k`` with k = [R (ω × v), 0, …],
  and the bias forces compare as ``c_slither = Tᵀ (M_mujoco k + qfrc_bias)``.

Needs ``pip install mujoco``.
"""

import numpy as np

from . import _core


def head_rotation(quat_wxyz):
    """The head → world rotation matrix of a (w, x, y, z) unit quaternion."""
    w, x, y, z = quat_wxyz
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def speed_map(quat_wxyz, n_joints=11):
    """T with ``qvel_mujoco = T @ u_slither`` (see the module doc)."""
    n = 6 + n_joints
    t = np.zeros((n, n))
    t[0:3, 3:6] = head_rotation(quat_wxyz)
    t[3:6, 0:3] = np.eye(3)
    t[6:, 6:] = np.eye(n_joints)
    return t


def mujoco_model(sim, contact=True):
    """(MjModel, MjData) of ``sim``'s exported model; ``contact=False``
    disables contact (for the contact-free comparisons)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(sim.mjcf())
    if not contact:
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model, mujoco.MjData(model)


def copy_state(sim, data):
    """Puts ``sim``'s state into MuJoCo's ``data`` (qpos, qvel)."""
    pos, quat, ang, lin, q, qd, _ = sim.state()
    data.qpos[:3] = pos
    data.qpos[3:7] = quat
    data.qpos[7:] = q
    data.qvel[:3] = head_rotation(quat) @ np.asarray(lin)
    data.qvel[3:6] = ang
    data.qvel[6:] = qd


def velocity_product(sim):
    """k: the part of MuJoCo's qacc that u̇ = 0 leaves (the module doc)."""
    pos, quat, ang, lin, q, qd, _ = sim.state()
    k = np.zeros(6 + len(q))
    k[:3] = head_rotation(quat) @ np.cross(ang, lin)
    return k


def rigid_body_terms(sim, model, data, torques):
    """Both engines' mass matrix, bias forces and accelerations under joint
    ``torques`` at ``sim``'s state, in slither's coordinates for M and c and
    in MuJoCo's for the accelerations. Returns a dict of (slither, mujoco)
    pairs."""
    import mujoco

    copy_state(sim, data)
    data.ctrl[:] = torques
    mujoco.mj_forward(model, data)
    n = model.nv
    m_mj = np.zeros((n, n))
    mujoco.mj_fullM(model, data, m_mj)
    t = speed_map(sim.state()[1], n - 6)
    k = velocity_product(sim)
    m_ours = np.array(sim.mass_matrix())
    c_ours = np.array(sim.bias_forces())
    u_dot = np.array(sim.accelerations(list(torques)))
    return {
        "mass_matrix": (m_ours, t.T @ m_mj @ t),
        "bias_forces": (c_ours, t.T @ (m_mj @ k + data.qfrc_bias)),
        "accelerations": (t @ u_dot + k, data.qacc.copy()),
    }


def random_state(sim, rng, height_m=5.0):
    """A random state ``height_m`` up (no contact), joints inside their limits."""
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    sim.set_state(
        [*rng.uniform(-1, 1, 2), height_m],
        quat.tolist(),
        rng.uniform(-2, 2, 3).tolist(),
        rng.uniform(-2, 2, 3).tolist(),
        rng.uniform(-1.4, 1.4, 11).tolist(),
        rng.uniform(-3, 3, 11).tolist(),
    )


def relative_error(ours, theirs):
    """‖ours − theirs‖ / ‖theirs‖ (Frobenius for matrices)."""
    return float(np.linalg.norm(np.asarray(ours) - theirs) / np.linalg.norm(theirs))


def free_flight_gap(dt_s, seconds=2.0, seed=0):
    """Both engines from one random state 30 m up, contact off, zero
    torques, for ``seconds`` at time step ``dt_s``: the largest joint-angle
    gap (rad) and the head-position gap (m) at the end."""
    import mujoco

    rng = np.random.default_rng(seed)
    sim = _core.RigidBodySim(dt_s=dt_s)
    model, data = mujoco_model(sim, contact=False)
    model.opt.timestep = dt_s
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    sim.set_state(
        [0.0, 0.0, 30.0],
        quat.tolist(),
        rng.uniform(-1, 1, 3).tolist(),
        rng.uniform(-1, 1, 3).tolist(),
        rng.uniform(-0.8, 0.8, 11).tolist(),
        rng.uniform(-2, 2, 11).tolist(),
    )
    copy_state(sim, data)
    steps = int(round(seconds / dt_s))
    sim.step([0.0] * 11, steps)
    for _ in range(steps):
        mujoco.mj_step(model, data)
    pos, _, _, _, q, _, _ = sim.state()
    return float(np.max(np.abs(np.asarray(q) - data.qpos[7:]))), float(np.linalg.norm(np.asarray(pos) - data.qpos[:3]))
