"""The tests' own probe: entities made while it spins are made at once, and it hears them."""
import time

from std_msgs.msg import Int8

from ros_harness import Probe, RELIABLE


def test_entities_made_while_spinning_do_not_wait_for_the_spin_loop():
    probe = Probe('probe_self_test')
    try:
        start = time.monotonic()
        heard = [probe.subscribe(f'/probe_self_test_{k}', Int8, RELIABLE) for k in range(6)]
        pubs = [probe.publisher(f'/probe_self_test_{k}', Int8, RELIABLE) for k in range(6)]
        made = time.monotonic() - start
        # Generous: with the spin loop taking its lock straight back, each of these waited
        # 5-60 s.
        assert made < 10.0, f'12 entities took {made:.1f} s'
        probe.wait_for(lambda: all(p.get_subscription_count() == 1 for p in pubs), 10,
                       'the probe matching itself')
        msg = Int8(data=7)
        for pub in pubs[:5]:
            pub.publish(msg)
        probe.wait_for(lambda: all(len(h) == 1 for h in heard[:5]), 10, 'five messages')
        probe.destroy_publisher(pubs[5])
        assert len(heard[5]) == 0 and probe.error is None
    finally:
        probe.close()
