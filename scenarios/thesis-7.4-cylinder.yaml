# thesis-7.4-cylinder: six agents find the level surface C = 20 of a cylindrical field and track
# a line of curvature on it (Sec. 7.4, Fig. 39 and 41).
#
# z = 20 (x^2 + y^2) / 4.5^2: the level surface C = 20 is the cylinder of radius 4.5 about the z
# axis; the formation centre starts at (4.3, 0, 0), "-0.2 off the desired level surface". Six
# agents in the Fig. 38 layout: three in the tangent plane 0.6 apart (a triangle), two on the
# normal line, one at the centre; the in-plane agent 1 kept pi/8 from the estimated principal
# direction. 5% i.i.d. Gaussian noise. The tracked line of curvature is the one of larger
# |kappa|: a horizontal circle of the cylinder. The thesis gives no speed, gains or start
# heading: speed 0.05 per step, mu = 2, f(z) = 0.2 (z - C), heading 30 degrees above the
# horizontal. The level offset an error d in kappa_n holds is d / (gain |grad z|) (eq. (133) at
# rest), so the gain is large enough for a 0.2 error in kappa_n to cost 0.1 in z; V = 0.01 lets
# the filter's z follow the readings (with V = 1e-4 a small error in the tangential gradient
# biases z by ~2 as the centre moves).
# One reading's noise is 8x the curvature's height signal across the formation, so the curvature
# fit keeps a long memory: smoothing 0.001 (about 1000 steps). The cylinder's principal frame
# does not change along its circle, so a long memory costs nothing; the run is 2000 steps (3.5
# laps) so that the second half is settled. With smoothing 0.01 and 800 steps the direction
# error was 36 degrees (median), 33% of steps within +-20.
# Thesis outcome (Fig. 39, 41): the centre converges to C = 20 and follows a circle; the
# principal-direction error stays within +-20 degrees.
# Measured over 40 seeds, each run's second half (the same figures in process and over processes:
# `swarm sweep thesis-7.4-cylinder --seeds 40`, and `--mode dds` gives them episode by episode;
# sim_surface_seeds_tests with SWARM_SURFACE_SEEDS=40): median |z(r_c) - C| 0.165, the median
# run's |direction error| 3.8 degrees (the worst run's 9.6), the median run keeps 100% of its
# steps within +-20 (the thesis's band, at its 5% noise) and every run at least 95.8%.
name: thesis-7.4-cylinder
description: Thesis Sec. 7.4 (Fig. 39, 41), six agents track a line of curvature on the cylinder z = 20
seed: 1

field: {kind: cylinder3d, center: [0, 0, 0], radius: 4.5, level: 20}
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
  side: 0.6
  normal_offset: 0.3
  orientation_deg: 22.5
  smoothing: 0.001
  V: 0.01
  start_direction_deg: 30

clock: {dt: 0.1}
stop: {max_steps: 2000}
