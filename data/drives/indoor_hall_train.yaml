# Training drive through data/scenes/indoor_hall.yaml (tread simulate --path): the operator's drive over the
# PVC and granite floors along y = -1 and y = +0.8, clear of every truth obstacle (the boxes at |y| <= 0.4 and
# y = 1.3, the braille strip and the stairs beyond x = 7.05), so that its footprint samples are floor only.
# The test drive is the scene's own path: the two never share a path.
path:
  yaw_rate: 0.8
  waypoints:
    - {x: 0.0, y: -1.0, wait: 1.0}
    - {x: 6.7, y: -1.0, speed: 0.4}
    - {x: 6.7, y: 0.8, speed: 0.3}
    - {x: 0.3, y: 0.8, speed: 0.5}
