# granmd: the two commands of README.md.
#   make run   installs missing Debian packages, builds the program (not the tests), runs the
#              demo preset (run, analysis, figures, report; a second call re-plots only) and
#              prints the report's path
#   make test  installs missing Debian packages, builds and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: deps configure build binary run test clean bench

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null

# everything: the program, the tests, the benchmarks' targets when enabled
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# only the program and, when the build has it (GRANMD_BUILD_PYTHON, on by default), the Python
# extension granmd._granmd (import granmd's analysis classes and Simulation): no test executables
binary: configure
	@cmake --build $(BUILD) -j $(JOBS) --target granmd $$(grep -qs '^GRANMD_BUILD_PYTHON:BOOL=ON' $(BUILD)/CMakeCache.txt && echo granmd_python)

run: binary
	@$(BUILD)/granmd reproduce demo --runs-dir runs --threads $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600

clean:
	rm -rf $(BUILD)
