# The explorer (examples/19_explorer) in the office and the apartment, twenty sensor-noise seeds
# each, from the world's start: how much of the free space does the laser see before no
# reachable frontier is left, does it ever touch a wall, and how far off is its pose at the end?
# The table's `seen_free`, `map_right`, `final_position_error` and `collisions` say. With the
# Python controller (the C++ one shows no maps); about a minute of CPU time a run.
ib2c: 1
sweep: explorer
network: ../19_explorer/network.yaml
worlds: [../worlds/office.yaml, ../worlds/apartment.yaml]
backend: pymunk
controller: python
seconds: 500
stop: {goals: false, collisions: 5, output: explored}
seeds: 0..19
start: world
