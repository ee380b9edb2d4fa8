# The state of the online coverage, published on ~status by online_coverage/CoverageNodelet.
Header header

# The values of state (compare with these constants, not with string literals). The line of a string
# constant holds its value up to the end, so the comments are above each.
# no scan of the start tile yet
string WAITING=waiting
# boustrophedon lanes
string EXPLORING=exploring
# following a backtrack to the next start
string BACKTRACKING=backtracking
# ~pause
string PAUSED=paused
# ~stop
string STOPPED=stopped
# every known reachable tile covered or reported unreachable
string COMPLETE=complete
# bag mode (~drive false): a plan preview
string PASSIVE=passive

string state              # one of the constants above
string planner            # the backtracking planner plugin in use, e.g. online_coverage/TWPS
string criterion          # eq2 or eq5
string selection          # euclidean (Eq. 4) or geodesic

uint32 covered_tiles
uint32 free_tiles         # sensed free, not covered yet
uint32 obstacle_tiles
uint32 unknown_tiles
uint32 known_reachable_tiles   # sensed traversable tiles 4-connected to the start
float64 coverage_rate          # covered / known_reachable_tiles
uint32 regions
uint32 backtracks
uint32 fallback_points

float64 coverage_length        # boustrophedon + backtracking [tiles]
float64 boustrophedon_length   # [tiles]
float64 backtracking_length    # [tiles]

# planner statistics, summed over backtracks (peak: the largest)
uint64 planner_expanded
uint64 planner_peak_held
float64 planner_seconds

# mapping
uint32 scans_inserted
uint32 scans_rejected          # whole scans rejected (no tf, bad message)
uint32 readings_skipped        # NaN / out-of-range beams or points skipped
float64 last_scan_seconds      # CPU time of the last scan (the mapping thread's): insertion + projection [s]
float64 scan_to_tiles_latency  # wall time from the scan's stamp to the updated tiles [s]

# execution (driving mode)
uint32 unreachable_tiles       # known reachable tiles the robot failed to reach (retried, then given up)
uint32 goals_sent              # motion goals sent (lanes, backtrack waypoints, joins, retries)
uint32 goal_retries            # failed goals sent once more
uint32 goal_failures           # failed tries: aborted, rejected, preempted, no progress, stopped short
uint32 progress_timeouts       # tries failed by ~progress_timeout
float64 travelled_distance     # [m] driven since the start
float64 execution_seconds      # ROS time from the start to now, or to completion [s]
# scan budget (appended)
uint32 scans_dropped           # valid scans not inserted: the mapping queue was full (oldest dropped) or the
                               # OctoMap reached ~max_octree_mb
float64 last_scan_wall_seconds # wall time of the last scan: insertion + projection [s]
float64 max_scan_seconds       # the largest CPU time of one scan so far [s]
uint64 octomap_nodes           # nodes of the OctoMap
uint64 octomap_bytes           # its memory (octomap::OcTree::memoryUsage, recounted as it grows) [bytes]
uint32 scan_queue              # messages waiting for the mapping now
uint32 scan_queue_peak         # the most that ever waited (at most ~scan_queue_size)
# passive mode (appended)
bool preview                   # true in passive mode (~drive false, bag.launch): the counts, the coverage rate
                               # and the lengths are those of a plan preview on what has been sensed; nothing
                               # is driven or covered
# a changing world (appended)
uint32 blocked_tiles           # tiles seen free that an obstacle that appeared blocks now (at completion: the
                               # tiles that stayed blocked, not covered; run.json's "blocked_tiles")
uint32 obstacle_stops          # stops for an obstacle in the corridor ahead or at a lane it cut
uint32 obstacle_replans        # waits that ran out (~wait_for_clear): the lane or backtrack replanned around it
# range noise (appended)
float64 range_noise            # the laser's range noise estimated from the scans so far (~noise_offset > 0) [m]
float64 hit_offset             # the offset hits are inserted with now: ~hit_offset + ~noise_offset x range_noise
                               # (that share at most half a voxel) [m]
