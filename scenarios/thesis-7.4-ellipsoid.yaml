# thesis-7.4-ellipsoid: six agents find the level surface C = 20 of an ellipsoidal field and
# track a line of curvature on it (Sec. 7.4, Fig. 40 and 41).
#
# z = 20 ((x/4.5)^2 + (y/3.5)^2 + (z/6)^2): the level surface C = 20 is the ellipsoid with those
# semi-axes; the centre starts at (4.3, 0, 0), 0.2 inside it. The thesis gives no semi-axes: ours
# make the horizontal ellipse through the start the line of curvature of larger |kappa| along its
# whole length (the longest axis vertical keeps the umbilics off it). Noise and gains as
# thesis-7.4-cylinder. DEPARTS FROM THE THESIS: the in-plane agents are 1.5 apart, not 0.6. On this
# ellipsoid the curvature's height differences across a 0.6 triangle are well below the 5% noise
# of one reading, and the principal frame turns along the path, so the curvature fit cannot
# average for long: at 0.6 the median |direction error| is 35 degrees and 32% of steps are within
# +-20 (in process, 20 seeds). The height signal grows with the square of the side (6x at 1.5).
# Thesis outcome (Fig. 40, 41): the centre converges to C = 20 and follows the line of curvature;
# the principal-direction error stays within +-20 degrees.
# Measured over 40 seeds, each run's second half (the same figures in process and over processes:
# `swarm sweep thesis-7.4-ellipsoid --seeds 40`, `--mode dds` episode by episode;
# sim_surface_seeds_tests with SWARM_SURFACE_SEEDS=40): median |z(r_c) - C| 0.170, the median
# run's |direction error| 6.5 degrees (the worst 11.3), the median run keeps 99.8% of its steps
# within +-20; 32 of 40 runs keep at least 90%, the worst 74.8%.
name: thesis-7.4-ellipsoid
description: Thesis Sec. 7.4 (Fig. 40, 41), six agents track a line of curvature on an ellipsoid z = 20
seed: 1

field: {kind: ellipsoid3d, center: [0, 0, 0], semi_axes: [4.5, 3.5, 6], level: 20}
noise: {kind: relative, percent: 5, distribution: gaussian}
agents:
  count: 6
  region: {min: [4.3, 0, 0], max: [4.3, 0, 0]}  # the formation centre's start

strategy:
  type: surface_curve
  level: 20
  speed: 0.05
  mu: 2
  level_gain: 0.2
  side: 1.5  # the thesis's 0.6 gives 35 degrees at 5% noise (see above)
  normal_offset: 0.3
  orientation_deg: 22.5
  smoothing: 0.01
  V: 0.01
  start_direction_deg: 30

clock: {dt: 0.1}
stop: {max_steps: 800}
