"""AIR-2's five set-points on ROS 2 meet the same targets as on ROS 1 (``lab.air2_evaluation``: steady-state
error within 5 % of each commanded component, the expected mode throughout, the components held at 0 within
their limits, the robot attached): the rclpy server, simulator and odometry through the ROS 2 launcher's
``air2`` scenario, judged on the simulator's ground truth and its stamps."""
import subprocess
import sys

HOLD_S, RTF = 15.0, 4.0


def test_five_setpoints_meet_the_targets(logs, tmp_path):
    run = subprocess.run([sys.executable, '-m', 'tutorial_controller.lab.ros2_air2_experiment', '--rtf', str(RTF),
                          '--hold', str(HOLD_S), '--out', str(tmp_path), '--log-dir', logs],
                         capture_output=True, text=True, timeout=240)
    print(run.stdout)
    assert 'targets MET' in run.stdout and run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    table = (tmp_path / 'air2_table.txt').read_text()
    assert table.count(' yes') == 15 and ' NO' not in table, table
