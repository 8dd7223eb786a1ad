# SICK LMS-111 tilted 55 deg toward the ground (SVDD paper, outdoor test). Nominal mount, as measured by hand.
preset: lms111
id: lms111
mount_height_sigma: 0.003
mount: {x: 0.3, y: 0.0, z: 0.8, roll: 0.0, pitch: 0.9599311, yaw: 0.0}
