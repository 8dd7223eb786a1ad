# The ROS-free core: value types, sensor geometry and projection. Depends only on Eigen.
tread_module(core DEPS Eigen3::Eigen)
