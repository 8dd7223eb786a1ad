# The path of data/scenes/box_field.yaml at 0.2 m/s instead of 0.4 (tread simulate --path): the grid's 2 cm box
# detection in time against the speed (doc/runtime.md, "Grid evaluation").
path:
  yaw_rate: 0.8
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 12.8, y: 0.0, speed: 0.2}
