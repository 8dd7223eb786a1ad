# The CASIA road car that recorded ../shared/data/casia-curb-vlp16 (a passenger car, VLP-16 on the roof).
# The base frame lies on the road under the sensor (the dataset's points are in the sensor frame, so the mount
# is a pure 0.68 m lift, as `tread classify --casia` uses it). Footprint: a 4.5 m x 1.8 m car body, the
# sensor about 0.2 m ahead of the body's middle; 5 cm steps (a car climbs a low kerb slowly, not a real one).
# `tread collect --casia` takes its corridor width from this footprint (data/casia/corridor.yaml).
name: casia-vehicle
wheel_radius: 0.32
max_step_up: 0.05
max_step_down: 0.05
max_slope: 0.25
# Stopping: the 50 km/h urban speed limit, 6 m/s^2 firm braking of a passenger car on dry asphalt (an
# emergency stop reaches about 8), 0.5 s from detection to full brake pressure of an automated car.
# s_stop at max_speed = 16.1 + 7.0 = 23.1 m.
max_speed: 13.9
max_decel: 6.0
reaction_time: 0.5
footprint: [[-2.45, -0.9], [2.05, -0.9], [2.05, 0.9], [-2.45, 0.9]]
sensors:
  - name: roof_lidar
    sensor: ../sensors/casia_vlp16.yaml
    # The feature parameters for this sensor on this car (ring reach, range noise): every command's default.
    features: ../casia/features.yaml
    # The training parameters for this sensor on this car (the subsample): train's default.
    training: ../casia/training.yaml
    mount: {x: 0.0, y: 0.0, z: 0.68, roll: 0.0, pitch: 0.0, yaw: 0.0}
