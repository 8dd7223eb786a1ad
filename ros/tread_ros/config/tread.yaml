# Parameters of tread_node (doc/ros.md). Paths are absolute, or relative to the folder `ros2 launch` runs in.
# The files are the ones `tread classify` reads: the node and the command classify with the same code.
# `/**`: the values apply to the node under any name or namespace (a key `tread:` would match only an
# un-namespaced node named tread, and under /robot1 every value would be dropped without a word).
/**:
  ros__parameters:
    method: svdd                 # svdd (stored boundaries) | baseline (the conventional cascade)
    robot: ""                    # robot description YAML (required), e.g. <tread>/data/robots/tetra_ds.yaml
    sensor: ""                   # sensor description YAML ("": the one sensor the robot lists)
    calib: ""                    # CALIB.yaml of `tread calibrate` ("": the description's nominal mount)
    store: ""                    # svdd: boundary store folder of `tread train`
    terrain: ""                  # svdd: one material for the whole run, or ...
    material_map: ""             # svdd: ... a material map YAML (polygons in the odometry frame), or ...
    terrain_forest: ""           # svdd: ... the terrain forest of `tread terrain3d train`: the 3D lidar's
                                 # terrain-class map picks each beam's boundary (materials named street,
                                 # grass, dirt, other)
    terrain_config: ""           # with cloud_sensor: terrain.yaml (detector and class map parameters; "": defaults)
    cloud_sensor: ""             # the robot's sensors entry (name) of the 3D lidar: its clouds feed the 3D
                                 # obstacle detector (and, with terrain_forest, the terrain-class map)
    level_forest: ""             # with terrain_forest: the safe / risky / obstacle forest of `tread terrain3d
                                 # train --levels-out` (the clouds' risky points mark the grid risky)
    model: auto                  # svdd: auto | moving | single_scan
    features_config: ""          # features.yaml ("": the robot's sensor entry's, else built-in; must match the
                                 # boundaries')
    pipeline_config: ""          # pipeline.yaml ("": built-in; pipeline_skip_repeats.yaml beside this file
                                 # skips a repeated scan stamp instead of reporting it)
    runtime_config: ""           # runtime.yaml: levels, obstacle grid, drops ("": built-in defaults)
    baseline_config: ""          # baseline: cascade parameters YAML ("": built-in defaults)
    grid_rate_hz: 5.0            # OccupancyGrid messages per second of scan time, (0, 100]
    grid_on_new_obstacle: true   # also publish right after a scan that made a new obstacle cell
    grid_event_rate_hz: 20.0     # ... but those extra grids at most this often, (0, 100]
    odom_frame: odom             # frame of both outputs: the frame of the Odometry messages' poses
    scan_topic: scan             # sensor_msgs/LaserScan in
    imu_topic: imu               # sensor_msgs/Imu in
    odom_topic: odom             # nav_msgs/Odometry in
    points_topic: points         # sensor_msgs/PointCloud2 in: the terrain-class map (with terrain_forest)
    grid_topic: tread/grid       # nav_msgs/OccupancyGrid out (reliable, transient local)
    cloud_topic: tread/classified_points  # sensor_msgs/PointCloud2 out, one per scan
    map_dir: tread_maps          # where the ~/save_map service (std_srvs/srv/Trigger) writes map_<stamp ns>/
