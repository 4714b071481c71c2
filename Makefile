# granmd: the two commands of README.md.
#   make run   installs missing Debian packages, builds the program (not the tests), runs the
#              demo preset (run, analysis, figures, report; a second call re-plots only) and
#              prints the report's path
#   make test  installs missing Debian packages and the interop tests' virtual environment
#              (.venv-tests/, from PyPI: scripts/test-requirements.txt), builds and runs every test
#   make bench builds the benchmarks and runs a short one (docs/benchmarks.md)
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: deps deps-test configure build binary run test clean bench

deps:
	@bash scripts/install_deps.sh

# the Debian packages and .venv-tests/ (OVITO, freud, MDAnalysis, gsd, ASE for tests/interop/)
deps-test:
	@bash scripts/install_deps.sh --test-venv

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANMD_WERROR=ON > /dev/null

# everything: the program, the tests, the benchmarks' targets when enabled
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# only the program and, when the build has it (GRANMD_BUILD_PYTHON, on by default), the Python
# extension granmd._granmd (import granmd's analysis classes and Simulation): no test executables
binary: configure
	@cmake --build $(BUILD) -j $(JOBS) --target granmd $$(grep -qs '^GRANMD_BUILD_PYTHON:BOOL=ON' $(BUILD)/CMakeCache.txt && echo granmd_python)

run: binary
	@$(BUILD)/granmd reproduce demo --runs-dir runs --threads $(JOBS)

test: deps-test build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600

# The benchmarks (docs/benchmarks.md): a Release build with -DGRANMD_BENCH=ON in build-bench, then
# the cost per particle-step at N = 1e4, 1e5 and 2.5e5 (bench/scaling.sh, a few minutes). The
# full tables: bench/scaling.sh, bench/compare_lammps.sh (needs Debian's lammps), bench/*.sh.
BENCH_BUILD ?= build-bench
bench: deps
	@cmake -S . -B $(BENCH_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANMD_BENCH=ON \
	  -DGRANMD_BUILD_TESTS=OFF -DGRANMD_BUILD_PYTHON=OFF > /dev/null
	@cmake --build $(BENCH_BUILD) -j $(JOBS) --target engine_steps granmd
	@ENGINE_STEPS=$(BENCH_BUILD)/engine_steps GRANMD=$(BENCH_BUILD)/granmd \
	  WORK=$(BENCH_BUILD)/bench-work NS="10000 100000 250000" PARTICLE_STEPS=2e8 REPEATS=1 \
	  bash bench/scaling.sh

clean:
	rm -rf $(BUILD)
