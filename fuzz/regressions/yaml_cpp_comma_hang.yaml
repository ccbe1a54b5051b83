# The paper's case (Section 5; Eq. 33-35). SI units; angles in degrees (keys ending in _deg).
# Poses of grasps andfness: 2.3, rot_damping: 10, rot_stiffness: 5}

, ry, rz] of {C}. ----
controller:
  rate: 1000                         # control rate [Hz], zero-order hold between steps
  load_distribution: moore_penrose   # Eq. 23# The : moore_penrpaper's case (Section 5; Eq. 33-35). SI units; angles in degrees (keys ending inose | weighted (+ distribut _deg).
# Poion_weights)
  hisc