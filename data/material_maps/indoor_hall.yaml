# Materials of data/scenes/indoor_hall.yaml's floor in the odometry frame (odometry starts at the scene origin).
default: pvc
materials:
  - {name: granite, frame: odom, polygon: [[4.0, -2.0], [9.5, -2.0], [9.5, 2.0], [4.0, 2.0]]}
