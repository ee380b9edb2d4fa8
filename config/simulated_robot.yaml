# Parameters of online_coverage/SimulatedRobotNodelet (private namespace); defaults of SimulatedRobotParams.

# map: (required) map_server YAML of the simulated world, set by the launch file
robot_radius: 0.1        # double [m]: for the default start and collision counting
# start: [x, y]          # [m]: default the tile of the largest free component nearest the map centre
start_yaw: 0.0           # double [rad]
map_frame: map
odom_frame: odom
base_frame: base_link
laser_frame: laser
beams: 360               # int: beams per scan
fov: 6.283185307179586   # double [rad]: field of view
range_min: 0.05          # double [m]
range_max: 8.0           # double [m]: no return reads +inf (REP 117)
angular_noise: 0.0       # double [rad]: standard deviation of the beam direction
range_noise: 0.0         # double [m]: standard deviation of the range
seed: 1                  # int: noise seed
mount_height: 0.15       # double [m]: laser height above the floor
mount_x: 0.0             # double [m]: the laser's position on the robot, forward (tf base_link -> laser)
mount_y: 0.0             # double [m]: ... and to the left; 0, 0: at the centre, which tile centres put on the pixel lattice
scan_rate: 10.0          # double [Hz] of simulated time
max_speed: 0.5           # double [m/s]
max_turn_rate: 2.0       # double [rad/s]
max_accel: 1.0           # double [m/s^2]: accelerates and brakes to stop at each goal
xy_goal_tolerance: 0.1   # double [m]: a move_base action goal succeeds this close (as move_base's own)
abort_every: 0           # int: abort every n-th move_base goal (failure injection; 0: never)
abort_delay: 2.0         # double [s]: an aborted goal (injected, or ending in an obstacle) ends after this
speed: 1.0               # double: simulated seconds per wall second (with publish_clock)
publish_clock: false     # bool: publish /clock; run everything with /use_sim_time true
step: 0.01               # double [s]: integration sub-step of simulated time
update_rate: 200.0       # double [Hz of wall time]: /clock, tf and at most one scan per update
obstacles: ""             # string: a scenario file (maps/scenarios/*.yaml): moving discs and furniture the laser sees; "": none
