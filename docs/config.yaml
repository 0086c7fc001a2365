# Vantage mission configuration: every key with its default. Pass a file with some of these
# keys to `vantage simulate --config FILE`; keys not given keep these values.

mission:
  seed: 1  # every random stream of the mission derives from it (SPEC §5)
  threads: 0  # worker threads; 0 = all hardware threads; outputs do not depend on it
  max_scans: 40  # scan budget
  planner: nbv  # nbv (the paper's), random or circle (baselines)
  circle:
    radius: 0  # circle baseline radius, m; 0 = ROI half-diagonal + 1 m
    scans: 8  # circle baseline: waypoints on the circle

time:
  walk_speed: 0.5  # walking speed for t_all, m/s (SPEC §4)
  scan_duration: 2e+01  # one scan action for t_all, s (SPEC §4)

processing:
  voxel_leaf: 0.02  # voxel-grid leaf, m (SPEC §1 step 2); <= 0 disables
  outlier_radius: 0.1  # radius outlier removal radius, m (SPEC §1 step 2)
  outlier_min_neighbours: 2  # neighbours a point needs within the radius (SPEC §1 step 2)

map:
  resolution: 0.05  # OctoMap resolution, m (SPEC §1 step 3)
  max_range: -1  # insertion max range, m; < 0 unlimited (OctoMap default)
  clear_void_rays: true  # clear free space along rays with no return (SPEC §1 step 3)
  void_ray_range: 2e+01  # how far void rays clear, m
  clear_through_roi: true  # returns beyond the ROI clear the ROI cells their rays cross (OctoMap's bounding-box limit ignores such rays)
  clear_robot_volume: true  # observe the robot's own volume (footprint cylinder up to the sensor) as free after each scan
  robot_volume_floor: 0.1  # the robot volume starts this far above its ground, m

ig:
  gain: oa  # information gain: oa (Eq. 4), rse (Eq. 7), uv (Unobserved Voxel) or rsv (Rear Side Voxel)
  model: transparent  # gain model: paper (SPEC §2 exactly) or transparent (observed free space is transparent, SPEC §2b)
  frontier_weight:
    near: 1  # frontier weight: ray gain x (clamp(r_f, near, far) / far)^2, m (SPEC §2b)
    far: 1e+01  # frontier weight's far range, m; <= 0 disables it
    dense: 0  # the weight grows as r^2 up to this range and as r beyond, m; <= 0: r^2 up to far
    incidence: false  # the weight follows the angle a ray meets its frontier at: min(w / c, r / far), c the cosine to the normal of the voxel face it enters through (SPEC §2b): a ray stands for more of a surface met at a grazing angle, covered densely only from near
    fit_roi: true  # the far range is at most the ROI's bounding-sphere radius + fit_margin: a view farther from the object than its size sees no more of it, only more thinly
    fit_margin: 1  # frontier_weight.fit_roi: metres added to the ROI's bounding-sphere radius
  endpoint_information: false  # the occupied endpoint of a ray adds its information (SPEC §2); false: only the unknown space before the surface counts
  kernel: auto  # scoring kernel: auto (the grid where it applies, else the boxes), boxes (Embree over merged leaves) or grid (8^3 voxel bricks; transparent model, oa or uv); the same gains within SPEC §2's exactness
  unknown_transmittance: 0  # transparent model: the visibility an unknown voxel lets through, in (0, 1); 0: 1 - P_o (SPEC §2b)
  ground_occludes: true  # candidate rays end below the known terrain (SPEC §2b)
  ground_margin: 0  # how far below the known floor a ray is cut, m
  ground_beyond_roi: true  # the occluding terrain also covers the elevation window beyond the ROI, as the heights seen there: walls outside the ROI hide what is behind them
  unresolved:
    factor: 1  # after each scan, unknown voxels its pose reached and left unknown weigh this x (SPEC §2b); 1: off
    min_visibility: 0.5  # a voxel counts as reached from this visibility up
  surface_frontier:
    weight: 1  # unknown voxels next to a seen surface and to seen free space weigh this x (SPEC §2b; below 1 they are also opaque); 1: off
    min_height: 0.15  # the surface's voxels lie this far above the known floor, m
  angular_step_deg: 1  # candidate ray grid step, degrees (SPEC §2: 1.0)
  max_range: 2e+01  # candidate ray length, m (SPEC §2: 20)
  roll_scan_fov: false  # candidate rays only where the rolling sweep samples (lidar beams and roll); false: the whole band
  min_visibility: 0.0001  # visibility cutoff (SPEC §2: 1e-4); 0 disables
  unknown_low: 0.45  # unknown band lower bound (SPEC §2: 0.2)
  unknown_high: 0.55  # unknown band upper bound (SPEC §2: 0.8)

elevation:
  length: 12  # side of the robot-centred elevation map, m (SPEC §1 step 4: 12)
  cell: 0.05  # elevation cell, m (SPEC §1 step 4: 0.05–0.10)
  stance_radius: 0.8  # known ground around each scan pose, m (unseen by the LiDAR)
  clearance: 0.9  # overhangs higher than this above the floor are ignored, m

traversability:
  slope_critical: 1  # rad (traversability_estimation: 1.0)
  slope_limit: 0.5235987755982988  # hard slope limit, rad (30 degrees)
  step_critical: 0.12  # m (traversability_estimation: 0.12)
  roughness_critical: 0.05  # m (traversability_estimation: 0.05)
  safe_threshold: 0.5  # mean traversability a safe cell needs
  footprint_radius: 0.45  # robot footprint radius, m (SPEC §1 step 5: 0.45)
  body_check: true  # inside the ROI, cells under occupied or unseen voxels at body height are unsafe
  body_floor_gap: 0.15  # body check starts this far above the floor, m
  body_height: 0.7  # body check ends this far above the floor, m

rrt:
  candidates: 150  # RRT nodes = scan candidates (SPEC §1 step 6: 150)
  max_iterations: 100000  # RRT iteration cap
  range: 0  # longest tree edge, m; 0 = OMPL's default
  recovery_radius: 1  # plan from the nearest valid pose this close when the standing pose is invalid, m
  path_iterations: 500  # RRT* iterations (SPEC §5: never wall time)

cost:
  position:
    visited_threshold: 2  # d_thres to visited poses, m (SPEC §3: 2.0)
    object_threshold: 1  # d_thres to the object, m (SPEC §3: 1.0)
    object_min_height: 0.3  # occupied voxels this far above the robot's ground are the object, m
  behind: 0.3  # traversal cost of a candidate behind the robot (SPEC §3: 0.3)

goals:
  enabled: true  # also score view goals on rings around the ROI and walk towards one beyond the window
  near_offset: 2  # inner ring, m beyond the ROI's xy rectangle
  far_offset: 5  # outer ring, m beyond the ROI; <= 0: one ring
  spacing: 2  # goals along a ring, m apart (at least)
  max: 48  # most goals per decision
  advantage: 1.5  # walk to a goal only when its utility is this x the best candidate's
  keep_advantage: 1.5  # keep the last transit's goal while its utility is this x the best candidate's (<= advantage)
  transit_share: 1  # a transit steps to the best candidate making this share of the largest progress; 1: the nearest
  min_progress: 1  # a transit brings the robot this much closer to its goal, m
  around: true  # progress to a goal counts the walk round the ROI; false: the straight-line distance
  geodesic: false  # progress to a goal counts the walk over the ground seen so far (unseen ground walkable); goals it walls in are not scored; overrides goals.around
  walk_cell: 0.25  # goals.geodesic: the walk map's cell, m
  commit: true  # keep the last transit's goal while it still qualifies
  record_progress: true  # a transit step must beat the closest step of the current run of transits towards its goal by min_progress
  behind_cost: false  # charge a goal cost.behind when it lies behind the robot; false: goals are not charged for the heading
  scan_transits: false  # scan at each transit step; false: walk on and decide again there, scanning where a view of the window wins
  max_hops: 6  # transit steps walked without a scan before one is scanned
  reach: true  # with scan_transits false: walk on to the goal without deciding again, scan at the candidate nearest it
  stall_view: blocked  # with reach, where the walk to a goal stalls short of it: stop (scan there), always (take the best view of the window from there), inside (the best view where the stop lies inside the inner ring, else stop) or blocked (as inside, where the map shows the object between the stop and the ring's nearest side)

termination:
  absolute: 0  # stop when U_best < this (Eq. 10); 0 disables
  relative: 0.2  # stop when U_best < this x the first U_best; 0 disables
  patience: 3  # the rule must hold on this many consecutive decisions
  growth: 0.01  # the growth rule: a decision's scan added fewer surface cells than this share of those found; 0 disables
  combine: all  # all: every enabled rule (utility, growth) must hold on a decision; any: either one
  transits: false  # a decision walking towards a view goal beyond the window can meet the rule; false: it never does
  spread: true  # while the rule holds and its patience runs, take the view whose bearing from the ROI's centre is farthest from every scan's
  cell: 0.2  # side of the surface cells the growth rule counts, m

lidar:
  beams: 16  # VLP-16: 16 lasers
  min_elevation_deg: -15  # lowest beam, degrees (VLP-16: -15)
  max_elevation_deg: 15  # highest beam, degrees (VLP-16: +15)
  firings_per_revolution: 1800  # 0.2 degree azimuth resolution at 10 Hz
  rotation_hz: 1e+01  # spin rate, Hz (VLP-16 default 10)
  revolutions: 40  # revolutions collected over the roll (SPEC §1: 40)
  roll_start_deg: 4e+01  # base roll at the first firing, degrees (paper: +40)
  roll_end_deg: -4e+01  # base roll at the last firing, degrees (paper: -40)
  mount_height: 0.7  # sensor above the ground, m (SPEC §1: 0.70)
  max_range: 1e+02  # farther returns are void rays, m (VLP-16: 100)
  range_noise_sigma: 0.03  # Gaussian range noise, m (VLP-16: 0.03)
