# Flat-floor calibration: static segments, mount fit (Ceres), per-beam range bias (Kalman), plots. Knows no files or ROS.
tread_module(calib DEPS tread::core Ceres::ceres tread_opencv)
