"""Recording runs (pure, no middleware): which topics a scenario records (``topics``, read from the launch
files' ``rosbag record``), the ROS 2 message definitions a bag carries (``definitions``: the standard ones
from rosbags' type stores, the package's action types from its own action/*.action), and the writer of a
rosbag2 folder that never holds up whoever hands it messages (``bag_writer``). The rclpy node is
``ros2.recorder``; reading a bag back, ROS 1 or ROS 2, is ``bag_runs``."""
