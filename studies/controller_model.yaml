# Study (a): the paper case under controller model errors (docs/sweeps.md). The plant stays
# the paper's; the controller's object mass and inertia are off by a factor U(0.8, 1.2) and
# each of its three grasp positions by U(-1 cm, 1 cm) per component, 400 random draws, noise
# off. Which errors keep the acceptance claims (settling, overshoot, force after each switch,
# raster path)? The report bins each error and gives the success rate per bin.
base: paper_controller_model.yaml
plant: reduced
seed: 2026
samples: 400
set:
  noise.enabled: false
axes:
  - key: controller_model.object.mass
    change: relative
    uniform: {low: 0.8, high: 1.2}
  - key: controller_model.object.inertia
    change: relative
    uniform: {low: 0.8, high: 1.2}
  - key: 'controller_model.arms[0].grasp.position'
    change: add
    uniform: {low: -0.01, high: 0.01}
  - key: 'controller_model.arms[1].grasp.position'
    change: add
    uniform: {low: -0.01, high: 0.01}
  - key: 'controller_model.arms[2].grasp.position'
    change: add
    uniform: {low: -0.01, high: 0.01}
success: [acceptance.passed]
metrics:
  - acceptance.checks.y_settling_time.value
  - acceptance.checks.y_overshoot.value
  - acceptance.checks.force_error_after_switch.value
  - acceptance.checks.path_z_step.value
  - rms.y_error_m
  - rms.force_error_x_N
  - internal_wrench.max_measured
