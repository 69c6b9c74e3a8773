# Quick start (README): `make demo` and `make test`. Each installs what is missing, builds, then runs.
.PHONY: setup viz-setup build demo demo-ros2 test unit rostest ros2-test py38 bench fuzz mutants clean multimachine

setup:
	@bash tools/setup.sh

# Optional: RViz (`roslaunch tutorial_controller air2.launch rviz:=true`, or tutorial.launch rviz:=true) and Tk
# for live_plot's window.
viz-setup:
	@bash tools/setup.sh --viz

# the catkin workspace .ws, then the ROS 2 package (colcon, into .ws-ros2-jazzy and .ws-ros2-kilted)
build: setup
	@bash tools/build.sh
	@bash tools/build_ros2.sh

# The chapter's experiments: PID (Fig. 11) and fuzzy (Fig. 20) servo steps, then AIR-2's five set-points
# (Figs. 22-25). Plots and tables go to output/demo/ and output/air2/.
demo: build
	@tools/env.sh rosrun tutorial_controller demo
	@tools/env.sh rosrun tutorial_controller air2_experiment --standalone

# The chapter's PID and fuzzy figures on ROS 2, each overlaid on the ROS 1 port's run of the same set-points
# (output/demo_ros2/pid_ros1_ros2.png, fuzzy_ros1_ros2.png; docs/ros2.md).
demo-ros2: build
	@tools/env.sh python -m tutorial_controller.lab.demo_ros2

test: build
	@bash tools/run_tests.sh

# Subsets, for development: the unit tests alone (no master), the rostest suites alone, or the ROS 2 tests
# alone (rclpy on Fast DDS).
unit: build
	@bash tools/run_tests.sh --unit-only

rostest: build
	@bash tools/run_tests.sh --rostest-only

ros2-test: build
	@bash tools/run_tests.sh --ros2-only

# Noetic's Python: .venv38 from a Python 3.8 interpreter (pyenv's), then every module compiled with it, the
# stdlib APIs checked against 3.8, and the unit tests that need no ROS run with it (part of `make test`).
py38:
	@bash tools/py38.sh

bench: build
	@tools/env.sh rosrun tutorial_controller bench

# The fuzzy differential test run long: FUZZ_EXAMPLES random engines (10x the suite's 200) against the
# fuzzylite program; a failure is shrunk to a minimal engine in output/fuzz/failing.fll.
fuzz: build
	@FUZZ_EXAMPLES=$${FUZZ_EXAMPLES:-2000} tools/env.sh python -m pytest -q -s -p no:cacheprovider test/unit/test_fll_differential.py

# The mutation check (not part of `make test`): hand-written bugs in the runtime code, each applied to a
# scratch copy (output/mutants/), must make the tests meant to catch it fail. Prints `mutants: K/N killed`.
mutants: build
	@/usr/bin/python3 tools/mutants.py

clean:
	rm -rf .ws .ws-ros2-* .venv38 output

# The multi-machine check (root: network namespaces; 2-4 min; not part of `make test`):
# tools/multimachine.sh, report in output/multimachine/report.txt.
multimachine: build
	@bash tools/multimachine.sh
