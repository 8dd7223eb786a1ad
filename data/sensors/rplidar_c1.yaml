# SLAMTEC RPLIDAR C1 tilted 20 deg toward the floor. Nominal mount, as measured by hand.
preset: rplidar_c1
id: rplidar_c1
mount_height_sigma: 0.003
mount: {x: 0.15, y: 0.0, z: 0.25, roll: 0.0, pitch: 0.3490659, yaw: 0.0}
