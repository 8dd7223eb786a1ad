# SemanticKITTI classes (lower 16 bits of the label) for a small wheeled robot on urban ground: drivable ground is
# traversable, anything standing on it an obstacle; unlabelled, outliers and the ambiguous other-ground are left
# out. Classes are whole surfaces: curbs between road and sidewalk carry no label of their own. doc/eval.md.
dataset: semantickitti
traversable: [40, 44, 48, 60, 72]
obstacle: [10, 11, 13, 15, 16, 18, 20, 30, 31, 32, 50, 51, 52, 70, 71, 80, 81, 99,
           252, 253, 254, 255, 256, 257, 258, 259]
ignored: [0, 1, 49]
names: {0: unlabeled, 1: outlier, 10: car, 11: bicycle, 13: bus, 15: motorcycle, 16: on-rails, 18: truck,
        20: other-vehicle, 30: person, 31: bicyclist, 32: motorcyclist, 40: road, 44: parking, 48: sidewalk,
        49: other-ground, 50: building, 51: fence, 52: other-structure, 60: lane-marking, 70: vegetation,
        71: trunk, 72: terrain, 80: pole, 81: traffic-sign, 99: other-object, 252: moving-car,
        253: moving-bicyclist, 254: moving-person, 255: moving-motorcyclist, 256: moving-on-rails,
        257: moving-bus, 258: moving-truck, 259: moving-other-vehicle}
