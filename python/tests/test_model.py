"""The model's algorithms from Python against each other and against the C++ identities they
implement: the two forward accelerations, the batch path, Eq. 27 and Eq. 11-12, 23, a Model
built from parameters in Python equal to the scenario file's."""
import numpy as np
import pytest

import coop

TOL = dict(rtol=1e-12, atol=1e-12)


def random_states(n, rng):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.hstack([rng.normal(size=(n, 3)), q, rng.normal(size=(n, 6))])


def test_matrix_free_equals_forward_acceleration(model, moving):
    state, inp = moving
    data = coop.Data(model)
    np.testing.assert_allclose(coop.forward_acceleration_matrix_free(model, data, state, inp),
                               coop.forward_acceleration(model, data, state, inp), **TOL)


def test_forward_acceleration_is_eq13_solved(model, moving):
    state, inp = moving
    data = coop.Data(model)
    acceleration = coop.forward_acceleration(model, data, state, inp)
    w = coop.compute_input_wrenches(model, data, state, inp)
    xd = state.twist
    rhs = (w["h_xd"] - w["h_r"] + w["h_od"] - w["tool_wrench_on_com"] + w["h_x_tilde"] - w["h_g"]
           - data.C @ xd - data.D @ xd - data.K @ data.pose_error)
    np.testing.assert_allclose(data.H @ acceleration, rhs, rtol=1e-12, atol=1e-10)


def test_batch_equals_single_calls(model, moving):
    _, inp = moving
    rng = np.random.default_rng(1)
    states = random_states(50, rng)
    data = coop.Data(model)
    for matrix_free in (False, True):
        batch = coop.forward_acceleration_batch(model, states, inp, matrix_free=matrix_free)
        assert batch.shape == (50, 6)
        for row, expected in zip(states, batch):
            single = coop.forward_acceleration(model, data, coop.ObjectState.from_array(row), inp)
            np.testing.assert_allclose(single, expected, **TOL)
    # a Fortran-ordered or integer-free view works the same (copied to C order)
    np.testing.assert_allclose(coop.forward_acceleration_batch(model, np.asfortranarray(states)),
                               coop.forward_acceleration_batch(model, states), **TOL)
    assert coop.forward_acceleration_batch(model, np.zeros((0, 13))).shape == (0, 6)


def test_storage_function_is_eq27(model, moving):
    state, inp = moving
    data = coop.Data(model)
    storage = coop.compute_storage_function(model, data, state, inp)
    xd, e = state.twist, data.pose_error
    expected = 0.5 * xd @ data.H @ xd + 0.5 * e @ data.K @ e + state.position @ data.h_g[:3]
    assert storage == pytest.approx(expected, rel=1e-12)
    assert data.storage == storage


def test_grasp_wrenches_balance_the_object(model, moving):
    """Eq. 38 with Eq. 11: the grasp wrenches, the tool wrench and gravity accelerate the
    object: G h - J_e^T h_e + h~_o + [m_o g; 0] = M_o xdd + [0; w x J_o w]."""
    state, inp = moving
    data = coop.Data(model)
    acceleration, h = coop.forward_dynamics(model, data, state, inp)
    np.testing.assert_allclose(
        coop.compute_grasp_wrenches(model, coop.Data(model), state, inp, acceleration), h, **TOL)
    G = coop.grasp_matrix(data.grasp_points)
    assert G.shape == (6, 18)
    np.testing.assert_allclose(G @ h.ravel(), coop.apply_grasp_matrix(data.grasp_points, h.ravel()),
                               **TOL)
    w = state.twist[3:]
    J_o = data.J_o_W
    lhs = G @ h.ravel() - data.tool_wrench_on_com + inp.object_disturbance - data.h_g
    rhs = np.concatenate([model.object.mass * acceleration[:3],
                          J_o @ acceleration[3:] + np.cross(w, J_o @ w)])
    np.testing.assert_allclose(lhs, rhs, rtol=1e-10, atol=1e-10)


def test_pseudo_inverses_and_projector(model, moving):
    state, inp = moving
    data = coop.Data(model)
    coop.compute_arm_kinematics(model, data, state, inp)
    p = data.grasp_points
    h_o = np.array([1.0, -2.0, 3.0, 0.5, 0.1, -0.7])
    G = coop.grasp_matrix(p)
    G_plus = coop.grasp_pseudo_inverse(p)
    np.testing.assert_allclose(G_plus, np.linalg.pinv(G), rtol=1e-10, atol=1e-12)
    h = coop.apply_grasp_pseudo_inverse(p, h_o)
    np.testing.assert_allclose(h, G_plus @ h_o, **TOL)
    np.testing.assert_allclose(G @ h, h_o, rtol=1e-12, atol=1e-12)
    weights = np.stack([np.eye(6)] * 3)
    np.testing.assert_allclose(coop.apply_weighted_grasp_pseudo_inverse(p, weights, h_o), h,
                               rtol=1e-10, atol=1e-12)
    weights[1] *= 4.0
    h_w = coop.apply_weighted_grasp_pseudo_inverse(p, weights, h_o)
    np.testing.assert_allclose(G @ h_w, h_o, rtol=1e-12, atol=1e-12)
    P = coop.internal_wrench_projector(p)
    np.testing.assert_allclose(P, np.eye(18) - G_plus @ G, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(coop.apply_internal_wrench_projector(p, h), 0.0, atol=1e-12)
    squeeze = h_w - h
    np.testing.assert_allclose(coop.apply_internal_wrench_projector(p, squeeze), P @ squeeze,
                               rtol=1e-10, atol=1e-12)


def test_tool_jacobian(model, moving):
    state, inp = moving
    data = coop.Data(model)
    wrenches = coop.compute_input_wrenches(model, data, state, inp)
    J_e = coop.tool_jacobian(data.p_ot)
    np.testing.assert_allclose(J_e.T @ inp.tool_wrench, wrenches["tool_wrench_on_com"], **TOL)
    printed = coop.tool_jacobian_as_printed(data.p_ot)
    np.testing.assert_allclose(printed[:3, 3:], -J_e[:3, 3:], **TOL)


def test_model_from_python_parameters_equals_the_scenario(model, moving):
    """fixtures/paper_peeling.yaml typed in as parameters."""
    def rpy(deg):
        r, p, y = np.radians(deg) / 2
        return [np.cos(r) * np.cos(p) * np.cos(y) + np.sin(r) * np.sin(p) * np.sin(y),
                np.sin(r) * np.cos(p) * np.cos(y) - np.cos(r) * np.sin(p) * np.sin(y),
                np.cos(r) * np.sin(p) * np.cos(y) + np.sin(r) * np.cos(p) * np.sin(y),
                np.cos(r) * np.cos(p) * np.sin(y) - np.sin(r) * np.sin(p) * np.cos(y)]
    impedance = dict(mass=1.2, inertia=1.3, damping=12, stiffness=2.3, rot_damping=10,
                     rot_stiffness=5)
    arms = [coop.ArmParameters(name=f"arm{i + 1}", grasp=[*p, *rpy(a)], **impedance)
            for i, (p, a) in enumerate([([1, -1, 1], [30, -30, 20]), ([1, 2, 1], [0, 0, 40]),
                                        ([-2, -1, 1], [-30, 30, -20])])]
    built = coop.Model(coop.ObjectParameters(mass=10.0, inertia=8.0, tool=[-2, 4, 2, 1, 0, 0, 0]),
                       arms, gravity=[0, 0, -9.81])
    assert built.num_arms == 3
    assert [a.name for a in built.arms] == ["arm1", "arm2", "arm3"]
    np.testing.assert_allclose(built.arms[0].grasp, model.arms[0].grasp, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(built.arms[2].damping, 12 * np.eye(3))
    state, inp = moving
    np.testing.assert_allclose(coop.forward_acceleration(built, coop.Data(built), state, inp),
                               coop.forward_acceleration(model, coop.Data(model), state, inp),
                               rtol=1e-12, atol=1e-13)


def test_arm_data_and_properties(model, moving):
    state, inp = moving
    data = coop.Data(model)
    coop.compute_arm_motions(model, data, state, inp)
    arm = data.arm(1)
    np.testing.assert_allclose(arm["p_oi"], data.grasp_points[1], **TOL)
    np.testing.assert_allclose(arm["actual"]["pose"][:3], state.position + data.grasp_points[1],
                               **TOL)
    with pytest.raises(IndexError):
        data.arm(3)
    assert state.pose.shape == (7,) and state.twist.shape == (6,)
    state_copy = coop.ObjectState.from_array(state.to_array())
    np.testing.assert_array_equal(state_copy.to_array(), state.to_array())
