# No moving obstacles: the executor drives through the static world of the map given with --map, with the
# simulated laser at --scan-rate (10 Hz), as the nodelet drives a robot. With --clear-obstacles 0 (the nodelet's
# ~clear_obstacles) and --noise this is how the mapping behaves while a robot drives (README "Running on a
# robot", item 7):
#   coverage_bench --dynamic maps/scenarios/static.yaml --map maps/map1.yaml --planner TWPS \
#     --clear-obstacles 0 --noise 0.01 --angular-noise 0.1
obstacles: []
