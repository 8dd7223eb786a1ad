# Materials of data/scenes/outdoor_campus.yaml's floor in the odometry frame (the robot starts at the scene's
# origin facing +x, so odometry and scene frames coincide up to the odometry drift). Later polygons win.
default: asphalt
materials:
  - {name: granite, frame: odom, polygon: [[4.0, -1.5], [9.0, -1.5], [9.0, 1.5], [4.0, 1.5]]}
  - {name: wood, frame: odom, polygon: [[9.0, -1.5], [12.0, -1.5], [12.0, 1.5], [9.0, 1.5]]}
  - {name: cement_brick, frame: odom, polygon: [[12.0, -1.5], [18.0, -1.5], [18.0, 1.5], [12.0, 1.5]]}
  - {name: vegetation, frame: odom, polygon: [[0.0, 1.5], [18.0, 1.5], [18.0, 4.0], [0.0, 4.0]]}
