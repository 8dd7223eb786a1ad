# 3D terrain (issue 12; the terrain-adaptive obstacle detection paper, Sec. III-V): a rotating multi-beam scan
# organized as the matrix P_ij, the per-point stepHeight and incline, the rolling obstacle grid, the
# terrain-class map (registration, per-cell features, the random forest, the Bayes fusion, its worker thread)
# and the terrain-adaptive detector. ROS-free: the algorithms take value types; TerrainConfigFile reads their
# parameters (terrain.yaml) with the private YAML reader. io is public because the organizer takes io's
# dataset points and PointCloud2 message. OpenCV (cv::ml::RTrees) is private: no public header exposes it.
find_package(Threads REQUIRED)
tread_module(terrain DEPS tread::core tread::io Eigen3::Eigen Threads::Threads PRIVATE_DEPS tread::yaml tread_opencv)
