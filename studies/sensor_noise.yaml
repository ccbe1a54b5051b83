# Study (b): how much F/T sensor noise the paper's raster tolerates (docs/sweeps.md).
# The paper case with the sensor noise power on a log grid from 1e-6 to 0.2 (the fixture's
# literal reading), 20 noise seeds each. The object disturbance is switched off so that the
# sensor noise alone is measured (with its fixture power 1 the raster breaks even at a sensor
# power of 1e-6). The paper's 200 s (docs/sweeps.md also gives a 60 s run).
base: ../fixtures/paper_peeling.yaml
plant: reduced
duration: 200
set:
  noise.enabled: true
  noise.disturbance_power: 0.0
axes:
  - key: noise.sensor_power
    log_grid: {from: 1.0e-6, to: 0.2, count: 12}
  - key: noise.seed
    range: {from: 1, to: 20}
# The raster holds: the run completes and the X extents and the Z step are within the path
# tolerance (1 cm). The force and settling claims are judged with noise off only.
success:
  - acceptance.checks.path_x_min.pass
  - acceptance.checks.path_x_max.pass
  - acceptance.checks.path_z_step.pass
metrics:
  - rms.y_error_m
  - rms.force_error_x_N
  - rms.force_error_z_N
  - acceptance.checks.path_z_step.value
  - acceptance.checks.path_x_min.value
  - acceptance.checks.force_error_after_switch.value
  - y_regulation.overshoot_percent
