# Base of study (a) (studies/controller_model.yaml): the paper case with a `controller_model`
# section, what the controller believes about the object and the arms; here equal to the
# plant's `object` and `arms`, so that the sweep's axes have keys to change.
# The paper's case (Section 5; Eq. 33-35). SI units; angles in degrees (keys ending in _deg).
# Poses of grasps and tool are in the object frame {O} (COM frame).
gravity: [0, 0, -9.81]
object:
  mass: 10.0                     # m_o [kg]
  inertia: 8.0                   # J_o [kg m^2] about the COM, in {O}
  tool: {position: [-2, 4, 2], rpy_deg: [0, 0, 0]}          # Eq. 34
arms:                            # Eq. 33 and the Section 5 impedance parameters
  - name: arm1
    grasp: {position: [1, -1, 1], rpy_deg: [30, -30, 20]}
    impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}
  - name: arm2
    grasp: {position: [1, 2, 1], rpy_deg: [0, 0, 40]}
    impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}
  - name: arm3
    grasp: {position: [-2, -1, 1], rpy_deg: [-30, 30, -20]}
    impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}

# ---- Closed loop (design §5-7). Axis lists are [x, y, z, rx, ry, rz] of {C}. ----
controller:
  rate: 1000                         # control rate [Hz], zero-order hold between steps
  load_distribution: moore_penrose   # Eq. 23: moore_penrose | weighted (+ distribution_weights)
  hic:                               # Eq. 4 per axis of {C}
    force_axes: [true, false, true, false, false, false]   # X, Z force; Y and rotations position
    mass: [1, 1, 1, 1, 1, 1]         # M_t
    damping: [0, 8, 0, 40, 40, 40]   # D_t (0 on force axes)
    stiffness: [0, 16, 0, 400, 400, 400]   # K_t (critically damped: 2 sqrt(K M) = D)
environment:
  surface: {position: [0, 2, 0], rpy_deg: [0, 0, 0]}   # {C} in {W} (Eq. 35); material at ^C y > 0
  force_coefficient: 2.0e4           # A_f [N s/m^2]
  torque_coefficient: 2.0e3          # A_tau [N s]
  normal_coefficient: 0.0            # A_n [N s/m^2]
task:                                # the raster of Fig. 6, in {C}
  plunge_duration: 2.0               # [s] tangential force references 0
  depth: 0.01                        # ^C y_t^d [m] (world y = 2.01)
  rpy_deg: [0, 0, 0]                 # ^C q_t^d
  force: 20.0                        # |F| [N]
  x_min: -2.0                        # a -X leg ends at ^C x <= x_min [m]
  x_max: 0.0                         # a +X leg ends at ^C x >= x_max [m]
  z_step: 0.2                        # a -Z leg goes this far [m]
simulation:
  duration: 200.0                    # [s]
  output_rate: 100                   # trajectory.csv rows per second [Hz]
  constraint_tolerance: 1.0e-6       # weld error that stops a reference run as diverged
  initial_state: {position: [2, -2, -2], orientation: [1, 0, 0, 0], velocity: [0, 0, 0],
                  angular_velocity: [0, 0, 0]}   # tool on the surface at (0, 2, 0), at rest
  # Odeint error-controlled pair: dopri5 (default), cash_karp54, bogacki_shampine32 or
  # shu_osher32 (3.31 derivative evaluations per 1 ms period here; 7e-10 m from a 1e-13
  # dopri5 run over the 200 s, dopri5 at 1e-10: 6e-11 m with 7 evaluations)
  reduced: {absolute_tolerance: 1.0e-10, relative_tolerance: 1.0e-10, stepper: shu_osher32}
  reference: {accuracy: 1.0e-10, constraint_tolerance: 1.0e-12}         # Simbody
  acceptance:                        # design §7 claims (noise off)
    settling_band: 0.02              # fraction of the depth step
    settling_time: 1.5               # [s]
    overshoot: 0.005                 # fraction of the depth step
    force_window: 1.0                # [s] after each switch
    force_tolerance: 0.02            # fraction of |F|
    path_tolerance: 0.01             # [m]
noise:                               # band-limited white noise (Simulink), design §6
  enabled: true
  seed: 1
  sample_time: 0.1                   # Ts [s]
  sensor_power: 0.2                  # on each of the 6 F/T sensor channels
  disturbance_power: 1.0             # on each of the 6 components of h~_o

# What the controller believes (the plant is `object` and `arms` above).
controller_model:
  object:
    mass: 10.0
    inertia: 8.0
    tool: {position: [-2, 4, 2], rpy_deg: [0, 0, 0]}
  arms:
    - grasp: {position: [1, -1, 1], rpy_deg: [30, -30, 20]}
      impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}
    - grasp: {position: [1, 2, 1], rpy_deg: [0, 0, 40]}
      impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}
    - grasp: {position: [-2, -1, 1], rpy_deg: [-30, 30, -20]}
      impedance: {mass: 1.2, inertia: 1.3, damping: 12, stiffness: 2.3, rot_damping: 10, rot_stiffness: 5}
