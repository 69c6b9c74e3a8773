"""The dashboard's rclpy side: ``links`` (subscriptions held while a page is open, the action's client with
the goal log its status feeds, the PID's gains as the server's parameters), the sides ``servo_page`` and
``air2_page``, and ``node`` (the node around the shared web server ``dashboard.server``)."""
