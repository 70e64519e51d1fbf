"""Workspace tests: every DDS participant in this run uses one domain of its own, a
stopped run still stops the node processes it started, and a module that leaves one
running fails."""
import os
import signal
import sys

import pytest

# Chosen before any ROS context exists, whatever the shell's ROS_DOMAIN_ID (a user's graph,
# or empty): tests never join a user's domain, and two test runs on one host (different
# PIDs) are unlikely to share one. TEST_ROS_DOMAIN_ID chooses it.
os.environ['ROS_DOMAIN_ID'] = os.environ.get('TEST_ROS_DOMAIN_ID') or str(1 + os.getpid() % 100)
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('FASTRTPS_DEFAULT_PROFILES_FILE', os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'config',
    'fastdds_discovery.xml'))


def _interrupted(signum, frame):
    raise KeyboardInterrupt(f'signal {signum}')


# A run stopped with SIGTERM (a CI timeout, kill) unwinds like Ctrl-C: every test's
# finally stops the node processes it started, which run in sessions of their own and
# would otherwise be left running.
signal.signal(signal.SIGTERM, _interrupted)


@pytest.fixture(autouse=True, scope='module')
def no_node_left_running(request):
    """Fail the module whose tests left a node process running, and stop it."""
    yield
    harness = sys.modules.get('ros_harness')
    left = harness.stop_left_running() if harness else []
    if left:
        pytest.fail(f'{request.module.__name__} left node processes running (now stopped): '
                    f'{", ".join(left)}', pytrace=False)
