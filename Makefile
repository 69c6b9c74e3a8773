# Quick start (README): `make demo` and `make test`. Each installs what is missing, builds, then runs.
.PHONY: setup build demo test unit rostest bench clean

setup:
	@bash tools/setup.sh

build: setup
	@bash tools/build.sh

demo: build
	@tools/env.sh rosrun tutorial_controller demo

test: build
	@bash tools/run_tests.sh

# Subsets, for development: the unit tests alone (no master), or the rostest suites alone.
unit: build
	@bash tools/run_tests.sh --unit-only

rostest: build
	@bash tools/run_tests.sh --rostest-only

bench: build
	@tools/env.sh rosrun tutorial_controller bench

clean:
	rm -rf .ws output
