# Hokuyo URG-04LX tilted 70 deg toward the floor (SVDD paper, indoor test). Nominal mount, as measured by hand.
preset: urg04lx
id: urg04lx
mount_height_sigma: 0.003
mount: {x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.2217305, yaw: 0.0}
