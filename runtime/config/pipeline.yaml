# tread scan pipeline policies (doc/pipeline.md). Every key is optional; these are the defaults.
imu:
  mode: highpass          # off | raw | highpass: the IMU attitude minus its running mean (chassis vibration only);
                          # the support plane follows the terrain's slope, the IMU follows gravity; the mean
                          # is turned by the gyro's yaw rate, so a turn on a slope is not taken for vibration
  time_constant: 1.0      # [s] of the running mean removed in highpass mode (> 0)
  max_age: 1.0            # [s] an attitude older than this at a scan is dropped: the scan is projected level
  gyro_propagation: true  # past the newest IMU message (the last beams of a sweep), carry the attitude on with
                          # its roll and pitch rates instead of holding it (at most 0.1 s)
stamps:
  latency: 0.0            # [s] subtracted from every header stamp; the header stamp is the first beam's time
  zero_uses_log_time: true  # a 0 header stamp (driver without a clock) takes the message's log time
  repeated: error         # error | skip: a scan whose stamp does not advance
  jump_back_restart: 1.0  # [s] a scan or odometry stamp this far before the newest of its kind (a looped bag, a
                          # restarted driver) clears the d windows and the odometry track and goes on; 0 = never
deskew:
  enabled: true           # project each beam with the odometry pose at its own firing time
  max_extrapolation: 0.25 # [s] odometry is extrapolated at constant velocity at most this far past its newest pose
keep_out:
  residual_sigmas: 4.0    # a beam more than this many robust sigmas off its scan's ground (r > 16) stays out of the
                          # d window (0 = none); collect and classify share this rule, so both see the same d
angle_offset_warning: 0.25  # [bins] report once when the scans' mean angle offset from the bin centres exceeds this
