"""The main() every node shares: init, run, clean shutdown, exit code.

SIGINT and SIGTERM both set a stop flag (rclpy's own handlers are off) that the spin loop
checks between callbacks, so the context is still valid and a node can still publish on
its way out (the control mixer's final zero command) before it is destroyed and rclpy is
shut down. The handler does not raise: a KeyboardInterrupt raised in the middle of a
message conversion comes out of pybind11 as a RuntimeError and would kill the node.
A start-up error (bad parameter, bad file) is logged as fatal and gives exit code 1, as
does shutdown work that raises (logged; the DDS teardown still runs).
SIGUSR1 writes the stack of every thread to stderr (the node's log in a session): the
scripts send it to a node that did not stop, before they kill it.
Once ``on_shutdown`` has run (a bag closed, a last command sent), the DDS teardown gets
``TEARDOWN_TIMEOUT`` seconds: the process then exits with its code, saying which step hung.
A step that blocks in C holding the GIL (rclpy's ``destroy_node`` in the middleware, seen
at the end of sessions here) also stops that watchdog thread; faulthandler's own thread
then writes every thread's stack ``TEARDOWN_BACKSTOP`` s later and exits with code 1.
Every node serves ``~/endpoints_matched`` (std_srvs/Trigger: :func:`matched_counts`), which
a session asks before simulated time starts.
"""
import faulthandler
import json
import os
import signal
import sys
import threading
import traceback

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from std_srvs.srv import Trigger

# The executor's wait returns at least this often (s), so that the interpreter gets to run
# the Python signal handler even when no timer or message would wake it.
_WAKE_PERIOD = 0.1
# s: destroying the node and shutting rclpy down can block in the middleware (Fast DDS can,
# after a peer was killed); a user's Ctrl-C must still end the process.
TEARDOWN_TIMEOUT = 5.0
# s after TEARDOWN_TIMEOUT: the watchdog's turn first, as it keeps the exit code.
TEARDOWN_BACKSTOP = 1.0
MATCHED_SERVICE = 'endpoints_matched'
# Every node has these; nothing in a session depends on their first messages.
UNCHECKED = ('/rosout', '/parameter_events')


def matched_counts(node):
    """{'publishers': {topic: subscriptions matched}, 'subscriptions': {topic: publishers
    matched}} of the node's own endpoints (the fewest, for two on one topic), as DDS has
    matched them; what the node's ``~/endpoints_matched`` service answers, as JSON."""
    out = {'publishers': {}, 'subscriptions': {}}
    for kind, endpoints, count in (
            ('publishers', node.publishers, lambda e: e.get_subscription_count()),
            ('subscriptions', node.subscriptions, lambda e: e.get_publisher_count())):
        for endpoint in endpoints:
            topic, matched = endpoint.topic_name, count(endpoint)
            if topic not in UNCHECKED:
                out[kind][topic] = min(matched, out[kind].get(topic, matched))
    return out


def _serve_matching(node):
    def answer(_request, response):
        response.success, response.message = True, json.dumps(matched_counts(node))
        return response
    node.create_service(Trigger, '~/' + MATCHED_SERVICE, answer)


def run_node(factory, name, args=None, spin=None):
    """Create the node with ``factory()``, spin it (or ``spin(node, stop)``) until shut down.

    ``stop`` is a ``threading.Event`` set by SIGINT or SIGTERM; a custom spin returns once
    it is set. The node may define ``on_shutdown()``, called before it is destroyed, and set
    ``finished`` to end the spin (a node whose job is done). Returns the exit code.
    """
    stop = threading.Event()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    node = None
    code = 0
    try:
        node = factory()
        _serve_matching(node)
        if spin is None:
            executor = SingleThreadedExecutor(context=node.context)
            executor.add_node(node)
            while node.context.ok() and not (stop.is_set() or getattr(node, 'finished', False)):
                executor.spin_once(timeout_sec=_WAKE_PERIOD)
        elif not stop.is_set():
            spin(node, stop)
    except ExternalShutdownException:
        pass
    except ValueError as exc:     # ParameterError, ScenarioError, MapError, ... at start
        rclpy.logging.get_logger(name).fatal(str(exc))
        code = 1
    finally:
        if node is not None:
            shutdown = getattr(node, 'on_shutdown', None)
            if shutdown is not None and node.context.ok():
                try:
                    shutdown()
                except Exception:   # the teardown still runs; the exit code says it failed
                    rclpy.logging.get_logger(name).error(
                        f'shutdown failed:\n{traceback.format_exc()}')
                    code = 1
        step = ['destroying the node']
        # An exception on its way out (a crash) must not end as exit code 0.
        failed = code if sys.exc_info()[0] is None else 1
        watchdog = threading.Timer(TEARDOWN_TIMEOUT, _give_up, (name, step, failed))
        watchdog.daemon = True
        watchdog.start()
        faulthandler.dump_traceback_later(TEARDOWN_TIMEOUT + TEARDOWN_BACKSTOP, exit=True)
        if node is not None:
            node.destroy_node()
        step[0] = 'shutting down rclpy'
        rclpy.try_shutdown()
        faulthandler.cancel_dump_traceback_later()
        watchdog.cancel()
    return code


def _give_up(name, step, code):
    """The teardown hangs: say where, and end the process with its exit code."""
    sys.stdout.flush()
    sys.stderr.write(f'[WARN] [{name}]: {step[0]} did not finish within {TEARDOWN_TIMEOUT:g} '
                     f's; exiting without it\n')
    sys.stderr.flush()
    os._exit(code)
