# The flagship explorer's whole tour from 50 random free starts in each of two houses, 120 s
# each: how often does it reach all 13 goals without touching anything? Every start has to reach
# goal 1 by the middle doorway first, so a start in the right rooms turns back through that
# doorway, and one in the upper right room finds goal 1 beyond a corner. The generated C++
# controller (the interpreter's trace, faster) runs it; `controller: interpreter` watches the
# monitors too.
ib2c: 1
sweep: flagship_tour
network: ../05_flagship_explorer/network.yaml
worlds: [../worlds/two_rooms.yaml, ../worlds/two_rooms_pillars.yaml]
backend: pymunk
controller: cpp
seconds: 120
stop: {goals: true, collisions: 5}
seeds: 0..49
start: random
