"""Dynamics: MuJoCo M and h, rotors (eqs. 2-5), computed torque (6.b, 7), pretension, tendons."""

from __future__ import annotations

import dataclasses
from functools import partial

import mujoco
import numpy as np
import pytest

from resolver_circuits.core.motors import Motors
from resolver_circuits.dynamics import (
    Experiment,
    Gains,
    QuinticReference,
    StepReference,
    actual_tensions,
    dynamics_terms,
    heuristic_pretension_n,
    joint_torques,
    load_manipulator,
    manipulator_from_xml,
    mass_matrix,
    mujoco_tendon_plant,
    resolve_scenario,
    run_experiment,
    simulate_closed_loop,
    transmission,
)
from resolver_circuits.dynamics.control import null_vector
from resolver_circuits.errors import SpecError

# its module fixture is costly: every test of this file runs on one xdist worker (loadgroup)
pytestmark = pytest.mark.xdist_group("test_dynamics")

FULLY_COUPLED = np.array([[-1, -1, 1, 1], [1, -1, -1, 1], [-1, 1, -1, 1]], dtype=float)
RNG_SEED = 20240601


def pinv_tensions(structure: np.ndarray, radii: np.ndarray, tau: np.ndarray, bias: float):
    """Local reference resolver: F = A^+ t + lambda_min h + bias h / max(h)."""
    h = null_vector(structure)
    particular = np.linalg.pinv(structure) @ (tau / radii)
    return particular + np.max(-particular / h) * h + bias * h / np.max(h)


@pytest.fixture(scope="module")
def scenario():
    return resolve_scenario("paper-3dof")


@pytest.fixture(scope="module")
def manip(scenario):
    return load_manipulator(scenario.mjcf_path, scenario.joints)


@pytest.fixture(scope="module")
def tensions(scenario):
    return partial(pinv_tensions, scenario.structure, scenario.radii_m)


@pytest.fixture(scope="module")
def experiment(scenario, manip, tensions) -> Experiment:
    return run_experiment(scenario, tensions, manipulator=manip)


def _kinetic_energy(manip, theta, theta_dot) -> float:
    """Kinetic energy from each body's own velocity and inertia (independent of M)."""
    model, data = manip.model, mujoco.MjData(manip.model)
    data.qpos[list(manip.dof_index)] = theta
    data.qvel[list(manip.dof_index)] = theta_dot
    mujoco.mj_forward(model, data)
    energy, velocity = 0.0, np.zeros(6)
    for body in range(1, model.nbody):
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, velocity, 1)
        spin, linear = velocity[:3], velocity[3:]
        energy += 0.5 * model.body_mass[body] * linear @ linear
        energy += 0.5 * spin @ (model.body_inertia[body] * spin)
    return energy


def test_mass_matrix_matches_kinetic_energy(manip):
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(5):
        theta, theta_dot = rng.uniform(-1.5, 1.5, 3), rng.uniform(-3, 3, 3)
        mass = mass_matrix(manip, theta)
        np.testing.assert_allclose(mass, mass.T, rtol=0, atol=1e-18)
        assert np.all(np.linalg.eigvalsh(mass) > 0)
        expected = _kinetic_energy(manip, theta, theta_dot)
        np.testing.assert_allclose(0.5 * theta_dot @ mass @ theta_dot, expected, rtol=1e-10)


def test_bias_matches_christoffel_symbols_of_m(manip):
    """h_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) q'_j q'_k, dM by central differences."""
    rng = np.random.default_rng(RNG_SEED + 1)
    theta, theta_dot, step = rng.uniform(-1, 1, 3), rng.uniform(-2, 2, 3), 1e-6
    dmass = np.array(
        [
            (mass_matrix(manip, theta + step * e) - mass_matrix(manip, theta - step * e))
            / (2 * step)
            for e in np.eye(3)
        ]
    )  # dmass[k, i, j] = dM_ij / dq_k
    expected = np.einsum("kij,j,k->i", dmass, theta_dot, theta_dot) - 0.5 * np.einsum(
        "ijk,j,k->i", dmass, theta_dot, theta_dot
    )
    _, bias = dynamics_terms(manip, theta, theta_dot)
    np.testing.assert_allclose(bias, expected, rtol=1e-6, atol=1e-12)


def test_gravity_is_forced_off_and_joint_order_follows_names(manip):
    xml = manip.xml.replace('gravity="0 0 0"', "")
    assert 'gravity="0 0 0"' not in xml
    earthbound = manipulator_from_xml(xml, ("q1", "q2", "q3"))
    theta = np.array([0.3, -0.4, 0.5])
    _, bias = dynamics_terms(earthbound, theta, np.zeros(3))
    np.testing.assert_allclose(bias, 0.0, atol=1e-15)
    flipped = mass_matrix(earthbound, theta[::-1])[::-1, ::-1]
    np.testing.assert_allclose(mass_matrix(manip, theta), flipped, rtol=1e-14)
    with pytest.raises(SpecError, match="exactly once"):
        manipulator_from_xml(manip.xml, ("q1", "q2", "q9"))


def test_reflected_terms_and_eq4_against_explicit_matrices():
    rotors = Motors((0.01, 0.012, 0.008, 0.01), (2.0, 3.0, 1.5, 2.0), (1e-6, 2e-6, 5e-7, 1e-6),
                    (2e-5, 1e-5, 3e-5, 0.0))  # fmt: skip
    radii = np.array([0.01, 0.008, 0.012])
    trans = transmission(FULLY_COUPLED, radii, rotors)
    b_r = FULLY_COUPLED.T @ np.diag(radii)
    rm_inv = np.diag(np.array(rotors.gear_ratio) / np.array(rotors.spool_radius_m))
    m_tilde = b_r.T @ rm_inv @ np.diag(rotors.rotor_inertia_kg_m2) @ rm_inv @ b_r
    c_tilde = b_r.T @ rm_inv @ np.diag(rotors.viscous_friction_nm_s_per_rad) @ rm_inv @ b_r
    np.testing.assert_allclose(trans.reflected_inertia_kg_m2, m_tilde, rtol=1e-14)
    np.testing.assert_allclose(trans.reflected_damping_nm_s, c_tilde, rtol=1e-14)
    rng = np.random.default_rng(RNG_SEED + 2)
    xi, acc, vel = rng.normal(size=4) * 1e-3, rng.normal(size=3) * 50, rng.normal(size=3)
    tension = actual_tensions(trans, xi, acc, vel)
    # eq. (3.a) of eq. (4) is the right-hand side of eq. (5) minus the rotor terms
    drive = b_r.T @ rm_inv @ xi
    np.testing.assert_allclose(
        joint_torques(trans, tension), drive - m_tilde @ acc - c_tilde @ vel, rtol=1e-12
    )


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"gear_ratio": (0.0, 1, 1, 1)}, r"gear_ratio\[0\] is 0.0; expected a finite number > 0"),
        ({"spool_radius_m": (0.01, 0.01)}, "one value per tendon"),
        ({"rotor_inertia_kg_m2": (-1e-6, 0, 0, 0)}, ">= 0"),
    ],
)
def test_rotors_reject_bad_values(change, message):
    good = Motors.identical(4, 0.01, 2.0, 1e-6, 1e-5)
    with pytest.raises(SpecError, match=message):
        dataclasses.replace(good, **change)


def test_eq7_error_decays_as_critically_damped(scenario, manip, tensions):
    """Perfect model: e(t) = e0 (1 + w t) exp(-w t), w = sqrt(kp), up to the 1 ms hold."""
    assert scenario.gains == Gains.critically_damped((100.0, 100.0, 100.0))
    assert scenario.gains.kv_per_s == (20.0, 20.0, 20.0)
    reference = StepReference((0.0, 0.0, 0.0), (0.3, -0.2, 0.25))
    run = simulate_closed_loop(manip, scenario.structure, scenario.radii_m, scenario.motors,
                               scenario.gains, reference, tensions, 0.2, 1000.0, 0.8)  # fmt: skip
    w = np.sqrt(np.array(scenario.gains.kp_per_s2))
    wt = np.outer(run.t_s, w)
    expected = np.array(reference.theta_goal_rad) * (1 + wt) * np.exp(-wt)
    np.testing.assert_allclose(run.error_rad, expected, rtol=0, atol=2e-3 * 0.3)
    assert np.max(np.abs(run.error_rad[-1])) < 2e-3


@pytest.mark.slow
def test_heuristic_pretension_keeps_tensions_positive(experiment):
    biased, unbiased = experiment.with_bias.metrics(), experiment.without_bias.metrics()
    assert experiment.bias_n > 0.1
    assert biased.min_tension_actual_n >= 0.5 * experiment.bias_n
    assert unbiased.min_tension_actual_n < -0.005  # the paper's point: rotors pull slack
    assert np.min(experiment.without_bias.tension_cmd_n) >= -1e-12  # the command is fine


@pytest.mark.slow
def test_default_scenario_has_the_papers_magnitudes(experiment):
    """Fig. 11: peak motor torque 7.64e4 dyne*cm; Fig. 12: bias 1.67e4 dyne."""
    metrics = experiment.with_bias.metrics()
    np.testing.assert_allclose(metrics.peak_motor_torque_nm, 7.64e-3, rtol=0.1)
    np.testing.assert_allclose(experiment.bias_n, 0.167, rtol=0.1)
    assert metrics.final_error_rad < 1e-4


@pytest.mark.slow
def test_mujoco_tendons_agree_with_eq5(scenario, manip, tensions, experiment):
    trans = transmission(scenario.structure, scenario.radii_m, scenario.motors)
    plant = mujoco_tendon_plant(manip, trans, timestep_s=1e-4)
    run = simulate_closed_loop(manip, scenario.structure, scenario.radii_m, scenario.motors,
                               scenario.gains, scenario.reference, tensions, experiment.bias_n,
                               scenario.rate_hz, scenario.t_stop_s, plant=plant)  # fmt: skip
    reference = experiment.with_bias
    np.testing.assert_allclose(run.theta_rad, reference.theta_rad, rtol=0, atol=1e-8)
    np.testing.assert_allclose(run.tension_actual_n, reference.tension_actual_n, atol=1e-8)
    k = 120
    state = (reference.theta_rad[k], reference.theta_dot_rad_s[k])
    np.testing.assert_allclose(
        plant.tendon_forces_n(state, reference.motor_torque_nm[k]),
        reference.tension_actual_n[k],
        rtol=0,
        atol=1e-10,
    )


def test_mujoco_tendon_armature_and_damping_are_m_tilde_and_c_tilde(scenario, manip):
    trans = transmission(scenario.structure, scenario.radii_m, scenario.motors)
    plant = mujoco_tendon_plant(manip, trans)
    theta, theta_dot = np.array([0.2, -0.3, 0.4]), np.array([1.0, -0.5, 2.0])
    plant.acceleration((theta, theta_dot), np.zeros(4))
    full = np.zeros((3, 3))
    mujoco.mj_fullM(plant.model, plant.data, full)
    index = np.asarray(plant.dof_index)
    expected = mass_matrix(manip, theta) + trans.reflected_inertia_kg_m2
    np.testing.assert_allclose(full[np.ix_(index, index)], expected, rtol=1e-12, atol=1e-18)
    passive = plant.data.qfrc_passive[index]
    np.testing.assert_allclose(passive, -trans.reflected_damping_nm_s @ theta_dot, rtol=1e-12)


def test_quintic_tracks_closely_and_stays_tensioned(scenario, manip, tensions):
    reference = QuinticReference((0.0, 0.0, 0.0), (0.85, -0.55, 0.7), 0.05, 0.4)
    trans = transmission(scenario.structure, scenario.radii_m, scenario.motors)
    grid = np.arange(601) / 1000.0
    bias, acc_max, _ = heuristic_pretension_n(trans, scenario.gains, reference, grid)
    np.testing.assert_allclose(acc_max, 5.7735 * np.abs(reference.theta_goal_rad) / 0.16, rtol=1e-3)
    run = simulate_closed_loop(manip, scenario.structure, scenario.radii_m, scenario.motors,
                               scenario.gains, reference, tensions, bias, 1000.0, 0.6)  # fmt: skip
    assert run.metrics().max_error_rad < 2e-3
    assert run.metrics().min_tension_actual_n > 0.0


def test_package_reference_resolver_plugs_in(scenario, manip, tensions):
    import resolver_circuits.core.reference as reference_module
    import resolver_circuits.core.structure as structure_module

    structure = structure_module.Structure(
        scenario.structure.tolist(), radii=scenario.radii_m.tolist()
    )
    package_fn = partial(reference_module.minimal_tensions, structure)
    args = (manip, scenario.structure, scenario.radii_m, scenario.motors, scenario.gains,
            scenario.reference)  # fmt: skip
    ours = simulate_closed_loop(*args, tensions, 0.1, 1000.0, 0.2)
    theirs = simulate_closed_loop(*args, package_fn, 0.1, 1000.0, 0.2)
    np.testing.assert_allclose(theirs.tension_cmd_n, ours.tension_cmd_n, rtol=0, atol=1e-12)
