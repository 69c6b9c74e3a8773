"""``tutorial_ros2``: the package's stand-in for ``ros2 topic|action|param`` where ros2cli is not installed
(``main``)."""
