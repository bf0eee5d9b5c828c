"""Helpers for tests that drive the package's nodes over real topics, in separate processes."""

import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient

from pm_muscle_sim import processes


class RosHarness:
    """An rclpy context on the test's domain, its executor, and the node processes it started."""

    def __init__(self, claim, log_dir):
        self.claim = claim
        self.log_dir = log_dir
        self.context = rclpy.Context()
        rclpy.init(args=[], context=self.context, domain_id=claim.domain_id)
        self.executor = SingleThreadedExecutor(context=self.context)
        self._processes = []
        self._nodes = []

    def node(self, factory=Node, *args, **kwargs):
        """Create a node in this context (``factory`` is a Node subclass) and spin it."""
        node = factory(*args, context=self.context, **kwargs)
        self._nodes.append(node)
        self.executor.add_node(node)
        return node

    def start(self, executable, parameters=None, name=None, ros_args=()):
        """Start one of the package's executables in its own process on the test's domain."""
        log = self.log_dir / f'{name or executable}-{len(self._processes)}.log'
        process = processes.start_node(executable, self.claim.environment(), log,
                                       parameters, ros_args=ros_args)
        process.log_path = log
        self._processes.append(process)
        return process

    def spin_until(self, predicate, timeout=60.0, message='condition'):
        """Spin until ``predicate()`` is true; fail after ``timeout`` seconds of wall time."""
        deadline = time.monotonic() + timeout
        while not predicate():
            for process in self._processes:
                if process.poll() is not None and process.returncode != 0:
                    raise AssertionError(f'{process.args[2]} exited with {process.returncode}:\n'
                                         + process.log_path.read_text())
            if time.monotonic() > deadline:
                raise AssertionError(f'timed out after {timeout} s waiting for {message}')
            self.executor.spin_once(timeout_sec=0.05)

    def spin_for(self, seconds):
        """Spin for ``seconds`` of wall time."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.05)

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

    def close(self):
        """Stop every process and shut the context down."""
        for process in self._processes:
            processes.stop_process(process)
        for node in self._nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=self.context)
