# Materials of data/scenes/box_field.yaml's floor in the odometry frame (odometry starts at the scene origin).
default: pvc
materials:
  - {name: granite, frame: odom, polygon: [[6.6, -2.0], [14.0, -2.0], [14.0, 2.0], [6.6, 2.0]]}
