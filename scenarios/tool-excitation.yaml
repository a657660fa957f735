# Tool identification (beyond the thesis, which assumes the tool's inertia known): the UR5 with
# the spray gun turns its wrist and arm through a 10 s multi-sine excitation; the F/T readings
# (with noise, bias, drift and the sensor's low-pass) and the estimated sensor motion are logged
# to identification.csv, and mass, centre of mass, inertia and sensor offset are fitted by least
# squares on the regressor of thesis eq. (2.6). The fit is compared with the tool file.
name: tool-excitation
description: "UR5 + spray gun: 10 s excitation, then least-squares identification of the tool."
type: tool_excitation
robot: ur5
tool: spray_gun
controller_rate: 1000
cell: {seed: 1}
excitation:
  duration: 10            # s
  amplitude_scale: 1.0
  # Limits from what the fit is for, the tool compensation (thesis eq. 2.3-2.8) with its
  # deadbands (1 N, 0.1 N·m): an error that leaves less than half a deadband of gravity residual
  # is invisible to the admittance. Mass: 2 % of 2 kg is 0.39 N (< 0.5 N). COM: 2.5 mm at 2 kg is
  # 0.049 N·m (< 0.05 N·m). Measured (seeds 1-3): 0.05-0.06 % and 0.46 mm.
  max_mass_error_percent: 2
  max_com_error_mm: 2.5
  sensing:
    estimator: {snap_density: 1.0e8, angular_snap_density: 1.0e8, position_noise: 1.0e-6, orientation_noise: 1.0e-6}
