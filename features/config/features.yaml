# tread per-beam terrain features (doc/features.md). Every key is optional; these are the defaults.
window:                    # rolling window of past heights per beam, d_i (SVDD paper Eq. 4)
  size: 20                 # k: entries kept per beam
  min_entries: 10          # d is available once a beam holds this many entries (else the classifier uses r alone)
  advance_distance: 0.02   # one entry per this much odometry travel [m]; a parked robot never advances
  sigma_floor: 0.003       # lower bound on s_i [m]: the sensor's height noise
  recompute_every: 64      # pushes between exact recomputations of the running moments
segmentation:              # split-and-merge of the (arc length, height) profile of the scan line
  tolerance: 0.02          # largest point-to-line distance inside a segment [m]
  max_gap: 0.30            # a larger step between consecutive points starts a new run [m]
  min_points: 3            # fewer points do not form a segment
ground:                    # which segments are ground
  max_slope: 0.15          # largest |slope| [rad]
  expected_height: 0.0     # floor height in the base frame [m]
  height_tolerance: 0.05   # largest |mean height - expected_height| [m]
  min_length: 0.10         # shortest ground segment [m]
  min_points: 5            # fewest points
gp:                        # GPR ground surface, r_i (Eq. 5); `tread features fit-gp` rewrites the first three
  signal_sigma: 0.02       # sf [m]
  length_scale: 0.5        # l [m]
  noise_sigma: 0.005       # sn [m]
  prior: auto              # prior mean: auto (plane for ring sensors, constant for planar), constant, plane
  one_sided: false         # residual against the better of the before-only / after-only surfaces
  # Each ground point's GP noise is sn^2 plus its own beam's height noise (range noise x |d_z|)^2, so that dense,
  # noisy near beams are averaged, not followed; sn is then the surface's own roughness (doc/features.md, "Beam
  # noise in the ground"). false: sn alone, for a file whose sn already is the sensor's height noise.
  beam_noise: true
  guard_radius: 0.5        # ground points within this many l of a beam are left out of its mean
  guard_blocks: 1          # blocks per guard radius (leave-out radius between 1 and 1 + 1/this guard radii)
  window_length: 5.0       # fast path: data and inducing points within this many l [l]
  inducing_spacing: 0.45   # fast path: inducing points every this many l along the scan line
  min_ground_points: 8     # fewer ground points: no surface, r unavailable (reason no_ground)
  residual_sigma_floor: 0.003  # lower bound on s_t [m]
step:                      # local height step h_i and the score c_i = sqrt(|e_i - m_t| h_i)
  # Half width of the arc-length window: wheel_radius (the robot YAML's; the default) or a number [m]. A wheel
  # meets a step within its radius, so floor farther from a wall or a box is judged by its floor, not by the
  # wall (doc/features.md, "Step radius"). Without a robot the commands fall back to 0.4 m.
  radius: wheel_radius
  # nearest | zero: the step of a point with no other point within the radius (the far, sparse end of a tilted
  # line, where returns lie farther apart than a wheel radius): the larger height difference to its nearest
  # neighbours on the line, or 0. Zero reads "no neighbour" as "flatter than any floor", which a boundary
  # trained on footprint beams (which always have neighbours) rejects (doc/features.md, "Isolated points").
  isolated: nearest
