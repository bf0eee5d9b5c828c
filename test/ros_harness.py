"""Helpers for tests that drive the package's nodes over real topics, in separate processes."""

import rclpy
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient

from pm_muscle_ident.runtime.session import RosSession


class RosHarness(RosSession):
    """The package's rclpy session, with the parameter and service calls that tests make.

    Processes may exit with status 0 (a recorder that finished); any other exit fails the
    wait with the process's log.  Timeouts and failures are AssertionErrors.
    """

    def __init__(self, claim, log_dir, events=True):
        super().__init__(log_dir, claim=claim, events=events, error=AssertionError)
        self.__enter__()

    def node(self, factory=Node, *args, **kwargs):
        """Create a node in this context (``factory`` is a Node subclass) and spin it."""
        return self.add_node(factory, *args, **kwargs)

    def start(self, executable, parameters=None, name=None, ros_args=()):
        """Start one of the package's executables in its own process on the test's domain."""
        return super().start(executable, parameters, ros_args=ros_args, name=name,
                             may_exit=True)

    def failure(self, process):
        return f'{process.name} exited with {process.returncode}:\n' + \
            process.log_path.read_text()

    def spin_until(self, predicate, timeout=60.0, message='condition'):
        """Spin until ``predicate()`` is true; fail after ``timeout`` seconds of wall time."""
        super().spin_until(predicate, timeout, message)

    def _call(self, node_name, request, timeout):
        """Call a parameter service of ``node_name``, retrying a request that got no answer.

        Fast DDS can drop the response to a request sent right after the service was
        discovered, before the response path has matched; a new request then goes through.
        """
        client = AsyncParameterClient(self._nodes[0], node_name)
        if not client.wait_for_services(timeout_sec=timeout):
            raise AssertionError(f'no parameter services of {node_name}')
        return self._until_answered(lambda: request(client), timeout,
                                    f'the parameter services of {node_name}')

    def _until_answered(self, send, timeout, what):
        """Send a request (``send`` returns its future) until it is answered; return the answer."""
        import time
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            future = send()
            attempt_end = min(deadline, time.monotonic() + 5.0)
            while not future.done() and time.monotonic() < attempt_end:
                self.executor.spin_once(timeout_sec=0.05)
            if future.done():
                return future.result()
        raise AssertionError(f'no answer from {what}')

    def set_parameters(self, node_name, parameters, timeout=30.0):
        """Set ``parameters`` (rclpy Parameters) on a remote node; return the results."""
        return self._call(node_name, lambda c: c.set_parameters(parameters), timeout).results

    def set_parameters_atomically(self, node_name, parameters, timeout=30.0):
        """Set ``parameters`` on a remote node, all or none; return the one result."""
        return self._call(node_name, lambda c: c.set_parameters_atomically(parameters),
                          timeout).result

    def get_parameters(self, node_name, names, timeout=30.0):
        """Return the values of ``names`` on a remote node, as python values."""
        values = self._call(node_name, lambda c: c.get_parameters(names), timeout).values
        return [rclpy.parameter.parameter_value_to_python(v) for v in values]

    def call_trigger(self, service, timeout=30.0):
        """Call a std_srvs/Trigger ``service``, asking again if an answer is lost; return it."""
        from std_srvs.srv import Trigger
        client = self._nodes[0].create_client(Trigger, service)
        if not client.wait_for_service(timeout_sec=timeout):
            raise AssertionError(f'no service {service}')
        return self._until_answered(lambda: client.call_async(Trigger.Request()), timeout,
                                    service)
