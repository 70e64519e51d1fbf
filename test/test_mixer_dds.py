"""control_mixer as a process over DDS: forwarding by LOA, zero on change, deadman,
dropped commands, zero at shutdown."""
import time

from geometry_msgs.msg import Twist
import pytest
from std_msgs.msg import Bool, Int8

from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE


def twist(v, w=0.0):
    msg = Twist()
    msg.linear.x, msg.angular.z = v, w
    return msg


@pytest.fixture
def mixer():
    node = NodeProcess('mi_control', 'control_mixer', {'initial_loa': 1})
    probe = Probe()
    out = probe.subscribe('/cmd_vel', Twist, RELIABLE)
    loa = probe.subscribe('/mi/loa', Int8, LATCHED)
    pubs = {name: probe.publisher(topic, kind) for name, topic, kind in (
        ('teleop', '/teleop/cmd_vel', Twist), ('nav', '/nav/cmd_vel', Twist),
        ('request', '/mi/loa_request', Int8), ('change', '/mi/loa_change', Bool))}
    probe.wait_for(lambda: len(loa) > 0, 20, '/mi/loa')
    for pub in pubs.values():
        probe.wait_matched(pub)
    yield node, probe, out, loa, pubs
    probe.close()
    node.stop()


def last_v(out):
    return out.last.linear.x if out.last is not None else None


def send_until(probe, pub, msg, out, predicate, what):
    deadline = time.monotonic() + 10
    while not predicate():
        pub.publish(msg)
        time.sleep(0.02)
        assert time.monotonic() < deadline, what


def test_forwarding_follows_the_loa(mixer):
    node, probe, out, loa, pubs = mixer
    assert loa.last.data == 1
    send_until(probe, pubs['teleop'], twist(0.3), out,
               lambda: last_v(out) == 0.3, 'teleop forwarded')
    pubs['nav'].publish(twist(0.7))
    time.sleep(0.2)
    assert all(m.linear.x != 0.7 for m in out.messages)
    count = len(out)
    pubs['request'].publish(Int8(data=2))
    probe.wait_for(lambda: loa.last.data == 2, 5, 'LOA 2')
    probe.wait_for(lambda: len(out) > count, 5, 'the zero on change')
    assert out.messages[count].linear.x == 0.0
    send_until(probe, pubs['nav'], twist(0.7), out, lambda: last_v(out) == 0.7,
               'nav forwarded in autonomy')
    pubs['change'].publish(Bool(data=True))
    probe.wait_for(lambda: loa.last.data == 1, 5, 'the robot-initiated toggle back')
    pubs['request'].publish(Int8(data=0))
    probe.wait_for(lambda: loa.last.data == 0, 5, 'LOA 0')
    before = len(out)
    pubs['teleop'].publish(twist(0.3))
    pubs['change'].publish(Bool(data=True))          # ignored at LOA 0
    time.sleep(0.3)
    assert loa.last.data == 0
    assert all(m.linear.x == 0.0 for m in out.messages[before:])


def test_deadman_zero_and_dropped_nan(mixer):
    node, probe, out, _, pubs = mixer
    send_until(probe, pubs['teleop'], twist(0.4), out, lambda: last_v(out) == 0.4,
               'teleop forwarded')
    stopped = time.monotonic()
    probe.wait_for(lambda: out.last.linear.x == 0.0, 5, 'the deadman zero')
    assert time.monotonic() - stopped >= 0.4
    count = len(out)
    pubs['teleop'].publish(twist(float('nan')))
    pubs['teleop'].publish(twist(5.0))
    probe.wait_for(lambda: 'dropped a teleop command' in node.output(), 5, 'the drop log')
    assert all(m.linear.x == 0.0 for m in out.messages[count:])


def test_zero_command_at_shutdown(mixer):
    node, probe, out, _, pubs = mixer
    send_until(probe, pubs['teleop'], twist(0.5), out, lambda: last_v(out) == 0.5,
               'teleop forwarded')
    pubs['teleop'].publish(twist(0.5))
    assert node.stop() == 0, node.output()[-3000:]
    probe.wait_for(lambda: out.last.linear.x == 0.0, 5, 'the final zero')
