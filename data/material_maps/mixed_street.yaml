# Materials of data/scenes/mixed_street.yaml's (and mixed_street_3d.yaml's) ground in the odometry frame (the
# robot starts at the scene's origin facing +x, so odometry and scene frames coincide up to the odometry
# drift), named by the 3D terrain classes so that one map labels both the 2D boundaries (`tread collect
# --material-map`) and the terrain forest (`tread terrain3d train --bag`). The asphalt is street, the default.
default: street
materials:
  - {name: grass, frame: odom, polygon: [[4.0, -3.0], [10.0, -3.0], [10.0, 3.0], [4.0, 3.0]]}
  - {name: dirt, frame: odom, polygon: [[10.0, -3.0], [16.0, -3.0], [16.0, 3.0], [10.0, 3.0]]}
