# granmd: the two commands of README.md.
#   make run   installs missing Debian packages, builds the program (not the tests), runs the
#              demo preset (run, analysis, figures, report; a second call re-plots only) and
#              prints the report's path
#   make test  installs missing Debian packages and the interop tests' virtual environment
#              (.venv-tests/, from PyPI: scripts/test-requirements.txt), builds and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: deps deps-test configure build binary run test clean bench

deps:
	@bash scripts/install_deps.sh

# the Debian packages and .venv-tests/ (OVITO, freud, MDAnalysis, gsd, ASE for tests/interop/)
deps-test:
	@bash scripts/install_deps.sh --test-venv

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null

# everything: the program, the tests, the benchmarks' targets when enabled
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# only the program (what make run needs: no test executables)
binary: configure
	@cmake --build $(BUILD) -j $(JOBS) --target granmd

run: binary
	@$(BUILD)/granmd reproduce demo --runs-dir runs --threads $(JOBS)

test: deps-test build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600

clean:
	rm -rf $(BUILD)
