"""endure.rps_v1, the drop-in for the classic (paper-era) Robotarium `rps` API: recorded upstream
values, the exact barrier, aliasing and the shared error dictionary, checks and the report."""

import contextlib
import io

import numpy as np
import pytest

import endure.rps_v1.robotarium as robotarium
import endure.rps_v1.robotarium_abc as robotarium_abc
from endure.rps_v1.utilities import barrier_certificates as bc
from endure.rps_v1.utilities import barrier_certificates2 as bc2
from endure.rps_v1.utilities import controllers, graph, misc, transformations

# Values recorded by running upstream robotarium/robotarium_python_simulator at 5ec16db (the last
# commit before V2) on scenarios D, E and F below, numpy 1.24, with cvxopt tightened to reltol
# 1e-10, abstol 1e-11, feastol 1e-10, maxiters 200 (the QP optimum to ~1e-9).
UPSTREAM = {
    'D_poses': [[0.3133297589308303, 0.20201385976695765, -0.17143557463431086, 0.3806874720169396, -1.0036294636260465], [-0.835488661926061, -0.4961220651266971, -0.09127366158361004, -0.11903912458346638, 0.11759480169789374], [-2.7981062404436514, 0.607899828386726, -2.345920071472522, 0.3697418774599353, -0.7867413189025311]],
    'D_errors': {"actuator": 300, "actuator_string": "iteration(s) where the actuator limits of at least one robot were exceeded and thresholded to their maximum rotational velocity."},
    'E_poses': [[1.0007014359346291, 0.29187915271425896, 0.5000270981716557, 0.2655494432880726], [0.49900201975962194, 0.40521241821195353, -0.4999789689677535, -0.6834864191167161], [2.1835109880892305, 3.0683522825054586, -2.4818575917363566, 2.9063509984803226]],
    'F_uni_wb': [[0.07850848641482204, -0.11874599305620148, 0.1788854381999845, 0.04999999996384516, -0.0008593205296347526], [1.2747589187421393, 0.5824351750735511, 1.7888543819998637, 7.085395291317464e-10, 0.00873076842133014]],
    'F_si': [[0.028984800125893932, 0.0568992788581245, 0.14761326197563013, 0.056239318650454284, 0.1788854381999833], [-0.00042299994976638486, -0.06568974890097448, 0.0880240224018271, -0.008665720347718796, 0.08944271909999166]],
    'F_si_dxi_after': [[0.15, -0.1, 0.18973665961010275, 0.05, 0.17888543819998318], [0.05, -0.1, 0.0632455532033676, 0.0, 0.08944271909999159]],}


@pytest.fixture(autouse=True)
def fresh_shared_errors():
    robotarium_abc._SHARED_ERRORS.clear()
    yield
    robotarium_abc._SHARED_ERRORS.clear()


def test_barrier_run_matches_upstream():
    np.random.seed(3)
    ic = misc.generate_initial_conditions(5, spacing=0.3)
    goals = misc.generate_initial_conditions(5, spacing=0.3)
    r = robotarium.Robotarium(5, False, False, ic)
    assert r.poses is ic  # upstream keeps the caller's array
    control = controllers.create_clf_unicycle_position_controller()
    barrier = bc.create_unicycle_barrier_certificate_with_boundary()
    for _ in range(300):
        x = r.get_poses()
        r.set_velocities(np.arange(5), barrier(control(x, goals[:2]), x))
        r.step()
    np.testing.assert_allclose(ic, UPSTREAM["D_poses"], rtol=0, atol=1e-7)
    assert r._errors == UPSTREAM["D_errors"]


def test_run_without_barrier_matches_upstream():
    np.random.seed(4)
    ic = misc.generate_initial_conditions(4, spacing=0.3)
    r = robotarium.Robotarium(4, False, False, ic)
    si_to_uni = transformations.create_si_to_uni_dynamics()
    control = controllers.create_si_position_controller()
    goals = np.array([[1.0, -1.0, 0.5, -0.5], [0.5, 0.5, -0.5, -0.5]])
    for _ in range(250):
        x = r.get_poses()
        r.set_velocities(np.arange(4), si_to_uni(control(x[:2], goals), x))
        r.step()
    np.testing.assert_allclose(r.poses, UPSTREAM["E_poses"], rtol=0, atol=1e-13)


X = np.array([[0.0, 0.12, -0.05, 0.3, 1.5], [0.0, 0.05, 0.15, -0.2, 0.9],
              [0.3, -2.0, 1.2, 3.0, 0.5]])


def test_barriers_match_upstream_and_prescale_in_place():
    dxu = np.array([[0.15, -0.1, 0.2, 0.05, 0.2], [0.5, -1.0, 2.0, 0.0, 1.0]])
    np.testing.assert_allclose(bc.create_unicycle_barrier_certificate_with_boundary()(dxu, X),
                               UPSTREAM["F_uni_wb"], rtol=0, atol=5e-9)
    dxi = np.array([[0.15, -0.1, 0.3, 0.05, 0.2], [0.05, -0.1, 0.1, 0.0, 0.1]])
    np.testing.assert_allclose(bc.create_single_integrator_barrier_certificate()(dxi, X[:2]),
                               UPSTREAM["F_si"], rtol=0, atol=5e-10)
    # Upstream scales the caller's too-fast velocities down to the limit before solving.
    np.testing.assert_array_equal(dxi, UPSTREAM["F_si_dxi_after"])


def test_si_barrier_is_the_qp_optimum():
    rng = np.random.default_rng(1)
    x = rng.uniform(-0.5, 0.5, size=(2, 10))
    dxi = rng.uniform(-0.15, 0.15, size=(2, 10))
    u = bc.create_single_integrator_barrier_certificate_with_boundary()(dxi.copy(), x)
    n, rows, bounds = 10, [], []
    for i in range(n - 1):
        for j in range(i + 1, n):
            d = x[:, i] - x[:, j]
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2], row[2 * j:2 * j + 2] = -2 * d, 2 * d
            rows.append(row)
            bounds.append(100 * (d @ d - 0.17 ** 2) ** 3)
    for i in range(n):
        for col, sign, room in ((1, 1, 1.0 - 0.085 - x[1, i]), (1, -1, x[1, i] + 1.0 - 0.085),
                                (0, 1, 1.6 - 0.085 - x[0, i]), (0, -1, x[0, i] + 1.6 - 0.085)):
            row = np.zeros(2 * n)
            row[2 * i + col] = sign
            rows.append(row)
            bounds.append(40 * room ** 3)
    A, b = np.array(rows), np.array(bounds)
    flat, hat = u.reshape(-1, order="F"), dxi.reshape(-1, order="F")
    assert np.all(A @ flat <= b + 1e-10)
    active = np.abs(A @ flat - b) <= 1e-9
    lam, *_ = np.linalg.lstsq(A[active].T, hat - flat, rcond=None)
    assert np.all(lam >= -1e-9)
    np.testing.assert_allclose(A[active].T @ lam, hat - flat, atol=1e-10)


def test_certificate2_uses_the_unsafe_gain_inside_the_safe_distance():
    x = np.array([[0.0, 0.1], [0.0, 0.0]])  # closer than 0.17
    dxi = np.zeros((2, 2))
    mild = bc.create_single_integrator_barrier_certificate()(dxi.copy(), x)
    strong = bc.create_single_integrator_barrier_certificate2()(dxi.copy(), x)
    assert abs(strong[0, 0]) > abs(mild[0, 0]) > 0


def test_differential_drive_barriers_keep_wheels_within_limits():
    np.random.seed(2)
    x = misc.generate_initial_conditions(4, spacing=0.3)
    dxu = np.array([[0.2, 0.2, -0.2, 0.1], [3.0, -3.0, 0.0, 1.0]])
    wheels = np.linalg.inv(np.array([[0.008, 0.008], [-0.016 / 0.105, 0.016 / 0.105]]))
    for barrier in (bc.create_unicycle_differential_drive_barrier_certificate(),
                    bc.create_unicycle_differential_drive_barrier_certificate_with_boundary(),
                    bc2.create_robust_barriers()):
        args = (dxu, x, np.empty(0))
        safe = barrier(*args)
        assert safe.shape == (2, 4)
        assert np.abs(wheels @ safe).max() <= 12.5 + 1e-9


def test_live_poses_reference_velocities_and_shared_errors():
    ic = np.array([[0.0, 0.05, 1.7], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    r = robotarium.Robotarium(3, False, False, ic)
    x = r.get_poses()
    assert x is ic
    dxu = np.array([[0.1, 0.0, 0.0], [0.0, 0.0, 20.0]])
    r.set_velocities(None, dxu)
    assert r.velocities is dxu
    r.step()
    assert x[0, 0] > 0 and dxu[1, 2] == 20.0  # moved in place; the caller's commands untouched
    assert r._errors["boundary"] == {2: 1}
    assert r._errors["collision"] == {0: 1, 1: 1}
    assert r._errors["actuator"] == 1
    other = robotarium.Robotarium(1, False, False, np.zeros((3, 1)))
    other.get_poses()
    other.step()
    assert other._errors is r._errors  # upstream's mutable default argument


def test_call_at_scripts_end_report():
    r = robotarium.Robotarium(2, False, False, np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]]))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        r.call_at_scripts_end()
    assert "##### DEBUG OUTPUT #####" in out.getvalue()
    assert "No errors in your simulation! Acceptance of your experiment is likely!" in out.getvalue()
    for _ in range(40):
        r.get_poses()
        r.set_velocities(None, np.array([[0.3, 0.0], [0.0, 0.0]]))
        r.step()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        r.call_at_scripts_end()
    assert "approximately 2 real seconds" in out.getvalue()
    assert "Simulation had 40 iteration(s) where the actuator limits" in out.getvalue()


def test_checks():
    with pytest.raises(AssertionError, match="must be between 0 and 50"):
        robotarium.Robotarium(51, False, False)
    with pytest.raises(AssertionError, match="must of size 3xN"):
        robotarium.Robotarium(2, False, False, np.zeros((3, 3)))
    with pytest.raises(AssertionError, match="must be of type int"):
        robotarium.Robotarium(2.0, False, False)
    r = robotarium.Robotarium(1, False, False)
    with pytest.raises(AssertionError, match="call get_poses before calling step"):
        r.step()
    with pytest.raises(AssertionError, match="safety_radius"):
        bc.create_single_integrator_barrier_certificate(safety_radius=0.1)
    with pytest.raises(ValueError, match="Cannot fit 100 points"):
        misc.generate_initial_conditions(100, spacing=0.3)


def test_helpers():
    states = np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    assert misc.at_pose(states, states)[0].tolist() == [0, 1]
    assert misc.at_position(states, np.array([[0.01, 0.5], [0.0, 0.0]]))[0].tolist() == [0]
    L = graph.cycle_GL(4)
    assert graph.topological_neighbors(L, 1).tolist() == [0, 2]
    assert L[1, 1] == 0  # upstream zeroes the caller's diagonal entry
    assert graph.delta_disk_neighbors(states, 0, 1.0).tolist() == [1]
    hybrid = controllers.create_hybrid_unicycle_pose_controller()
    goals = np.array([[0.0, 1.5], [0.0, 0.0], [1.0, 0.0]])
    dxu = hybrid(states, goals)
    assert dxu[0, 0] == 0 and dxu[1, 0] == 2.0  # turning on the spot
    assert dxu[0, 1] > 0  # driving
    np.random.seed(6)
    L = graph.random_connectedGL(5, 3)
    assert np.allclose(L.sum(axis=1), 0) and np.trace(L) == 2 * (4 + 3)


def test_show_figure_draws_with_matplotlib():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    r = robotarium.Robotarium(2, True, False, np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]]))
    before = np.array(r.chassis_patches[0].xy, copy=True)
    r.get_poses()
    r.set_velocities(None, np.array([[0.2, 0.0], [0.0, 0.0]]))
    r.step()
    assert np.abs(np.array(r.chassis_patches[0].xy) - before).max() > 0.005
    assert misc.determine_marker_size(r, 0.1) > 0 and misc.determine_font_size(r, 0.1) > 0
    plt.close(r.figure)
