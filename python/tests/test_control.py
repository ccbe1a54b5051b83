"""The controller step from Python against the equations it implements (Eq. 22, 23) and the
model's own functions."""
import numpy as np

import coop

TOL = dict(rtol=1e-12, atol=1e-12)


def test_controller_step_eq22_eq23(scenario, model, moving):
    controller = coop.Controller(scenario)
    parameters = controller.parameters
    assert parameters.rate == 1000.0 and controller.period == 1e-3
    assert parameters.force_axes == [True, False, True, False, False, False]
    state, _ = moving
    h_e = np.array([-20.0, 4.0, 0.0, 0.0, 2.0, 0.0])
    reference = coop.ToolReference(pose=[0, 0.01, 0, 1, 0, 0, 0], wrench=[20, 0, 0, 0, 0, 0])
    out = controller.step(0.0, state, h_e, reference)
    # Eq. 22 on the object model: H_o xdd + [0; w x J_o w] + h_g + J_e^T h_e
    data = coop.Data(model)
    coop.compute_arm_motions(model, data, state)
    wrenches = coop.compute_input_wrenches(model, data, state, coop.CooperativeInput(3,
                                           tool_wrench=h_e))
    xdd = out["object_acceleration_target"]
    w, J_o = state.twist[3:], data.J_o_W
    h_o = (np.concatenate([model.object.mass * xdd[:3], J_o @ xdd[3:] + np.cross(w, J_o @ w)])
           + wrenches["h_g"] + wrenches["tool_wrench_on_com"])
    np.testing.assert_allclose(out["object_wrench_target"], h_o, rtol=1e-12, atol=1e-11)
    # Eq. 23: h^d = G^+ h_o^t
    np.testing.assert_allclose(out["arm_wrenches"].ravel(),
                               coop.apply_grasp_pseudo_inverse(data.grasp_points, h_o),
                               rtol=1e-11, atol=1e-11)
    # the plants' input: desired motion from the target segment, h_i^d held
    inp = controller.input_at(0.0005)
    np.testing.assert_array_equal(inp.arm_wrenches, out["arm_wrenches"])
    np.testing.assert_allclose(inp.desired.pose, controller.desired_at(0.0005).pose, **TOL)
    np.testing.assert_allclose(controller.output()["object_wrench_target"],
                               out["object_wrench_target"], **TOL)
    # a loop closed in Python around the reduced model runs
    acceleration = coop.forward_acceleration(model, data, state, inp)
    assert np.all(np.isfinite(acceleration))


def test_controller_from_parameters(model, moving):
    state, _ = moving
    p = coop.ControllerParameters(rate=500, force_axes=[False] * 6, mass=[1] * 6,
                                  damping=[8] * 6, stiffness=[16] * 6,
                                  constraint_frame=[0, 2, 0, 1, 0, 0, 0], distribution="weighted",
                                  weights=np.stack([np.eye(6)] * 3))
    controller = coop.Controller(model, p)
    assert controller.period == 1 / 500 and p.distribution == "weighted"
    out = controller.step(0.0, state, np.zeros(6), coop.ToolReference())
    assert out["arm_wrenches"].shape == (3, 6)
    assert len(out["arm_desired"]) == 3
