"""A controller's parameters read and set through its parameter services, as ``ros2 param`` does (the
Foxglove bridge's and the dashboard's way to the server's limits and the PID's gains). The calls block on
the server's answer: they run off an executor's thread (the node spins on its own) and off any loop that
must keep its pace."""
import threading

from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from tutorial_controller.dashboard.validation import InputError

SERVER_ANSWER_S = 5.0     # wall s a parameter request to the server may take


class ServerParameters(object):
    """The controller's parameters through its parameter services (blocking calls: off the executor)."""

    def __init__(self, node, server):
        self.server = server
        self.client = AsyncParameterClient(node, server)

    def _wait(self, future):
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        if not done.wait(SERVER_ANSWER_S):
            raise InputError('the server %s did not answer within %g s' % (self.server, SERVER_ANSWER_S))
        return future.result()

    def get(self, names):
        if not self.client.services_are_ready():
            raise InputError('the server %s is not up (no parameter services)' % self.server)
        values = self._wait(self.client.get_parameters(list(names))).values
        return {name: parameter_value_to_python(value) for name, value in zip(names, values)}

    def set(self, name, value):
        """None when the server took it, else its reason."""
        results = self._wait(self.client.set_parameters([Parameter(name, value=float(value))])).results
        return None if results[0].successful else '%s refused by %s: %s' % (name, self.server, results[0].reason)

    def wait_until_up(self, timeout):
        """Whether the server's parameter services showed within ``timeout`` wall s."""
        return self.client.wait_for_services(timeout_sec=timeout)
