# Neato XV-11 tilted 30 deg toward the floor. Nominal mount, as measured by hand.
preset: xv11
id: xv11
mount_height_sigma: 0.003
mount: {x: 0.2, y: 0.0, z: 0.3, roll: 0.0, pitch: 0.5235988, yaw: 0.0}
