# The KITTI car's Velodyne HDL-64E (../shared/data/semantickitti-00), each of its 64 rings as a scan line for
# `tread classify --semantickitti` (doc/eval.md: the folder is binned onto the `hdl64e_ring` preset's 2,083
# azimuth bins, so the description keeps the preset's table). The mount puts the lidar-frame points on the
# road: the lidar is about 1.73 m above it (KITTI's setup; data/robots/kitti_car.yaml).
preset: hdl64e_ring
id: kitti-hdl64e
mount: {x: 0.0, y: 0.0, z: 1.73, roll: 0.0, pitch: 0.0, yaw: 0.0}
