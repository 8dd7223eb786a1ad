# The CASIA car's Velodyne VLP-16 (../shared/data/casia-curb-vlp16/README.md), one ring as a scan line. The
# mount is the robot's (data/robots/casia_vehicle.yaml): the road is about 0.68 m below the sensor origin.
# Same sensor as baseline/config/casia-vlp16.yaml, which `tread classify --casia` takes as --sensor.
preset: vlp16_ring
id: casia-vlp16
# The azimuth table of `--casia` folders (doc/eval.md): 0.1 deg bins, half the preset's 0.2 deg, because the
# firing azimuths of a turn jitter around that step and 0.2 deg bins lose a point wherever two fall into one.
angle_increment: 0.0017453292519943296
beam_count: 3600
mount: {x: 0.0, y: 0.0, z: 0.68, roll: 0.0, pitch: 0.0, yaw: 0.0}
