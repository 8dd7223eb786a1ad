# 3D terrain (issue 12; the terrain-adaptive obstacle detection paper, Sec. III): a rotating multi-beam scan
# organized as the matrix P_ij, the per-point stepHeight and incline, and the rolling obstacle grid. ROS-free:
# the algorithms take value types; TerrainConfigFile reads their parameters (terrain.yaml) with the private
# YAML reader. io is public because the organizer takes io's dataset points and PointCloud2 message.
tread_module(terrain DEPS tread::core tread::io Eigen3::Eigen PRIVATE_DEPS tread::yaml)
