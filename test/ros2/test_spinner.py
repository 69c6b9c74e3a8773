"""The package's executor thread (``ros2.node.Spinner``) outlives a callback that raises: the error is
logged and the node's other callbacks run on (rclpy's own spin would end the thread, and every answer of
the node with it)."""
import threading
import time


def test_a_callback_that_raises_leaves_the_others_running(rclpy_context):
    from tutorial_controller.ros2.node import Spinner
    node = rclpy_context.create_node('spinner_%d' % threading.get_ident())
    ticks = []

    def bad():
        raise ValueError('a bug in one callback')
    failing = node.create_timer(0.01, bad)
    steady = node.create_timer(0.01, lambda: ticks.append(time.monotonic()))
    spinner = Spinner(node)
    try:
        deadline = time.monotonic() + 10
        while len(ticks) < 50 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert spinner.thread.is_alive()
        assert len(ticks) >= 50, len(ticks)   # 0.5 s of the other timer, with the bad one raising every 10 ms
    finally:
        spinner.stop(timeout=2.0)
        node.destroy_timer(failing)
        node.destroy_timer(steady)
        node.destroy_node()
