# Parameters of online_coverage/CoverageNodelet (private namespace). Every value here is the default
# of CoverageRosParams (include/online_coverage/ros/coverage_ros.h); the README lists the same
# (test_ros_params checks all three).

backtracking_planner: online_coverage/TWPS  # string: pluginlib name (online_coverage/AStar, AStarSPT, DStarLite, TWPS, TWPSAStar)
robot_radius: 0.1          # double [m]: robot radius; tiles are 2 x robot_radius
criterion: eq5             # string: eq2 (Viet et al.) or eq5 (the paper) backtracking-point detection
selection: euclidean       # string: euclidean (Eq. 4) or geodesic (nearest by path); used by strategy paper
strategy: adaptive         # string: adaptive (the default: shorter, fewer turns) or paper (Algorithm 1 + Eq. 4/5)
fallback: true             # bool: completeness fallback when Eq. 2/5 find no point
grid_origin: []  # [] or [x, y] [m]: tiles lie on multiples of the tile size from it (default [] = the map frame's origin)
grid_size: []    # [] or [width, height] [m]: a fixed grid from grid_origin; default [] = the grid grows with the map
max_grid_tiles: 40000000  # int: tile budget of a growing grid; beyond it the grid stops growing (default 40000000)
map_frame: map             # string: fixed frame of the OctoMap, the tiles and the goals
base_frame: base_link      # string: the robot
scan_topic: scan           # string: sensor_msgs/LaserScan input ('' for none)
cloud_topic: ''            # string: sensor_msgs/PointCloud2 input ('' for none)
prior_topic: ''            # string: nav_msgs/OccupancyGrid prior knowledge ('' for none)
octomap_resolution: 0.0    # double [m]: voxel side of the online OcTree; 0: the largest voxel <= 0.05 m (<= 0.025 m for tiles of 0.4 m and more) that divides the tile and puts grid_origin on a voxel edge (0.05 for 0.2 m tiles)
obstacle_rule: centre      # string: centre (an occupied voxel column marks the tile holding its centre) or overlap (every tile it overlaps)
z_min: 0.0                 # double [m]: bottom of the robot's height band
z_max: 0.5                 # double [m]: top of the robot's height band
free_fraction: 1.0         # double (0, 1]: share of a tile's cells that must be seen free
max_range: 8.0             # double [m]: clearing and insertion limit of every beam (scans and clouds); no-return beams clear to it
sensor_model:              # the OctoMap's sensor model under octomap_server's names (~sensor_model/hit, ...); OctoMap's defaults
  hit: 0.7                 # double (0.5, 1): occupancy probability of a hit
  miss: 0.4                # double (0, 0.5): occupancy probability of a voxel a beam passes through
  min: 0.1192              # double (0, occupancy_threshold): lower clamping bound (octomap_server's 0.12)
  max: 0.971               # double (occupancy_threshold, 1): upper clamping bound (octomap_server's 0.97)
  occupancy_threshold: 0.5 # double (0, 1): a voxel is occupied above this probability
hit_offset: 0.0            # double [0, 1] [m]: a fixed offset, a hit is inserted this far beyond its measured range (on top of noise_offset's); without range noise any offset lets thin walls vanish
noise_offset: 2.0          # double [0, 10]: hits are moved on by this many deviations of the range noise the nodelet estimates from the scans (at most half a voxel); a noise-free laser gets no offset; 0: off
noise_vote: 10.0           # double [0, 1000]: with range noise, a voxel that a scan's beams cross this many times as often as they end in it is cleared, not marked occupied (a dense laser up close to a wall); 0: off (OctoMap's rule: one hit of a scan wins)
drive: true                # bool: false = passive mode (bags): map and preview the plan, no goals
use_move_base: false       # bool: also send goals to a move_base action server
move_base_action: move_base  # string: its action namespace
goal_tolerance: 0.1        # double [m]: arrival at a waypoint, in (0, tile]; <= robot_radius: arriving sweeps the tile centre
progress_timeout: 20.0     # double [s]: no progress towards a goal for this long fails the try (retried once)
continuous_lanes: true     # bool: one goal per boustrophedon lane (false: one goal per tile, stop and go)
max_reoffers: 2            # int: how often a tile marked unreachable is offered again
wait_for_clear: 10.0       # double [s]: stopped for an obstacle that appeared in the way, wait this long for it to leave, then replan (0: at once)
lookahead: 0.6             # double [m]: how far ahead along the goal's path scans are watched for obstacles (> the base's braking distance)
clearance: 0.1             # double [m]: the watched corridor is the robot's sweep widened by this on each side
max_redirects: 8           # int: replans of one backtrack target before it is given up (its tiles reported as blocked)
max_vanished: 2            # int: arrivals beside a tile seen free that found it an obstacle, before it is no longer selected (>= 1)
control_rate: 20.0         # double [Hz]: coverage control loop
visualization_rate: 2.0    # double [Hz]: ~tiles, ~markers, paths, ~status
plan_rate: 1.0             # double [Hz]: passive mode's plan preview
tf_timeout: 0.2            # double [s]: robot pose lookup
output_dir: .              # string: ~save writes octomap.bt and run.json here, ~snapshot snapshot.png
snapshot_period: 0.0       # double [s]: write output_dir/snapshot.png this often (0: only on ~snapshot)
snapshot_width: 1200       # int [px]: width of the snapshots
autosave_period: 30.0      # double [s]: write the run state (state.json + .bt) into output_dir this often (0: off)
resume_from: ""            # string: a run state (its folder or state.json) to continue from; empty: a new run
map_name: ""               # string: the map's name in saved runs (empty: "ros:" + the prior or scan topic)
# scan budget
max_octree_mb: 512.0       # double [MiB]: memory bound of the OctoMap; once reached, later scans are dropped (map kept)
scan_queue_size: 10        # int: scans waiting for the mapping thread; when full the oldest is dropped and counted
tf_cache: 30.0             # double [s]: tf buffer length; a scan older than the newest transform by more is rejected
clear_obstacles: false     # bool: obstacle tiles whose voxels are all seen free again become free (covered stays covered); off by default: a wall thinner than a voxel re-opens too and lets the robot into it; on for bags with people walking past
reopen_probability: 0.2    # double (0, sensor_model/occupancy_threshold), and >= sensor_model/min with clear_obstacles: ... once every voxel of the tile is at most this occupancy probability
confirm_scans: 5           # int [0, 255]: an obstacle tile hit in fewer scans heals once seen free again (stray hits of range noise, a grazing beam at a corner); hit in this many it stays; 0: off
confirm_dense_scans: 3.0  # >= 0: with range noise and at least this many scans per tile travelled (a 10 Hz laser), only hits that leave their voxel at the clamping maximum count towards confirm_scans (a wall is hit in every look, the noise in front of it is cleared); 0: every hit counts
linear_update: 0.0        # double >= 0 [m]: motion filter (gmapping's linearUpdate): insert a scan only after moving this far since the last one (or while a tile around the robot is not covered); 0 with angular_update 0: every scan
angular_update: 0.0       # double >= 0 [rad]: the same for turning; 0: turning alone inserts no scan (when linear_update is set)
coverage_polygon: []      # [[x, y], ...] [m] in map_frame: the area to cover (at least 3 vertices); default [] = everywhere
