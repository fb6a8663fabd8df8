"""endure.rps, the drop-in for the Robotarium's V2 `rps` package: recorded upstream values, the
barrier at the exact QP optimum, the random draws, checks, errors, warnings and reports."""

import contextlib
import importlib
import io
import math
import random
import warnings

import numpy as np
import pytest

import endure.rps.robotarium as robotarium
from endure.rps import robotarium_abc
from endure.rps.utilities import barrier_certificates as bc
from endure.rps.utilities import controllers, graph, misc, transformations

# Values recorded by running upstream robotarium/robotarium_python_simulator at V2 (b23069e) on
# the same scenarios (scenario_a/b/c below), numpy 1.24, with cvxopt tightened to reltol 1e-10,
# abstol 1e-11, feastol 1e-10, maxiters 200 so that its barrier answer is the QP optimum to
# ~1e-9 (upstream's own 1e-2 tolerance is off by millimetres).
UPSTREAM = {
    'A_poses': [[-0.7450622788839752, -0.03795057466046831, 0.7163806188878898, -0.5390729635144563], [0.6497378203499572, 0.1768385745549423, 0.04494726319604894, -0.5484009844930446], [-2.7294885689405852, 1.402367658917577, -0.4670496685867865, -2.331861130833535]],
    'A_iter': 639,
    'A_next_rand': 0.06578064260736916,
    'B_poses': [[-0.39232073905471687, -0.1443263103373962, 0.5423355473841011, 0.4893310880301573, -0.11753106310874788], [0.19517831663690535, 0.7736688280685194, 0.05898535819968904, -0.032510635848096096, -0.5151141329346272], [-0.4133665700748464, 1.298773448562471, 3.079672044871571, 0.9097762374031944, -0.6607044435859484]],
    'B_enc': [[28919, 11521, 29038, 29046, 20806], [24218, 9601, 21422, 20963, 22898]],
    'B_orient': [336.35936925704175, 74.8176218394282, 176.5251698348793, 51.99035207923761, 321.8311913602403],
    'B_gyro': [[0.0012236853032727409, -0.0015324688778536302, -0.0003038676348323464, -0.00163398432800815, 0.0005577030954022637], [-0.0017897334099849893, 1.8278715342545636e-05, 0.001047031015560955, -0.00040984923951768086, -0.00026733975488887023], [-0.0033782139923651516, 0.003148802458369468, 0.0023891938168750203, 0.0010702398850359434, -0.004449073238934933]],
    'B_errors': {"exceeded_actuator_limits": 9, "robots_too_close": 8},
    'C_uni_wb': [[0.08484481783599668, -0.13725345164495306, 0.17821510003443317, 0.04999999995899266, -0.00023161210596882564], [0.7752599734062278, 0.8029510830121573, 1.717682532422065, 8.628267544885659e-10, 0.004025814581398339]],
    'C_uni': [[-0.01935666124819669, -0.16137850474653856, 0.16470583642344258, 0.017862915438513264, 0.17964699658683564], [2.3353308969181596, 1.9229168747930003, 1.7255670056698953, 0.6300380210525437, 0.8805653223298326]],
    'C_si': [[0.026702616086918943, 0.0539858905872358, 0.15628601175474777, 0.0500000000263263, 0.1806562964874895], [-0.0013739099638151735, -0.06667815276457145, 0.10502658122024044, -3.656678483552264e-11, 0.08065629648763485]],
    'C_si_wb': [[0.026702616086893165, 0.053985890586982124, 0.1562860117544284, 0.050000000026914126, 0.07812499999999863], [-0.0013739099637899426, -0.06667815276400053, 0.10502658122068464, -3.738308024403296e-11, 0.07812499999995572]],}


def quiet(call, *args, **kwargs):
    with contextlib.redirect_stdout(io.StringIO()):
        return call(*args, **kwargs)


def robotarium_of(**kwargs):
    kwargs.setdefault("show_figure", False)
    kwargs.setdefault("sim_in_real_time", False)
    return quiet(robotarium.Robotarium, **kwargs)


def test_drive_on_phase_matches_upstream():
    # scenario_a: default random initial conditions, the charger drive-on phase under the barrier.
    np.random.seed(5)
    random.seed(5)
    r = robotarium_of(number_of_robots=4)
    assert r._iteration == UPSTREAM["A_iter"]
    np.testing.assert_allclose(r._poses, UPSTREAM["A_poses"], rtol=0, atol=1e-8)
    # The same number of draws from numpy's global state as upstream.
    assert np.random.rand() == UPSTREAM["A_next_rand"]
    assert r._errors == {}  # the drive-on phase is not validated


def test_skip_initialization_run_matches_upstream():
    # scenario_b: no barrier, so only libm-vs-numpy rounding separates the trajectories.
    np.random.seed(7)
    random.seed(7)
    ic = misc.generate_random_poses(5, spacing=0.5)
    goals = misc.generate_random_positions(5, spacing=0.5)
    r = robotarium_of(number_of_robots=5, initial_conditions=ic, skip_initialization=True)
    np.testing.assert_array_equal(r._poses, ic)
    control = controllers.create_si_position_controller()
    si_to_uni = transformations.create_si_to_uni_dynamics()
    for _ in range(200):
        x = r.get_poses()
        r.set_velocities(np.arange(5), si_to_uni(control(x[:2], goals), x))
        r.step()
    np.testing.assert_allclose(r._poses, UPSTREAM["B_poses"], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(r.get_encoders(), UPSTREAM["B_enc"])
    np.testing.assert_allclose(r.get_orientations(), UPSTREAM["B_orient"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(r.get_gyros(), UPSTREAM["B_gyro"], rtol=0, atol=1e-12)
    assert r._errors == UPSTREAM["B_errors"]
    assert r._iteration == 200


# scenario_c: five robots, two of them closer than the safety distance, one near a wall.
X = np.array([[0.0, 0.12, -0.05, 0.3, 1.5], [0.0, 0.05, 0.15, -0.2, 0.9],
              [0.3, -2.0, 1.2, 3.0, 0.5]])
DXU = np.array([[0.15, -0.1, 0.2, 0.05, 0.2], [0.5, -1.0, 2.0, 0.0, 1.0]])
DXI = np.array([[0.15, -0.1, 0.2, 0.05, 0.2], [0.05, -0.1, 0.1, 0.0, 0.1]])


@pytest.mark.parametrize("key, make, args", [
    ("C_uni_wb", bc.create_uni_barrier_certificate_with_boundary, (DXU, X)),
    ("C_uni", bc.create_uni_barrier_certificate, (DXU, X)),
    ("C_si", bc.create_si_barrier_certificate, (DXI, X[:2])),
    ("C_si_wb", bc.create_si_barrier_certificate_with_boundary, (DXI, X[:2])),
])
def test_barriers_match_upstream_at_tight_tolerance(key, make, args):
    # omega = (1/d) * lateral speed amplifies the SI error by 1/0.03 in the uni case.
    np.testing.assert_allclose(make()(*args), UPSTREAM[key], rtol=0, atol=5e-9)


def si_rows(x, safety, gain, limit, first_bare, box=None):
    """The V2 SI barrier's rows, written out from its definition (robotarium-model.md §5)."""
    n = x.shape[1]
    rows, bounds = [], []
    for i in range(n - 1):
        for j in range(i + 1, n):
            d = x[:, i] - x[:, j]
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2], row[2 * j:2 * j + 2] = -2 * d, 2 * d
            rows.append(row)
            bounds.append(gain * (d @ d - safety ** 2) ** 3)
    if box is not None:
        m, k = safety / 2, 0.4 * gain
        for i in range(n):
            for col, sign, room in ((1, 1, box[3] - m - x[1, i]), (1, -1, x[1, i] - box[2] - m),
                                    (0, 1, box[1] - m - x[0, i]), (0, -1, x[0, i] - box[0] - m)):
                row = np.zeros(2 * n)
                row[2 * i + col] = sign
                rows.append(row)
                bounds.append(k * room ** 3)
    for i in range(n):
        for a in range(8):
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2] = np.cos(a * np.pi / 4), np.sin(a * np.pi / 4)
            rows.append(row)
            bounds.append(limit if (a == 0 and first_bare) else limit * np.cos(np.pi / 8))
    return np.array(rows), np.array(bounds)


def assert_kkt(u_hat, u, A, b, tol=1e-10):
    """u solves min |u - u_hat|^2 s.t. A u <= b: feasible, and u_hat - u = A_active' lambda
    with lambda >= 0."""
    assert np.all(A @ u <= b + tol)
    active = np.abs(A @ u - b) <= 1e-9
    lam, *_ = np.linalg.lstsq(A[active].T, u_hat - u, rcond=None)
    assert np.all(lam >= -1e-9)
    np.testing.assert_allclose(A[active].T @ lam, u_hat - u, rtol=0, atol=tol)


@pytest.mark.parametrize("seed", range(6))
def test_si_barrier_is_the_qp_optimum(seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform([[-1.5], [-0.9]], [[1.5], [0.9]], size=(2, 12)) * 0.4
    dxi = rng.uniform(-0.3, 0.3, size=(2, 12))
    u = bc.create_si_barrier_certificate_with_boundary()(dxi, x)
    A, b = si_rows(x, 0.15, 100.0, 0.2, False, [-1.7, 1.7, -1.1, 1.1])
    assert_kkt(dxi.reshape(-1, order="F"), u.reshape(-1, order="F"), A, b)
    u = bc.create_si_barrier_certificate()(dxi, x)
    A, b = si_rows(x, 0.15, 100.0, 0.2, True)
    assert_kkt(dxi.reshape(-1, order="F"), u.reshape(-1, order="F"), A, b)


def test_uni_barrier_maps_through_the_look_ahead_point():
    d = 0.03
    u = bc.create_uni_barrier_certificate_with_boundary()(DXU, X)
    uni_to_si, _ = transformations.create_uni_to_si_mapping(projection_distance=d)
    _, points = transformations.create_si_to_uni_mapping(projection_distance=d)
    A, b = si_rows(points(X), 0.12 + 2 * d, 150.0, 0.2, False, [-1.6, 1.6, -1.0, 1.0])
    assert_kkt(uni_to_si(DXU, X).reshape(-1, order="F"), uni_to_si(u, X).reshape(-1, order="F"),
               A, b, tol=1e-9)


def test_barrier_obstacles_are_agents_with_zero_nominal_velocity():
    barrier = bc.create_uni_barrier_certificate_with_boundary()
    x = np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    dxu = np.array([[0.2, 0.0], [0.0, 0.0]])
    free = barrier(dxu, x)
    blocked = barrier(dxu, x, obstacles=np.array([[0.25], [0.0]]))
    assert free[0, 0] > 0.18 and blocked[0, 0] < 0.15
    np.testing.assert_array_equal(barrier(dxu, x, obstacles=np.zeros((2, 0))), free)


def test_barrier_with_one_robot_returns_its_input():
    dxu = np.array([[0.5], [3.0]])
    assert bc.create_uni_barrier_certificate_with_boundary()(dxu, np.zeros((3, 1))) is dxu


def test_infeasible_barrier_warns_and_commands_zero():
    # Far outside the box: the +x wall row needs u_x < -0.18, the octagon u_x >= -0.18.
    x = np.array([[5.0, 0.0], [0.0, 0.0]])
    dxi = np.array([[0.1, 0.1], [0.0, 0.0]])
    with pytest.warns(UserWarning, match="create_si_barrier_certificate_with_boundary: QP failed"):
        u = bc.create_si_barrier_certificate_with_boundary()(dxi, x)
    np.testing.assert_array_equal(u, np.zeros((2, 2)))
    x3 = np.vstack([x, np.zeros(2)])
    with pytest.warns(UserWarning, match="create_uni_barrier_certificate_with_boundary: Safety"):
        np.testing.assert_array_equal(
            bc.create_uni_barrier_certificate_with_boundary()(dxi, x3), np.zeros((2, 2)))


def test_solve_qp_is_upstreams_helper():
    A = np.array([[1.0, 0.0, 0.0, 0.0]])
    v = bc._solve_qp(2, np.array([[0.3, 0.1], [0.2, 0.0]]), A, np.array([0.1]))
    np.testing.assert_allclose(v, [[0.1, 0.1], [0.2, 0.0]], atol=1e-15)
    assert bc._solve_qp(1, np.zeros((2, 1)), np.array([[1.0, 0], [-1.0, 0]]),
                        np.array([-1.0, -1.0])) is None


def test_sensor_kernel_equals_the_numpy_models():
    np.random.seed(11)
    random.seed(11)
    r = robotarium_of(number_of_robots=3, skip_initialization=True,
                      initial_conditions=np.array([[0.0, 0.5, -0.5], [0.0, 0.2, -0.3],
                                                   [0.1, 2.0, -3.0]]))
    x = r.get_poses()
    r.set_velocities(np.arange(3), np.array([[0.1, -0.2, 0.05], [1.0, -4.0, 0.3]]))
    state = np.random.get_state()
    encoders = r._encoders.copy()
    r.step()
    after = (r.get_encoders(), r.get_accelerations(), r.get_gyros(), r.get_magnetic_fields(),
             r.get_orientations())
    np.random.set_state(state)
    r._encoders = encoders
    r.simulate_encoder_readings()
    r.simulate_accelerations()
    r.simulate_gyros()
    r.simulate_magnetometers()
    r.simulate_orientations()
    np.testing.assert_array_equal(after[0], r.get_encoders())
    for kernel, model in zip(after[1:], (r.get_accelerations(), r.get_gyros(),
                                         r.get_magnetic_fields(), r.get_orientations())):
        np.testing.assert_allclose(kernel, model, rtol=0, atol=1e-12)
    assert x.shape == (3, 3)


def test_step_kernel_equals_the_numpy_rules():
    np.random.seed(2)
    random.seed(2)
    ic = np.array([[0.0, 0.1, 1.65], [0.0, 0.02, 0.0], [0.0, 1.0, -1.0]])
    r = robotarium_of(number_of_robots=3, skip_initialization=True, initial_conditions=ic)
    r.get_poses()
    dxu = np.array([[0.3, -0.1, 0.1], [5.0, 1.0, -2.0]])
    r.set_velocities([0, 1, 2], dxu)
    expected_errors = r._validate({})
    thresholded = r._threshold(dxu.copy())
    t = r.TIME_STEP * thresholded[0]
    expected = ic + np.vstack([t * np.cos(ic[2]), t * np.sin(ic[2]), r.TIME_STEP * thresholded[1]])
    expected[2] = np.arctan2(np.sin(expected[2]), np.cos(expected[2]))
    r.step()
    assert r._errors == expected_errors == {"robots_outside_boundaries": 1, "robots_too_close": 1,
                                            "exceeded_actuator_limits": 1}
    np.testing.assert_allclose(r._poses, expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r._velocities, thresholded, rtol=0, atol=1e-15)


def test_call_order_and_argument_checks():
    r = robotarium_of(number_of_robots=2, skip_initialization=True,
                      initial_conditions=np.array([[0.0, 0.5], [0.0, 0.0], [0.0, 0.0]]))
    with pytest.raises(AssertionError, match="call get_poses before calling step"):
        r.step()
    r.get_poses()
    with pytest.raises(AssertionError, match="once per call of step"):
        r.get_poses()
    with pytest.raises(AssertionError, match="must be <= number_of_robots"):
        r.set_velocities(np.arange(3), np.zeros((2, 3)))
    with pytest.raises(AssertionError, match="NumberOfRobots must be an integer"):
        robotarium_of(number_of_robots=2.0)
    with pytest.raises(AssertionError, match="ShowFigure must be a boolean"):
        robotarium_of(number_of_robots=2, show_figure=1)
    with pytest.raises(AssertionError, match="InitialConditions must be a numpy ndarray"):
        robotarium_of(number_of_robots=2, initial_conditions=[[0, 0]])
    # Upstream samples 22 charger slots with random.sample: more robots cannot start.
    with pytest.raises(ValueError):
        robotarium_of(number_of_robots=23, skip_initialization=True)
    with pytest.raises(AssertionError, match="Cannot fit 20 poses"):
        robotarium_of(number_of_robots=20)


def report_of(r):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        r.debug()
    return out.getvalue()


def test_debug_report():
    r = robotarium_of(number_of_robots=2, skip_initialization=True,
                      initial_conditions=np.array([[0.0, 0.5], [0.0, 0.0], [0.0, 0.0]]))
    assert "No errors or warnings in your simulation!" in report_of(r)
    for _ in range(4):
        r.get_poses()
        r.set_velocities(np.arange(2), np.array([[0.0, 0.0], [10.0, 0.0]]))
        r.step()
    report = report_of(r)
    assert report.startswith("Your simulation took approximately 0.13 real seconds")
    assert "No hard errors detected" in report
    assert "WARNING: 4 out of 4 (~100%) timesteps had velocity command(s) exceed" in report
    r._errors["robots_too_close"] = 3
    report = report_of(r)
    assert "Errors detected, your script will NOT run on the Robotarium!" in report
    assert "Simulation had 3 time steps where robots were too close" in report


def test_sim_in_real_time_waits_for_each_time_step(monkeypatch):
    clock = {"now": 100.0, "calls": 0}

    def fake_time():
        clock["calls"] += 1
        clock["now"] += 0.001
        return clock["now"]

    monkeypatch.setattr(robotarium.time, "time", fake_time)
    r = robotarium_of(number_of_robots=1, skip_initialization=True, sim_in_real_time=True,
                      initial_conditions=np.zeros((3, 1)))
    start = clock["now"]
    r.get_poses()
    r.step()
    assert clock["now"] - start >= r.TIME_STEP
    clock["calls"] = 0
    fast = robotarium_of(number_of_robots=1, skip_initialization=True,
                         initial_conditions=np.zeros((3, 1)))
    fast.get_poses()
    fast.step()
    assert clock["calls"] == 1  # the constructor's clock read only


def test_show_figure_draws_with_matplotlib():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    np.random.seed(1)
    random.seed(1)
    r = robotarium_of(number_of_robots=3, show_figure=True, skip_initialization=True)
    assert len(r._robot_handle) == 3
    before = r._robot_handle[0]._patches[0].get_path().vertices.copy()
    r.get_poses()
    r.set_velocities(np.arange(3), np.array([[0.1, 0.1, 0.1], [0.0, 0.0, 0.0]]))
    r.step()
    after = r._robot_handle[0]._patches[0].get_path().vertices
    assert np.abs(after - before).max() > 0.002
    plt.close(r._fig)


def test_distance_sensors_see_obstacles_and_robots():
    np.random.seed(3)
    random.seed(3)
    wall = np.array([[[0.6, -0.5], [0.6, 0.5]]])
    r = robotarium_of(number_of_robots=2, skip_initialization=True, use_distance_sensors=True,
                      obstacles=wall,
                      initial_conditions=np.array([[0.0, -0.6], [0.0, 0.0], [0.0, 0.0]]))
    r.get_poses()
    r.step()
    front = r.get_distances()[3]  # the forward sensor of each robot
    assert abs(front[0] - 0.54) < 0.1 or front[0] == -1
    assert 0.3 < front[1] < 0.6 or front[1] == -1  # robot 0 lies ahead of robot 1
    ends = r.get_distance_endpoints()
    assert ends.shape == (2, 7, 2)


def test_random_helpers_follow_upstreams_draws():
    np.random.seed(9)
    random.seed(9)
    slots = misc.generate_initial_poses(4, width=3.09, height=1.89)
    random.seed(9)
    xs = np.linspace(-3.09 / 2, 3.09 / 2, 11)
    pool = [[x, y, np.pi / 2 if y < 0 else -np.pi / 2] for x in xs for y in (-1.89 / 2, 1.89 / 2)]
    np.testing.assert_array_equal(slots, np.array(random.sample(pool, 4)).T)
    np.random.seed(9)
    poses = misc.generate_random_poses(3, spacing=0.5)
    np.random.seed(9)
    first = np.random.rand(2)
    np.testing.assert_array_equal(poses[:2, 0], (first - 0.5) * np.array([3.0, 1.8]))
    np.random.seed(4)
    L = graph.random_connectedGL(5, 2)
    assert np.allclose(L.sum(axis=1), 0) and np.trace(L) == 2 * (4 + 2)


def test_graph_and_checks():
    assert graph.completeGL(3).tolist() == [[2, -1, -1], [-1, 2, -1], [-1, -1, 2]]
    assert graph.topological_neighbors(graph.cycleGL(5), 0).tolist() == [1, 4]
    assert graph.lineGL(3)[0].tolist() == [1, -1, 0]
    poses = np.array([[0.0, 0.3, 1.0], [0.0, 0.0, 0.0]])
    assert graph.delta_disk_neighbors(poses, 0, 0.3).tolist() == [1]
    done, mask = misc.create_at_position()(np.zeros((3, 2)), np.array([[0.04, 0.2], [0.0, 0.0]]))
    assert not done and mask.tolist() == [True, False]
    done, _ = misc.create_at_pose()(np.array([[0.0], [0.0], [math.pi - 0.05]]),
                                    np.array([[0.0], [0.0], [-math.pi + 0.05]]))
    assert done
    with pytest.raises(AssertionError, match="states must be 3xN"):
        misc.create_at_pose()(np.zeros((2, 1)), np.zeros((3, 1)))
    assert misc.rotation_matrix([0.0, np.pi / 2]).shape == (3, 3, 2)


def test_controllers():
    states = np.array([[0.0, 1.0], [0.0, 0.0], [0.0, np.pi / 2]])
    goals = np.array([[1.0, 1.0], [0.0, 1.0], [0.0, np.pi / 2]])
    dxu = controllers.create_pose_controller_clf()(states, goals)
    assert dxu[0, 0] > 0 and abs(dxu[1, 0]) < 1e-12
    parked = controllers.create_pose_parking_controller_hybrid()(goals, goals)
    np.testing.assert_array_equal(parked, np.zeros((2, 2)))
    hybrid = controllers.create_pose_controller_hybrid()
    state = np.ones(2)
    dxu, state = hybrid(states, goals, state)
    assert dxu.shape == (2, 2) and state.shape == (2,)
    uni = controllers.create_uni_position_controller()(states, goals[:2])
    assert uni.shape == (2, 2)
    back = transformations.create_si_to_uni_dynamics_with_backwards_motion()(
        np.array([[-0.1], [0.0]]), np.zeros((3, 1)))
    assert back[0, 0] < 0 and abs(back[1, 0]) < 1e-12


def test_abc_constants_are_upstreams():
    a = robotarium_abc.ARobotarium
    assert (a.TIME_STEP, a.BASE_LENGTH, a.WHEEL_RADIUS, a.MAX_WHEEL_VELOCITY) == \
        (0.033, 0.11, 0.016, 0.2 / 0.016)
    assert a.BOUNDARIES.tolist() == [-1.6, 1.6, -1.0, 1.0]


@pytest.mark.parametrize("version", ["rps", "rps_v1"])
def test_kernels_equal_their_numpy_references(version):
    # Both drop-ins: the C++ kernels against the plain numpy versions beside them.
    ctl = importlib.import_module(f"endure.{version}.utilities.controllers")
    tr = importlib.import_module(f"endure.{version}.utilities.transformations")
    rng = np.random.default_rng(8)
    states = rng.uniform(-1.5, 1.5, size=(3, 20))
    goals = rng.uniform(-1.5, 1.5, size=(2, 20))
    got = ctl.create_si_position_controller(0.7, 0.9, 0.15)(states[:2], goals)
    np.testing.assert_array_equal(got, ctl._si_position_numpy(states[:2], goals, 0.7, 0.9, 0.15))
    dxi = rng.uniform(-0.2, 0.2, size=(2, 20))
    got = tr.create_si_to_uni_dynamics(0.9, np.pi / 2)(dxi, states)
    np.testing.assert_allclose(got, tr._si_to_uni_numpy(dxi, states, 0.9, np.pi / 2), rtol=0,
                               atol=1e-14)


def test_rows_left_out_do_not_change_the_optimum():
    # Robots spread over the arena: most pair and wall rows cannot bind and are not built.
    rng = np.random.default_rng(21)
    x = misc.generate_random_poses(30, spacing=0.25, width=3.0, height=1.8)
    dxu = np.vstack([rng.uniform(-0.2, 0.2, 30), rng.uniform(-3, 3, 30)])
    d = 0.03
    u = bc.create_uni_barrier_certificate_with_boundary()(dxu, x)
    uni_to_si, _ = transformations.create_uni_to_si_mapping(projection_distance=d)
    _, points = transformations.create_si_to_uni_mapping(projection_distance=d)
    A, b = si_rows(points(x), 0.12 + 2 * d, 150.0, 0.2, False, [-1.6, 1.6, -1.0, 1.0])
    assert_kkt(uni_to_si(dxu, x).reshape(-1, order="F"), uni_to_si(u, x).reshape(-1, order="F"),
               A, b, tol=1e-9)
