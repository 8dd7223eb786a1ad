# The per-scan path every command and the ROS 2 node share: ScanPipeline (binning, self mask, projection with
# the IMU policy, de-skew, features), the classifier interface and the replay drivers (bags, dataset folders).
tread_module(runtime DEPS tread::core tread::features tread::baseline tread::io tread::eval tread::svdd tread::terrain PRIVATE_DEPS tread::yaml tread_opencv)
