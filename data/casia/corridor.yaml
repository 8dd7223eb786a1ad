# The corridor of `tread collect --casia` (doc/collect.md): the stand-in for "the footprint later drives over
# it" on a dataset whose vehicle stands still. A fixed region ahead of the vehicle in the base frame (on the
# road under the VLP-16), never read off the labels.
#
# x_min: the near edge. Ring 0 (-15 deg) meets the road about 2.5 m ahead; nearer points are the car itself
#   (the body mask of the README).
x_min: 2.5
# x_max: the far edge, where ring 6 (-3 deg), the highest ring used, meets the road: 0.68 m / tan(3 deg) = 13 m.
x_max: 13.0
# half_width: the vehicle's own half width (data/robots/casia_vehicle.yaml, 1.8 m wide). The right kerb lies
#   about 1.3-1.9 m to the side in this run, so a corridor wider than about +-1.3 m would train "traversable"
#   on kerb points; +-0.9 m is where the car itself would drive and stays 0.4 m clear of the kerb.
half_width: 0.9
# max_ring: rings 0..6 are the scan lines (the labelled low rings; DatasetReplay uses the same).
max_ring: 6
# skip_labelled_frames: leave out every frame that has a label file (the first 10 frames of the run), so that
#   nothing is trained on the frames `tread eval` scores.
skip_labelled_frames: true
