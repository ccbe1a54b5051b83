"""Bad input from Python: an exception naming the argument (TypeError for what is not an array
of numbers, ValueError for shapes, NaN, non-unit quaternions, arm counts), never a crash;
scenario file errors carry the CLI's one-line message."""
import numpy as np
import pytest

import coop

from conftest import run_coop


@pytest.mark.parametrize("pose, error, words", [
    ([0, 0, 0, 1, 0, 0], ValueError, ["pose", "shape (7,)", "(6,)"]),
    (np.zeros((7, 1)), ValueError, ["pose", "shape (7,)", "(7, 1)"]),
    ([0, 0, np.nan, 1, 0, 0, 0], ValueError, ["pose", "not finite"]),
    ([0, 0, np.inf, 1, 0, 0, 0], ValueError, ["pose", "not finite"]),
    ([0, 0, 0, 1, 1, 0, 0], ValueError, ["pose", "unit quaternion", "norm 1.41"]),
    ([0, 0, 0, 0, 0, 0, 0], ValueError, ["pose", "unit quaternion"]),
    (["a"] * 7, TypeError, ["pose", "real numbers"]),
    (np.zeros(7, dtype=complex), TypeError, ["pose", "complex"]),
    (np.ones(7, dtype=bool), TypeError, ["pose", "bool"]),
    ("0000000", TypeError, ["pose"]),
    ({"p": 1}, TypeError, ["pose"]),
])
def test_object_state_pose(pose, error, words):
    with pytest.raises(error) as info:
        coop.ObjectState(pose=pose)
    for word in words:
        assert word in str(info.value)


def test_nearly_unit_quaternion_is_normalized():
    state = coop.ObjectState(pose=[0, 0, 0, 1 + 1e-7, 0, 0, 0])
    assert np.linalg.norm(state.orientation) == pytest.approx(1.0, abs=1e-15)
    assert coop.ObjectState(pose=np.arange(7, dtype=np.int32) * 0 + [0, 0, 0, 1, 0, 0, 0]).pose[3] == 1


@pytest.mark.parametrize("setter, value, words", [
    ("twist", [0.0] * 5, ["twist", "(6,)"]),
    ("twist", [0.0] * 5 + [np.nan], ["twist", "not finite"]),
    ("position", [[1, 2, 3]], ["position", "(3,)"]),
    ("orientation", [2, 0, 0, 0], ["orientation", "unit quaternion"]),
])
def test_state_setters(setter, value, words):
    state = coop.ObjectState()
    with pytest.raises(ValueError) as info:
        setattr(state, setter, value)
    for word in words:
        assert word in str(info.value)
    np.testing.assert_array_equal(state.to_array(), [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0])


def test_input_shapes_and_counts(model, moving):
    with pytest.raises(ValueError, match="arm_wrenches: expected shape \\(3, 6\\), got \\(2, 6\\)"):
        coop.CooperativeInput(3, arm_wrenches=np.zeros((2, 6)))
    with pytest.raises(ValueError, match="tool_wrench.*not finite"):
        coop.CooperativeInput(3, tool_wrench=[np.nan] * 6)
    with pytest.raises(TypeError, match="arm_disturbances"):
        coop.CooperativeInput(3, arm_disturbances=[["x"] * 6] * 3)
    with pytest.raises(ValueError, match="num_arms"):
        coop.CooperativeInput(0)
    with pytest.raises(ValueError, match="num_arms"):
        coop.CooperativeInput(-5)
    inp = coop.CooperativeInput(3)
    with pytest.raises(ValueError, match="arm_wrenches"):
        inp.arm_wrenches = np.zeros((3, 5))
    state, _ = moving
    wrong = coop.CooperativeInput(2)
    data = coop.Data(model)
    for call in (coop.forward_acceleration, coop.forward_dynamics, coop.compute_reduced_model,
                 coop.compute_storage_function, coop.compute_input_wrenches,
                 coop.compute_inertia_matrix):
        with pytest.raises(ValueError, match="input: sized for 2 arms, the model has 3"):
            call(model, data, state, wrong)
    with pytest.raises(ValueError, match="input: sized for 2 arms"):
        coop.forward_acceleration_batch(model, np.zeros((1, 13)), wrong)
    with pytest.raises(ValueError, match="input: sized for 2 arms"):
        coop.evaluate_reference(model, state, wrong)


def test_data_of_another_model(model, moving, scenario_path):
    state, inp = moving
    other = coop.load_scenario(scenario_path).model  # equal parameters, another object
    with pytest.raises(ValueError, match="data: was constructed for another model"):
        coop.forward_acceleration(model, coop.Data(other), state, inp)
    with pytest.raises(TypeError):
        coop.forward_acceleration(model, None, state, inp)
    with pytest.raises(TypeError):
        coop.forward_acceleration(model, coop.Data(model), state.to_array(), inp)


def test_batch_rows(model):
    states = np.zeros((4, 13))
    states[:, 3] = 1.0
    states[2, 4] = 0.5
    with pytest.raises(ValueError, match=r"states\[2\].*unit quaternion"):
        coop.forward_acceleration_batch(model, states)
    states[2, 4] = 0.0
    states[3, 9] = np.nan
    with pytest.raises(ValueError, match=r"states\[3\]: not finite \(column 9\)"):
        coop.forward_acceleration_batch(model, states)
    with pytest.raises(ValueError, match=r"states: expected shape \(n, 13\), got \(4, 12\)"):
        coop.forward_acceleration_batch(model, np.zeros((4, 12)))
    with pytest.raises(ValueError, match=r"states: expected shape \(n, 13\), got \(13,\)"):
        coop.forward_acceleration_batch(model, np.zeros(13))
    with pytest.raises(TypeError, match="states"):
        coop.forward_acceleration_batch(model, np.array([["1"] * 13]))


def test_model_parameters():
    arm = coop.ArmParameters(grasp=[1, 0, 0, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="object.mass"):
        coop.Model(coop.ObjectParameters(mass=-1.0), [arm])
    with pytest.raises(ValueError, match="arms: at least one arm"):
        coop.Model(coop.ObjectParameters(), [])
    with pytest.raises(ValueError, match=r"arms\[0\].impedance.damping"):
        coop.Model(coop.ObjectParameters(), [coop.ArmParameters(damping=-1.0)])
    with pytest.raises(ValueError, match="inertia: expected shape \\(3, 3\\)"):
        coop.ObjectParameters(inertia=np.eye(2))
    with pytest.raises(ValueError, match="gravity"):
        coop.Model(coop.ObjectParameters(), [arm], gravity=[0, 0])


def test_grasp_functions():
    p = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    with pytest.raises(ValueError, match=r"p_oi: expected shape \(n, 3\)"):
        coop.grasp_matrix(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="p_oi: at least one point"):
        coop.grasp_matrix(np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"h: expected shape \(12,\)"):
        coop.apply_grasp_matrix(p, np.zeros(6))
    with pytest.raises(ValueError, match=r"weights: expected shape \(2, 6, 6\)"):
        coop.apply_weighted_grasp_pseudo_inverse(p, np.stack([np.eye(6)]), np.zeros(6))
    weights = np.stack([np.eye(6), -np.eye(6)])
    with pytest.raises(ValueError, match=r"weights\[1\]: must be symmetric positive definite"):
        coop.apply_weighted_grasp_pseudo_inverse(p, weights, np.zeros(6))


def test_controller_parameters(model):
    with pytest.raises(ValueError, match="distribution"):
        coop.ControllerParameters(distribution="fair")
    with pytest.raises(ValueError, match="controller.rate"):
        coop.Controller(model, coop.ControllerParameters(rate=0.0))
    with pytest.raises(ValueError, match="distribution_weights"):
        coop.Controller(model, coop.ControllerParameters(distribution="weighted"))
    with pytest.raises(ValueError, match="mass: expected shape"):
        coop.ControllerParameters(mass=[1, 2])
    controller = coop.Controller(model, coop.ControllerParameters())
    with pytest.raises(ValueError, match="tool_wrench"):
        controller.step(0.0, coop.ObjectState(), [0.0] * 5, coop.ToolReference())
    with pytest.raises(ValueError, match="t: not finite"):
        controller.step(float("nan"), coop.ObjectState(), [0.0] * 6, coop.ToolReference())
    with pytest.raises(ValueError, match="input: sized for 1 arms"):
        controller.input_at(0.0, coop.CooperativeInput(1))


def test_load_scenario_error_is_the_cli_line(tmp_path, coop_executable, state_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("object: {mass: -1, inertia: 8, tool: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}}\n"
                   "arms: [{grasp: {position: [1, 0, 0], rpy_deg: [0, 0, 0]}}]\n")
    for path in (str(bad), str(tmp_path / "missing.yaml")):
        with pytest.raises(coop.InputError) as info:
            coop.load_scenario(path)
        done = run_coop(coop_executable, "eval", path, "--state", state_path)
        assert done.returncode == 2
        assert done.stderr == f"coop: error: {info.value}\n"
        assert isinstance(info.value, ValueError)
        assert info.value.file == path
    assert info.value.key == ""  # the missing file: the file as a whole
    with pytest.raises(coop.InputError) as info:
        coop.load_scenario(str(bad))
    assert info.value.key == "object.mass"


def test_load_state_error_is_the_cli_line(tmp_path, coop_executable, scenario_path, model):
    bad = tmp_path / "state.yaml"
    bad.write_text("object: {position: [0, 0, 0], orientation: [2, 0, 0, 0], velocity: [0, 0, 0],"
                   " angular_velocity: [0, 0, 0]}\n")
    with pytest.raises(coop.InputError) as info:
        coop.load_state(str(bad), model)
    done = run_coop(coop_executable, "eval", scenario_path, "--state", str(bad))
    assert done.returncode == 2
    assert done.stderr == f"coop: error: {info.value}\n"


def test_simulate_arguments(scenario_path, tmp_path):
    with pytest.raises(ValueError, match="plant: expected 'reduced' or 'reference'"):
        coop.simulate(scenario_path, plant="exact")
    with pytest.raises(ValueError, match="duration"):
        coop.simulate(scenario_path, duration=-1.0)
    with pytest.raises(ValueError, match="duration"):
        coop.simulate(scenario_path, duration=float("nan"))
    with pytest.raises(ValueError, match="seed"):
        coop.simulate(scenario_path, duration=0.01, seed=-3)
    with pytest.raises(TypeError):
        coop.simulate(scenario_path, duration="long")
    with pytest.raises(coop.InputError, match="missing.yaml"):
        coop.simulate(str(tmp_path / "missing.yaml"))


@pytest.mark.parametrize("call", [
    lambda m: coop.Data(None),
    lambda m: coop.ReferenceModel(None),
    lambda m: coop.Controller(None, coop.ControllerParameters()),
    lambda m: coop.forward_acceleration(None, coop.Data(m), coop.ObjectState(),
                                        coop.CooperativeInput(3)),
    lambda m: coop.forward_acceleration_batch(None, np.zeros((1, 13))),
    lambda m: coop.evaluate_reference(None, coop.ObjectState(), coop.CooperativeInput(3)),
    lambda m: coop.load_state("state.yaml", None),
    lambda m: coop.Model(coop.ObjectParameters(), [None]),
    lambda m: coop.CooperativeInput(3, desired=5),
    lambda m: coop.CooperativeInput(3, desired=np.zeros(7)),
    lambda m: setattr(coop.CooperativeInput(3), "desired", None),
    lambda m: coop.simulate(None),
    lambda m: coop.compute_grasp_wrenches(m, coop.Data(m), coop.ObjectState(), None, "a"),
])
def test_wrong_argument_types(model, call):
    """None or another type where a coop object is expected: TypeError, not a crash."""
    with pytest.raises(TypeError):
        call(model)
