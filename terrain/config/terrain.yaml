# Parameters of the basic 3D obstacle detection (tread::terrain; doc/terrain3d.md): the organized scan P_ij,
# stepHeight and incline (terrain-adaptive obstacle detection paper, Sec. III-B) and the rolling obstacle grid
# (Sec. III-C). These are the built-in defaults (TerrainParams), for KITTI's HDL-64E; tests check that this
# file matches them. Every key is optional; an unknown key or a value outside its range is an error naming the
# file, line and key. Lengths in metres, angles in radians (doc/conventions.md).

organizer:
  # Rows of P_ij, one per laser [1, 256].
  rings: 64
  # Columns of P_ij: azimuth cells of one turn, column 0 starting at -pi (behind) [1, 100000]. HDL-64E at
  # 10 Hz: 2083 firings of 0.1728 deg (the hdl64e_ring preset). A second point in a cell is dropped (counted).
  columns: 2083
  # Where a point's ring comes from: field (the point's own ring: CASIA, a PointCloud2 with a ring field),
  # firing_order (KITTI .bin: a ring ends where the azimuth drops back by more than ring_end_drop), or
  # elevation (the ring of nearest nominal elevation: VLP-16-like sensors, needs `elevations`).
  ring_source: firing_order
  # Nominal elevation of each ring [rad] in [-pi/2, pi/2], one per ring; only with ring_source elevation.
  elevations: []
  # Largest |elevation - nominal| accepted with ring_source elevation [rad] in [0, 0.5]; 0 = half the
  # smallest gap between two rings.
  elevation_tolerance: 0.0
  # firing_order: the first points of a turn never end it (jitter back below azimuth 0) [1, 100000].
  min_ring_points: 100
  # firing_order: an azimuth drop larger than this ends a turn [rad] in (0, 2 pi]. Within a KITTI turn the
  # azimuth steps back by at most 0.12 rad.
  ring_end_drop: 1.0

measures:
  # K: columns searched on each side along the ring for the first point farther than min_distance [0, 255].
  along_ring_reach: 5
  # L: rings searched above and below in the same column [0, 256].
  across_ring_reach: 2
  # x: a neighbour is the first point farther than this in 3D [m] in (0, 10]. The paper: more than 2 sigma of
  # the Velodyne's range noise.
  min_distance: 0.05
  # Sliding-window average along the ring over +-this many columns before the search (the paper's K; 0 = off)
  # [0, 100000].
  smoothing_half_window: 5
  # Scale K with the point spacing: K_ij = clamp(ceil(reach_margin * x / (rho_ij * dphi)), K,
  # max_along_ring_reach), rho_ij the point's horizontal range, dphi = 2 pi / columns. Without it a ring whose
  # points lie closer than x / K (CASIA ring 0: 0.9 cm) never finds a neighbour along the ring.
  scale_along_ring_reach: true
  # How many times x the scaled reach spans (room for empty cells and noise) in (0, 100].
  reach_margin: 2.0
  # Cap of the scaled K (bounds the comparisons next to the sensor) [along_ring_reach, 255].
  max_along_ring_reach: 40

grid:
  # Cell side [m] in (0, 100]: the paper's planner map, 0.1 m.
  resolution: 0.1
  # Cells per side of the rolling window [1, 10000]: 600 x 600, 60 m x 60 m at 0.1 m.
  size: 600
  # maxStepHeight [m] in [0, 100]: the paper's street threshold (Sec. III-C, Table I).
  max_step_height: 0.05
  # maxIncline [rad] in [0, pi/2]: 20.5 deg, the same for every terrain class (Table I).
  max_incline: 0.3577924966588375

# Ground planes (ConcentricZoneGround; doc/terrain3d.md, "Ground planes"): a plane per polar bin of the
# concentric zone model of Patchwork / Patchwork++, through the bin's lowest points and refitted to the points
# near it. A point is an obstacle iff it lies more than max(thickness, maxStepHeight) above its plane, or its
# cell is a step obstacle and it lies more than maxStepHeight above the plane. These are Patchwork++'s published
# KITTI defaults; none was set from tread's data.
ground:
  # false: the grid rule alone decides each point (the paper's detector, Sec. III-C).
  enabled: true
  # Zones of bins by horizontal range from the sensor: each zone's start [m] (strictly increasing, [0, 1000]),
  # its radial bins and its azimuth bins ([1, 10000] each), 1 to 16 zones.
  zone_min_ranges: [2.7, 12.3625, 22.025, 41.35]
  zone_rings: [2, 4, 4, 4]
  zone_sectors: [16, 32, 54, 32]
  # Points beyond this range get no plane [m] in (last zone_min_ranges, 1000].
  max_range: 80.0
  # The sensor above the ground [m] in (0, 100] (KITTI's HDL-64E). On a robot, `tread classify` takes the
  # cloud sensor's mount height instead.
  sensor_height: 1.723
  # In the first zone, points lower than seed_floor x sensor_height (reflections below the road) do not set
  # the lowest-point height [-100, 0].
  seed_floor: -1.2
  # The lowest-point representative: the mean z of this many lowest points of a bin [1, 100000].
  lowest_points: 20
  # Seeds of the first plane: points below that mean plus this [m] in (0, 10].
  seed_threshold: 0.125
  # Ground: points less than this above the plane [m] in (0, 10]; also the height above which a point is off
  # the ground.
  thickness: 0.125
  # Refits of the plane to the points within `thickness` [0, 100].
  iterations: 3
  # A bin with fewer points gets no plane (its points are decided by the grid alone) [3, 1000000].
  min_points: 10
  # A plane whose normal has a smaller z (steeper than 45 deg) is not ground: its bin's points are obstacles
  # [0, 1].
  min_uprightness: 0.707

# The terrain-class map (Sec. IV): points registered by odometry into a rolling grid, one feature per cell
# every update_distance of travel, the forest's votes fused per cell (doc/terrain3d.md).
class_map:
  # Cell side [m] in (0, 100]: the paper's terrain-analysis grid, 0.2 m.
  resolution: 0.2
  # Cells per side [1, 10000]: 300 x 300, 60 m x 60 m at 0.2 m.
  size: 300
  # d: travel between two terrain updates [m] in (0, 1000]. The first update comes with the first scan.
  update_distance: 0.5
  # minPoints: a cell needs at least this many points for a feature [3, 1000000]; cells with fewer keep
  # their points for the next update. Not given by the paper: tread's choice.
  min_points: 10
  # A cell is locked once seen more than lock_views times [0, 65534] ...
  lock_views: 10
  # ... with its most likely class above lock_probability [0, 1].
  lock_probability: 0.9
  # t: locked cells are reset every reset_period seconds [s] in (0, 1e6]. Not given by the paper.
  reset_period: 10.0

# The terrain forest (cv::ml::RTrees; Sec. IV-B, VI), used by `tread terrain3d train`.
forest:
  # Trees [1, 1000]; the TermCriteria is COUNT trees, no EPS.
  trees: 6
  # Depth limit [1, 2^30]: 2^30 = no limit (OpenCV itself caps a tree at depth 25).
  max_depth: 1073741824
  # Variables tried at each split [1, 5].
  active_vars: 2
  # A node with fewer samples is not split [1, 1000000].
  min_sample_count: 100
