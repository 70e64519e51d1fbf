"""The main() every node shares: init, run, clean shutdown, exit code.

SIGINT and SIGTERM both raise KeyboardInterrupt in the main thread (rclpy's own handlers
are off) while the context is still valid, so a node can still publish on its way out
(the control mixer's final zero command) before it is destroyed and rclpy is shut down.
A start-up error (bad parameter, bad file) is logged as fatal and gives exit code 1.
"""
import signal

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

# The executor's wait returns at least this often (s), so that the interpreter gets to run
# the Python signal handler even when no timer or message would wake it.
_WAKE_PERIOD = 0.1


def _interrupt(signum, frame):
    # Once: a second signal (Ctrl-C reaches the process group, then a launcher's own
    # SIGINT) must not interrupt the clean shutdown the first one started.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise KeyboardInterrupt(signal.Signals(signum).name)


def run_node(factory, name, args=None, spin=None):
    """Create the node with ``factory()``, spin it (or ``spin(node)``) until shut down.

    The node may define ``on_shutdown()``, called before it is destroyed, and set
    ``finished`` to end the spin (a node whose job is done). Returns the exit code.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, _interrupt)
    signal.signal(signal.SIGTERM, _interrupt)
    node = None
    code = 0
    try:
        node = factory()
        if spin is None:
            executor = SingleThreadedExecutor(context=node.context)
            executor.add_node(node)
            while node.context.ok() and not getattr(node, 'finished', False):
                executor.spin_once(timeout_sec=_WAKE_PERIOD)
        else:
            spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as exc:     # ParameterError, ScenarioError, MapError, ... at start
        rclpy.logging.get_logger(name).fatal(str(exc))
        code = 1
    finally:
        if node is not None:
            shutdown = getattr(node, 'on_shutdown', None)
            if shutdown is not None and node.context.ok():
                shutdown()
            node.destroy_node()
        rclpy.try_shutdown()
    return code
