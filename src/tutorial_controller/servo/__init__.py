"""The servo: its PyBullet plant and simulator node, the generic servo action server, the PID and fuzzy
nodes on it, and their clients."""
