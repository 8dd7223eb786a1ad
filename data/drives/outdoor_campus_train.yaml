# Training drive through data/scenes/outdoor_campus.yaml (tread simulate --path). It collects asphalt before
# the 3 cm curb at x = 3, goes round that curb over the vegetation, enters the granite from the grass at x = 5.2,
# crosses granite, wood and cement brick along y = -0.2, returns along y = -1.0 and comes back over the grass at
# y = 2.7. It stays clear of every truth obstacle, turning corners included (the footprint's corners reach
# 0.445 m from its centre): curbs, drains, boxes, the ramp and its platform, the pole. So its footprint samples
# are terrain only. The test drive is the scene's own path: the two never share a path.
path:
  yaw_rate: 1.0
  waypoints:
    - {x: 0.0, y: -1.0, wait: 1.0}
    - {x: 2.2, y: -1.0, speed: 0.8}
    - {x: 2.2, y: 2.7, speed: 0.8}
    - {x: 5.2, y: 2.7, speed: 0.8}
    - {x: 5.2, y: -0.2, speed: 0.8}
    - {x: 13.3, y: -0.2, speed: 1.0}
    - {x: 13.3, y: -1.0, speed: 0.6}
    - {x: 17.5, y: -1.0, speed: 0.8}
    - {x: 17.5, y: 2.7, speed: 0.8}
    - {x: 6.0, y: 2.7, speed: 1.2}
