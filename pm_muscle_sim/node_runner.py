"""The ``main`` shared by the package's node executables: spin, exit statuses, signals."""

import sys

import rclpy
import rclpy.exceptions
from rclpy.executors import ExternalShutdownException

EXIT_CONFIGURATION = 2
"""Exit status for start-up parameters that cannot work."""


class ConfigurationError(RuntimeError):
    """A node's start-up parameters are inconsistent; the message says how."""


def run_node(node_class, name, args=None):
    """Create ``node_class`` and spin it until SIGINT or SIGTERM; return the exit status.

    Bad start-up parameters (a :class:`ConfigurationError`, or a value that rclpy rejects
    against its descriptor) print a message and give :data:`EXIT_CONFIGURATION`.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = node_class()
        rclpy.spin(node)
    except ConfigurationError as error:
        print(f'{name}: invalid configuration: {error}', file=sys.stderr)
        return EXIT_CONFIGURATION
    except rclpy.exceptions.InvalidParameterValueException as error:
        print(f'{name}: invalid parameter: {error}', file=sys.stderr)
        return EXIT_CONFIGURATION
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A signal can shut the context down while the executor builds its wait set; rclpy
        # then raises RCLError ('the given context is not valid') instead of
        # ExternalShutdownException.  That is a clean stop too; anything else is not.
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
