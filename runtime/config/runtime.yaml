# tread runtime: what happens to a scan after the pipeline (doc/runtime.md). Every key is optional; these are
# the built-in defaults. `tread classify --runtime-config FILE` reads a file of this shape.
levels:
  # |normalised margin| below this is risky (the margin is 0 on the boundary and -1 as far outside as the
  # classifier can tell: SVDD f(z)/rho, baseline margin / step limit). 0.1 = a tenth of the full depth.
  risky_band: 0.1
  # A material estimate (the 3D terrain-class map) below this probability makes its beams at least risky.
  min_material_probability: 0.7
grid:
  resolution: 0.05          # cell side [m]
  size: 400                 # rolling window side [cells]: 20 m at 0.05 m
  # Inverse sensor model: a beam of margin m moves its cell's log-odds by -m/margin_saturation times these,
  # capped at the full value: one sure obstacle beam takes p from 0.5 to 0.70 (just over occupied_thresh),
  # one sure floor beam to 0.40; a beam on the boundary says nothing.
  obstacle_log_odds: 0.85
  free_log_odds: 0.4
  margin_saturation: 0.5
  risky_material_weight: 0.5  # beams on uncertain, unknown or borrowed material count half
  drop_log_odds: 0.85         # a drop (missing or over-long return where floor is expected)
  cloud_obstacle_log_odds: 0.85  # a cell the 3D lidar's detector marks obstacle, once per cloud (mixed-sensor
                                 # robots): like one sure obstacle beam, one cloud makes it occupied (p 0.70)
  min_log_odds: -2.0          # clamp: p 0.12 .. 0.97, so that a cell can change its mind within a few looks
  max_log_odds: 3.5
  decay_time: 30.0            # [s] the rolling window's evidence relaxes to the prior (0: never)
  min_looks: 0.05             # a cell whose decayed looks fall below this is unknown again
  occupied_thresh: 0.65       # p >= this: obstacle (nav2's default); p < 0.5: safe unless mostly risky looks
  risky_value: 50           # published value of a risky cell (safe 0, obstacle 100, unknown -1)
  global_map: true          # keep the whole drive's map too (no decay), for the final nav2 map
  # Height test (both methods): each beam's height above its scan's robust floor line, weighted by its
  # inverse variance, is averaged per cell; a cell whose mean lies more than height_z standard deviations
  # beyond the robot's max_step_up / max_step_down (robot YAML) is an obstacle. 3.09: one-sided 0.1 % for a
  # cell exactly at the limit, tested again at each of the ~10 scans that see it (about 1 % in all). Many
  # looks at a low box decide it where each beam alone is noise.
  height_test: true
  height_z: 3.09
  # [s] Floor offsets (doc/runtime.md, "Floor offsets"): each floor material's read offset above the support
  # plane, learned over this time constant, is left out of the floor line, so a box on a floor that reads
  # high (granite after a calibration on PVC) is measured from where the floor is. 0: off.
  floor_offset_time_constant: 5.0
  # [rad] The attitude error the floor line leaves: each beam's height sd is sqrt((sigma |d_z|)^2 + (this x
  # its horizontal reach)^2), so a far, grazing beam does not count as a precise one. 1.5 mrad: the flat-floor
  # height noise beyond the range noise on the simulated scenes, 0.9-1.8 mrad where the reach is 1.9 m or
  # more (doc/svdd.md, "Height noise on the flat floor").
  height_attitude_sigma: 0.0015
drops:
  enabled: true
  min_depth: 0.05           # a return this far below the floor is over-long [m]
  max_range_fraction: 0.8   # only beams whose floor lies within this fraction of range_max
