# granmd: the two commands of README.md.
#   make run   installs missing Debian packages, builds, runs the demo preset (run, analysis,
#              figures, report; a second call re-plots only) and prints the report's path
#   make test  installs missing Debian packages, builds and runs every test
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: deps build run test clean bench

deps:
	@bash scripts/install_deps.sh

build: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	@$(BUILD)/granmd reproduce demo --runs-dir runs --threads $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 600

clean:
	rm -rf $(BUILD)
