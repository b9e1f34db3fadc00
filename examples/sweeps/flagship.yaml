# The flagship explorer from 20 random free starts in each of two houses, 60 s each: how often
# does it reach every goal, and how close does it come to the walls? `ib2c sweep` this file;
# `bench/bench_sweep.py` times it on one and on two workers. 60 s is shorter than the whole tour
# (86.6 s from the world's start), so `goals_reached` tells the runs apart; `flagship_tour.yaml`
# gives every run the whole tour's time.
ib2c: 1
sweep: flagship
network: ../05_flagship_explorer/network.yaml
worlds: [../worlds/two_rooms.yaml, ../worlds/two_rooms_pillars.yaml]
backend: pymunk
controller: interpreter
seconds: 60
stop: {goals: true, collisions: 5}
seeds: 0..19
start: random
