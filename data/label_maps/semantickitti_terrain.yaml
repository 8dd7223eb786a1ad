# Terrain classes of SemanticKITTI's label ids (lower 16 bits of a label) for the terrain-class map of
# `tread terrain3d` (doc/terrain3d.md, "SemanticKITTI: labels, training, commands"): the issue's mapping. The
# same as the built-in map (TerrainLabelMap::semanticKitti, tested); a data set with other ids, or with dirt,
# writes its own file of these keys and passes it with --terrain-labels. Every id of the data set is listed once:
# an id the file does not list is refused when a label file holds it.
dataset: semantickitti
# road, parking, sidewalk, lane-marking
street: [40, 44, 48, 60]
# terrain (SemanticKITTI's vegetation-covered ground)
grass: [72]
# KITTI sequence 00 holds no dirt.
dirt: []
# every other class: vehicles, people, other-ground, buildings, fences, structures, vegetation, trunks, poles,
# signs, other objects and the moving classes
other: [10, 11, 13, 15, 16, 18, 20, 30, 31, 32, 49, 50, 51, 52, 70, 71, 80, 81, 99,
        252, 253, 254, 255, 256, 257, 258, 259]
# no terrain class: unlabeled, outlier
none: [0, 1]
