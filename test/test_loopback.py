"""DDS stays on loopback: while the eight nodes of a session run, nothing leaves through
another interface and no interface but lo joins the DDS discovery multicast group. The
project's Fast DDS profile (faster discovery announcements) is the one env.sh sets unless
you have one, and it parses."""
import os
import subprocess
import sys
import time

import pytest

from fault_campaign import Graph
from ros_harness import WORKSPACE

PROFILE = os.path.join(WORKSPACE, 'config', 'fastdds_discovery.xml')

# 239.255.0.1, the RTPS discovery group, as /proc/net/igmp prints it (little-endian hex).
DDS_GROUP = '0100FFEF'


def sent_packets():
    """Packets sent so far by each interface but lo (/proc/net/dev)."""
    out = {}
    with open('/proc/net/dev', encoding='ascii') as handle:
        for line in handle.readlines()[2:]:
            name, fields = line.split(':', 1)
            if name.strip() != 'lo':
                out[name.strip()] = int(fields.split()[9])
    return out


def groups_off_loopback():
    """Multicast groups joined on interfaces other than lo (/proc/net/igmp)."""
    found, device = set(), None
    with open('/proc/net/igmp', encoding='ascii') as handle:
        for line in handle.readlines()[1:]:
            if not line.startswith('\t'):
                device = line.split()[1]
            elif device != 'lo':
                found.add(line.split()[0])
    return found


@pytest.mark.skipif(not os.path.exists('/proc/net/dev') or not sent_packets(),
                    reason='no network interface but lo to watch')
def test_no_packet_leaves_loopback_while_the_whole_graph_runs(tmp_path):
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    graph = Graph(str(tmp_path))          # the eight nodes of a session, and a probe
    try:
        beliefs = graph.outputs['/intent/belief']
        graph.probe.wait_for(lambda: len(beliefs) > 4 and len(graph.outputs['/cmd_vel']) > 4,
                             90, 'the graph talking over DDS')
        before = sent_packets()
        assert DDS_GROUP not in groups_off_loopback()
        time.sleep(8.0)             # several discovery announcements of every participant
        after = sent_packets()
        assert len(beliefs) > 20    # DDS was busy meanwhile
    finally:
        codes, _ = graph.close()
    assert set(codes.values()) == {0}
    # Two packets of slack for the kernel's own neighbour discovery; leaked DDS discovery
    # alone would be several packets a second.
    leaked = {name: after[name] - before[name] for name in before}
    assert sum(leaked.values()) <= 2, f'packets sent off loopback: {leaked}'


def start_a_node(profile):
    """What a process that creates a node with ``profile`` as its Fast DDS profile prints."""
    env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=str(profile))
    run = subprocess.run([sys.executable, '-c', 'import rclpy; rclpy.init(); '
                          'rclpy.create_node("profile_check").destroy_node(); rclpy.shutdown()'],
                         env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stdout
    return run.stdout


def profile_after_env_sh(mine=None):
    """FASTRTPS_DEFAULT_PROFILES_FILE once scripts/env.sh is sourced, with ``mine`` set
    before (or nothing)."""
    env = {k: v for k, v in os.environ.items() if k != 'FASTRTPS_DEFAULT_PROFILES_FILE'}
    if mine:
        env['FASTRTPS_DEFAULT_PROFILES_FILE'] = mine
    run = subprocess.run(['bash', '-c', 'source scripts/env.sh && '
                          'echo "$FASTRTPS_DEFAULT_PROFILES_FILE"'], cwd=WORKSPACE, env=env,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


def test_env_sh_gives_fast_dds_the_projects_profile_unless_you_have_one():
    assert profile_after_env_sh() == PROFILE
    assert profile_after_env_sh('/home/me/my_fastdds.xml') == '/home/me/my_fastdds.xml'


def test_fast_dds_reads_the_projects_profile_and_names_a_broken_one(tmp_path):
    assert 'XMLPARSER' not in start_a_node(PROFILE)
    broken = tmp_path / 'broken.xml'
    with open(PROFILE, encoding='utf-8') as handle:
        broken.write_text(handle.read().replace('<sec>0</sec>', '<sec>half</sec>'))
    assert 'Error parsing' in start_a_node(broken)
