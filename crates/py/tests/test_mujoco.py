"""slither's rigid-body dynamics against MuJoCo on the exported model
(`slither export mjcf`): mass matrix, bias forces and accelerations in 200
random contact-free states, free-flight trajectories converging with the
time step, and the torque clamp and joint limits on a scripted motion. The
coordinate mapping is slither.crosscheck's (documented there)."""

import os

import numpy as np
import pytest

# ci.sh installs MuJoCo and sets SLITHER_REQUIRE_MUJOCO, so CI cannot skip these.
if os.environ.get("SLITHER_REQUIRE_MUJOCO"):
    import mujoco
else:
    mujoco = pytest.importorskip("mujoco")

import slither
from slither import crosscheck

LIMIT = 1.5707963267948966


def test_the_exported_model_loads_without_warnings_and_matches_ours():
    sim = slither._core.RigidBodySim()
    model, data = crosscheck.mujoco_model(sim)
    mujoco.mj_forward(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    assert (model.nq, model.nv, model.nu, model.nbody) == (18, 17, 11, 13)
    assert model.site("imu").id >= 0 and model.geom("ground").id >= 0
    assert abs(model.body_mass.sum() - 2 * 0.8 - 10 * 0.6) < 1e-12


def test_mass_matrix_bias_forces_and_accelerations_agree_to_1e9_in_200_random_states():
    sim = slither._core.RigidBodySim()
    model, data = crosscheck.mujoco_model(sim, contact=False)
    rng = np.random.default_rng(2026)
    worst = {"mass_matrix": 0.0, "bias_forces": 0.0, "accelerations": 0.0}
    for _ in range(200):
        crosscheck.random_state(sim, rng)
        torques = rng.uniform(-9.0, 9.0, 11)
        terms = crosscheck.rigid_body_terms(sim, model, data, torques)
        for name, (ours, theirs) in terms.items():
            worst[name] = max(worst[name], crosscheck.relative_error(ours, theirs))
    assert all(v <= 1e-9 for v in worst.values()), worst


def test_free_flight_gap_shrinks_at_least_threefold_from_1ms_to_025ms():
    coarse = crosscheck.free_flight_gap(0.001)
    fine = crosscheck.free_flight_gap(0.00025)
    assert coarse[0] / fine[0] >= 3.0, (coarse, fine)
    assert coarse[1] / fine[1] >= 3.0, (coarse, fine)
    assert fine[0] < 5e-3, "after 2 s the engines still agree to a few mrad"


def scripted(sim, model, data, amplitude_nm, seconds=0.5):
    """The two tail joints driven at ±amplitude from rest 5 m up, contact
    off, until they sit against their limits: joint angles of both engines
    every step."""
    sim.set_state([0.0, 0.0, 5.0], [1.0, 0.0, 0.0, 0.0], [0.0] * 3, [0.0] * 3, [0.0] * 11, [0.0] * 11)
    crosscheck.copy_state(sim, data)
    torques = np.zeros(11)
    torques[9], torques[10] = -amplitude_nm, amplitude_nm
    ours, theirs = [], []
    for _ in range(int(round(seconds / model.opt.timestep))):
        data.ctrl[:] = torques
        mujoco.mj_step(model, data)
        sim.step(torques.tolist(), 1)
        ours.append(sim.state()[4])
        theirs.append(data.qpos[7:].copy())
    return np.array(ours), np.array(theirs)


def test_torque_clamp_and_joint_limits_on_a_scripted_motion():
    sim = slither._core.RigidBodySim()
    model, data = crosscheck.mujoco_model(sim, contact=False)
    ours15, theirs15 = scripted(sim, model, data, 15.0)
    ours10, theirs10 = scripted(sim, model, data, 10.0)
    # Both engines clamp the 15 N·m command to the 10 N·m motor limit.
    assert np.abs(ours15 - ours10).max() < 1e-12
    assert np.abs(theirs15 - theirs10).max() < 1e-12
    # Before a joint reaches its limit the engines agree to the integrators'
    # O(dt) difference: under 0.5 % of the 1.5 rad the joints travel.
    free = np.all(np.abs(ours15) < LIMIT, axis=1) & np.all(np.abs(theirs15) < LIMIT, axis=1)
    first_contact = int(np.argmin(free)) if not free.all() else len(free)
    assert 20 < first_contact < len(free), "the limits are reached, but not at once"
    assert np.abs(ours15[:first_contact] - theirs15[:first_contact]).max() < 0.005 * LIMIT
    # Both then hold the driven joints against their limits, and the laws
    # differ: our stop is a 500 N·m/rad spring, so 10 N·m rests 0.02 rad past
    # the limit; MuJoCo's default soft constraint (solref 0.02 s) lets the same
    # torque push 0.03–0.1 rad past it. Compared, not tuned away.
    ours_over = np.abs(ours15[-100:, 9:]) - LIMIT
    theirs_over = np.abs(theirs15[-100:, 9:]) - LIMIT
    assert np.all(np.abs(ours_over - 10.0 / 500.0) < 0.005), ours_over[-1]
    assert np.all(theirs_over > 0.0) and np.all(theirs_over < 0.15), theirs_over[-1]
