"""The bindings against `coop eval`'s JSON (the C++ evaluation): every term at the paper's
moving state, to 1e-12."""
import numpy as np
import pytest

import coop

TOL = dict(rtol=1e-12, atol=1e-12)


def test_every_term_matches_coop_eval(model, moving, eval_json):
    state, inp = moving
    reduced = eval_json["reduced"]
    assert eval_json["arms"] == model.num_arms == 3
    # Each algorithm on a fresh Data: every one runs its own prerequisites.
    cases = {
        "H": lambda d: coop.compute_inertia_matrix(model, d, state, inp),
        "C": lambda d: coop.compute_coriolis_matrix(model, d, state, inp),
        "C_paper": lambda d: coop.compute_coriolis_matrix_as_printed(model, d, state, inp),
        "D": lambda d: coop.compute_damping_matrix(model, d, state, inp),
        "K": lambda d: coop.compute_stiffness_matrix(model, d, state, inp),
        "h_xd": lambda d: coop.compute_input_wrenches(model, d, state, inp)["h_xd"],
        "h_r": lambda d: coop.compute_input_wrenches(model, d, state, inp)["h_r"],
        "h_od": lambda d: coop.compute_input_wrenches(model, d, state, inp)["h_od"],
        "h_g": lambda d: coop.compute_input_wrenches(model, d, state, inp)["h_g"],
        "acceleration": lambda d: coop.forward_acceleration(model, d, state, inp),
        "grasp_wrenches": lambda d: coop.forward_dynamics(model, d, state, inp)[1],
        "storage": lambda d: coop.compute_storage_function(model, d, state, inp),
    }
    for key, compute in cases.items():
        np.testing.assert_allclose(compute(coop.Data(model)), np.array(reduced[key]), **TOL,
                                   err_msg=key)
    assert set(cases) == set(reduced), "a term of coop eval is not compared"


def test_data_holds_the_terms_after_forward_dynamics(model, moving, eval_json):
    state, inp = moving
    data = coop.Data(model)
    acceleration, grasp_wrenches = coop.forward_dynamics(model, data, state, inp)
    reduced = eval_json["reduced"]
    for key, value in {"H": data.H, "C": data.C, "D": data.D, "K": data.K, "h_xd": data.h_xd,
                       "h_r": data.h_r, "h_od": data.h_od, "h_g": data.h_g,
                       "acceleration": data.acceleration,
                       "grasp_wrenches": data.grasp_wrenches}.items():
        np.testing.assert_allclose(value, np.array(reduced[key]), **TOL, err_msg=key)
    np.testing.assert_array_equal(acceleration, data.acceleration)
    np.testing.assert_array_equal(grasp_wrenches, data.grasp_wrenches)


def test_state_built_from_numpy_equals_the_state_file(model, moving, eval_json):
    """The numpy constructors: the state file's numbers typed in by hand."""
    state = coop.ObjectState(
        pose=[2.05, -1.97, -2.02, 0.996306620476, 0.052305597522, -0.043604666385,
              0.052305597522],
        twist=np.array([0.1, -0.05, 0.02, 0.3, -0.2, 0.5]))
    desired = coop.Motion(pose=[2, -2, -2, 1, 0, 0, 0], twist=[0.1, 0, 0, 0, 0, 0.1],
                          acceleration=[0.2, 0, -0.1, 0, 0.1, 0])
    inp = coop.CooperativeInput(
        3, desired=desired,
        arm_wrenches=[[1, 2, 32.7, 0.1, 0, 0], [-1, 0, 32.7, 0, 0.2, 0], [0, -2, 32.7, 0, 0, -0.1]],
        tool_wrench=[-20, 4, 0, 0, 2, 0])
    file_state, file_input = moving
    np.testing.assert_array_equal(state.to_array(), file_state.to_array())
    np.testing.assert_array_equal(inp.arm_wrenches, file_input.arm_wrenches)
    np.testing.assert_array_equal(inp.desired.pose, file_input.desired.pose)
    acceleration = coop.forward_acceleration(model, coop.Data(model), state, inp)
    np.testing.assert_allclose(acceleration, eval_json["reduced"]["acceleration"], **TOL)


def test_reference_matches_coop_eval(model, moving, eval_json):
    state, inp = moving
    reference = eval_json["reference"]
    for result in (coop.evaluate_reference(model, state, inp),
                   coop.ReferenceModel(model).evaluate(state, inp)):
        np.testing.assert_allclose(result["acceleration"], reference["acceleration"], **TOL)
        np.testing.assert_allclose(result["grasp_wrenches"], reference["grasp_wrenches"], **TOL)
        assert result["constraint_error"] == pytest.approx(reference["constraint_error"],
                                                           abs=1e-15)
        # and the reduced model agrees with the closed chain (the project's central claim)
        np.testing.assert_allclose(result["acceleration"], eval_json["reduced"]["acceleration"],
                                   rtol=1e-8, atol=1e-9)


def test_model_bound_objects_keep_their_model(model):
    # Controller and ReferenceModel hold the Model they were built for (it lives as long as they do).
    assert coop.ReferenceModel(model).model is model
    assert coop.Controller(model, coop.ControllerParameters()).model is model
