# The KITTI recording car (VW Passat, HDL-64E on the roof about 1.73 m above the road) that recorded
# ../shared/data/semantickitti-00, as far as the terrain-adaptive 3D obstacle detection needs it
# (doc/terrain3d.md). The base frame lies on the road under the lidar; footprint: a 4.8 m x 1.8 m car body,
# the lidar about 0.3 m behind its middle. The points are in the lidar frame: no sensor file here.
name: kitti-car
wheel_radius: 0.32
max_step_up: 0.05
max_step_down: 0.05
max_slope: 0.25
# Stopping: as data/robots/casia_vehicle.yaml (a passenger car in a 50 km/h city: 13.9 m/s, 6 m/s^2 firm
# braking on dry asphalt, 0.5 s from detection to full brake pressure).
max_speed: 13.9
max_decel: 6.0
reaction_time: 0.5
footprint: [[-2.1, -0.9], [2.7, -0.9], [2.7, 0.9], [-2.1, 0.9]]
# maxStepHeight [m] and maxIncline [rad] per terrain class: the paper's Table I (street 0.05 m, grass 0.50 m,
# dirt 0.25 m, other 0.05 m; 20.5 deg = 0.3577924966588375 rad for all).
terrain_thresholds:
  street: {max_step_height: 0.05, max_incline: 0.3577924966588375}
  grass: {max_step_height: 0.50, max_incline: 0.3577924966588375}
  dirt: {max_step_height: 0.25, max_incline: 0.3577924966588375}
  other: {max_step_height: 0.05, max_incline: 0.3577924966588375}
