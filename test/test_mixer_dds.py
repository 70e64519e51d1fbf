"""control_mixer as a process over DDS: forwarding by LOA, zero on change, deadman,
dropped commands, zero at shutdown, restart after a kill, a clock that jumps back."""
import json
import signal
import threading
import time

from geometry_msgs.msg import Twist
import pytest
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, Int8
from std_srvs.srv import Trigger

from ros_harness import CLOCK, LATCHED, NodeProcess, Probe, RELIABLE, SENSOR


def twist(v, w=0.0):
    msg = Twist()
    msg.linear.x, msg.angular.z = v, w
    return msg


@pytest.fixture
def mixer(tmp_path):
    node = NodeProcess('mi_control', 'control_mixer', {'initial_loa': 1,
                                                       'state_file': str(tmp_path / 'm.json')})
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


def test_a_restart_after_a_kill_resumes_the_loa_but_never_autonomy(tmp_path):
    params = {'initial_loa': 1, 'state_file': str(tmp_path / 'mixer.json')}
    probe = Probe()
    loa = probe.subscribe('/mi/loa', Int8, LATCHED)
    request = probe.publisher('/mi/loa_request', Int8)
    node = NodeProcess('mi_control', 'control_mixer', params)

    def restart(sig):
        nonlocal node
        node.proc.send_signal(sig)
        node.wait(timeout=15)
        count = len(loa)
        node = NodeProcess('mi_control', 'control_mixer', params)
        probe.wait_for(lambda: len(loa) > count, 20, 'the restarted mixer\'s LOA')
        return loa.last.data

    try:
        probe.wait_for(lambda: len(loa) > 0, 20, '/mi/loa')
        probe.wait_matched(request)
        for level, resumed in ((0, 0), (2, 1)):          # STOP resumed; autonomy: teleop
            request.publish(Int8(data=level))
            probe.wait_for(lambda: loa.last.data == level, 5, f'LOA {level}')
            assert restart(signal.SIGKILL) == resumed
            # The mixer says why after it has published the LOA.
            said = f'it held {("STOP", "TELEOP", "AUTONOMY")[level]}'
            probe.wait_for(lambda: said in node.output(), 5, f'"{said}" in the log')
            probe.wait_matched(request)
            request.publish(Int8(data=level))
            probe.wait_for(lambda: loa.last.data == level, 5, f'LOA {level}')
            assert restart(signal.SIGINT) == 1           # after a clean stop: initial_loa
            assert 'resumed' not in node.output()
            probe.wait_matched(request)
    finally:
        probe.close()
        node.stop()


def test_a_clock_jumping_back_does_not_disable_the_deadman():
    probe = Probe()
    out = probe.subscribe('/cmd_vel', Twist, RELIABLE)
    clock_pub = probe.publisher('/clock', Clock, CLOCK)
    teleop = probe.publisher('/teleop/cmd_vel', Twist)
    sim = {'t': 100.0}
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            sim['t'] += 0.01
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = int(sim['t']), int(sim['t'] % 1 * 1e9)
            clock_pub.publish(msg)
            time.sleep(0.01)

    ticker = threading.Thread(target=tick, daemon=True)
    ticker.start()
    node = NodeProcess('mi_control', 'control_mixer', {'initial_loa': 1, 'use_sim_time': True,
                                                       'resume_window': 0.0})
    try:
        probe.wait_matched(teleop)
        send_until(probe, teleop, twist(0.4), out, lambda: last_v(out) == 0.4, 'forwarded')
        teleop.publish(twist(0.4))
        sim['t'] = 5.0                                   # the simulator restarted
        jumped = time.monotonic()
        probe.wait_for(lambda: out.last.linear.x == 0.0, 3, 'a deadman zero after the jump')
        assert time.monotonic() - jumped < 1.5
        send_until(probe, teleop, twist(0.3), out, lambda: last_v(out) == 0.3,
                   'forwarding on the new timeline')
        probe.wait_for(lambda: out.last.linear.x == 0.0, 3, 'the deadman on the new timeline')
    finally:
        stop.set()
        ticker.join(2)
        probe.close()
        node.stop()


def answer(probe, client):
    """The mixer's endpoints_matched counts (node_runner serves them in every node)."""
    future = client.call_async(Trigger.Request())
    probe.wait_for(future.done, 10, 'the endpoints_matched answer')
    return json.loads(future.result().message)


def test_it_counts_the_peers_dds_has_matched_with_each_endpoint(mixer):
    node, probe, out, loa, pubs = mixer
    client = probe.client(Trigger, '/control_mixer/endpoints_matched')
    probe.wait_for(client.service_is_ready, 20, 'the endpoints_matched service')
    counts = answer(probe, client)
    assert counts['subscriptions']['/nav/cmd_vel'] == 1     # the probe's
    assert counts['publishers']['/cmd_vel'] == 1
    assert '/rosout' not in counts['publishers']
    # A best-effort publisher never matches the mixer's reliable subscription, though the
    # graph shows it: a session would wait for it (session_tool.unmatched).
    odd = probe.publisher('/nav/cmd_vel', Twist, SENSOR)
    probe.wait_for(lambda: probe.node.count_publishers('/nav/cmd_vel') == 2, 20,
                   'the graph to show the second publisher')
    time.sleep(1.0)
    assert answer(probe, client)['subscriptions']['/nav/cmd_vel'] == 1
    second = probe.publisher('/nav/cmd_vel', Twist)
    deadline = time.monotonic() + 20
    while answer(probe, client)['subscriptions']['/nav/cmd_vel'] < 2:
        assert time.monotonic() < deadline, 'a compatible second publisher was not matched'
        time.sleep(0.1)
    for pub in (odd, second):
        probe.destroy_publisher(pub)
