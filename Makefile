# ib2c — `make demo` and `make test` bootstrap everything they need.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
JOBS   ?= 2

.PHONY: setup test test-fast demo bench lint fuzz mutation clean

setup: $(STAMP)

$(STAMP): pyproject.toml scripts/system-packages.sh
	@bash scripts/system-packages.sh
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --upgrade pip
	@$(BIN)/python -m pip install --quiet -e '.[sim,sweep,hardware,test]'
	@touch $(STAMP)

test: setup
	$(BIN)/python -m pytest -n $(JOBS) -p no:cacheprovider

# Long fuzz run (docs/fuzzing.md): FUZZ_INPUTS inputs seeded from the time (or FUZZ_SEED) on
# JOBS workers; reproducers of failures in out/fuzz/.
FUZZ_INPUTS ?= 100000
FUZZ_SEED   ?=

fuzz: setup
	nice -n 10 $(BIN)/python -m tests.fuzz --inputs $(FUZZ_INPUTS) --jobs $(JOBS) \
	    $(if $(FUZZ_SEED),--seed $(FUZZ_SEED)) --out out/fuzz

# Mutation testing (tests/README.md): mutmut over the proof engine, the reference semantics and
# fusion ([tool.mutmut] in pyproject.toml), one module at a time, at low priority. MODULE is a
# mutant-name glob such as `designer.intervals*`; empty runs every configured module.
MODULE ?=

mutation: setup
	@bash scripts/mutation.sh $(if $(MODULE),'$(MODULE)')

lint: setup
	$(BIN)/ruff check ib2c designer runtime codegen library

# The flagship: check it, draw it, generate Python and C++ controllers, simulate it headless on
# pymunk (trace, MCAP and plots in out/flagship/), then replay the simulated inputs through the
# compiled C++ controller and require it to reproduce the interpreter's trace. Then the explorer:
# put into an office it has no map of, it localizes by scan matching, maps, chooses frontiers and
# plans until no reachable frontier is left (map, trajectory and trace in out/explorer/); its run
# is replayed through its C++ controller too, which reproduces the trace to the bit.
FLAGSHIP := examples/05_flagship_explorer/network.yaml
DEMO_OUT := out/flagship
EXPLORER := examples/19_explorer/network.yaml
EXPLORER_OUT := out/explorer

demo: setup
	$(BIN)/ib2c check $(FLAGSHIP)
	@mkdir -p $(DEMO_OUT)
	$(BIN)/ib2c graph $(FLAGSHIP) -o $(DEMO_OUT)/graph.svg
	$(BIN)/ib2c generate $(FLAGSHIP) --lang python -o $(DEMO_OUT)/python
	$(BIN)/ib2c generate $(FLAGSHIP) --lang cpp -o $(DEMO_OUT)/cpp
	cmake -S $(DEMO_OUT)/cpp -B $(DEMO_OUT)/cpp/build -DCMAKE_BUILD_TYPE=Release > /dev/null
	cmake --build $(DEMO_OUT)/cpp/build -j $(JOBS) > /dev/null
	$(BIN)/ib2c sim $(FLAGSHIP) --world examples/worlds/two_rooms.yaml --seconds 120 \
	    --until-goals --max-collisions 0 -o $(DEMO_OUT)
	$(DEMO_OUT)/cpp/build/flagship_explorer < $(DEMO_OUT)/inputs.csv > $(DEMO_OUT)/cpp_trace.csv
	$(BIN)/ib2c trace $(FLAGSHIP) --inputs $(DEMO_OUT)/inputs.csv -o $(DEMO_OUT)/replay.csv \
	    --expect $(DEMO_OUT)/cpp_trace.csv --tolerance 1e-12
	$(BIN)/ib2c check $(EXPLORER)
	$(BIN)/ib2c generate $(EXPLORER) --lang cpp -o $(EXPLORER_OUT)/cpp
	cmake -S $(EXPLORER_OUT)/cpp -B $(EXPLORER_OUT)/cpp/build -DCMAKE_BUILD_TYPE=Release > /dev/null
	cmake --build $(EXPLORER_OUT)/cpp/build -j $(JOBS) > /dev/null
	$(BIN)/ib2c sim $(EXPLORER) --world examples/worlds/office.yaml --seconds 500 \
	    --until explored --max-collisions 0 -o $(EXPLORER_OUT)
	$(EXPLORER_OUT)/cpp/build/explorer < $(EXPLORER_OUT)/inputs.csv > $(EXPLORER_OUT)/cpp_trace.csv
	$(BIN)/ib2c trace $(EXPLORER) --inputs $(EXPLORER_OUT)/inputs.csv \
	    -o $(EXPLORER_OUT)/replay.csv --expect $(EXPLORER_OUT)/cpp_trace.csv --tolerance 1e-12
	@echo "demo: results in $(DEMO_OUT)/ (trajectory.png, behaviours.png, graph.svg, trace.mcap)"
	@echo "      and $(EXPLORER_OUT)/ (map_occupancy.png, trajectory.png, trace.mcap)"

# Every benchmark; those with speed targets end with a table of them, met or not in this run.
bench: setup
	$(BIN)/python -m bench.bench_cycle --sizes 10 100 200 1000 2000
	$(BIN)/python -m bench.bench_check
	$(BIN)/python -m bench.bench_sim
	$(BIN)/python -m bench.bench_occupancy
	$(BIN)/python -m bench.bench_icp
	$(BIN)/python -m bench.bench_fastslam
	$(BIN)/python -m bench.bench_astar
	$(BIN)/python -m bench.bench_wavefront
	$(BIN)/python -m bench.bench_polar_histogram
	$(BIN)/python -m bench.bench_embedded
	$(BIN)/python -m bench.bench_sweep
	$(BIN)/python -m bench.bench_imports
	$(BIN)/python -m bench.bench_skill_cycles
	$(BIN)/python -m bench.bench_pure_bounds

clean:
	rm -rf .build out .pytest_cache .hypothesis
