# Per-beam terrain features (SVDD paper section 3.1): rolling-window Mahalanobis distance d and the GPR
# ground-surface residual r. Knows nothing of files or ROS.
tread_module(features DEPS tread::core Eigen3::Eigen Ceres::ceres)
