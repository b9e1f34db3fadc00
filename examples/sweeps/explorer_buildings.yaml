# The explorer (examples/19_explorer) in six buildings it was not tuned on, drawn by
# `ib2c world generate --seed 0` … `--seed 5` (2 × 2 or 3 × 2 rooms, doorways, tables on legs,
# shelves, pillars, turned cabinets), three sensor-noise seeds each, from each world's start.
# The table's `seen_free`, `final_position_error`, `collisions` and the end by `explored` say
# how it fares where nothing was adjusted to the rooms.
ib2c: 1
sweep: explorer_buildings
network: ../19_explorer/network.yaml
worlds: [../worlds/buildings/building_0.yaml, ../worlds/buildings/building_1.yaml,
         ../worlds/buildings/building_2.yaml, ../worlds/buildings/building_3.yaml,
         ../worlds/buildings/building_4.yaml, ../worlds/buildings/building_5.yaml]
backend: pymunk
controller: python
seconds: 500
stop: {goals: false, collisions: 5, output: explored}
seeds: 0..2
start: world
