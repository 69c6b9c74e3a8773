"""The Foxglove bridge's middleware-free part: which topics it shows (``channels``), what a client may
publish and how it is checked (``client_publish``), the PID's gains as Foxglove parameters judged by
their specs (``gains``), and its parameters with the rule for where it may listen (``settings``). The
bridge nodes are ``ros1.foxglove_bridge`` and ``ros2.foxglove_bridge``, each a Foxglove WebSocket server
(foxglove-sdk) on 127.0.0.1:8765 by default."""
