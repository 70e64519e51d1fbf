"""DDS stays on loopback: while a graph runs, nothing leaves through another interface and
no interface but lo joins the DDS discovery multicast group."""
import os
import time

from std_msgs.msg import Float32MultiArray
import pytest

from ros_harness import NodeProcess, Probe, RELIABLE

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'scenarios', 'three_goals.yaml')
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
def test_no_packet_leaves_loopback_while_the_graph_runs():
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    procs = [NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO,
                                                     'camera_enabled': False}),
             NodeProcess('intent_inference', 'intent_filter', {'scenario': SCENARIO,
                                                               'use_sim_time': True}),
             NodeProcess('mi_control', 'control_mixer', {'use_sim_time': True,
                                                         'resume_window': 0.0})]
    probe = Probe()
    try:
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        probe.wait_for(lambda: len(beliefs) > 4, 60, 'the graph talking over DDS')
        before = sent_packets()
        assert DDS_GROUP not in groups_off_loopback()
        time.sleep(8.0)             # several discovery announcements of every participant
        after = sent_packets()
        count = len(beliefs)
        assert count > 20           # DDS was busy meanwhile
    finally:
        probe.close()
        for proc in procs:
            proc.stop()
    # Two packets of slack for the kernel's own neighbour discovery; leaked DDS discovery
    # alone would be several packets a second.
    leaked = {name: after[name] - before[name] for name in before}
    assert sum(leaked.values()) <= 2, f'packets sent off loopback: {leaked}'
