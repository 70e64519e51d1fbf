"""Metrics on synthetic timelines."""
import math

import numpy as np
import pytest

from teleop_sessions.metrics import accuracy, changes_per_minute, click_wait, delays, \
    first_after, log_loss, Segment, segments, time_in_loa, truth_at


def timeline(pairs, rate=4.0, end=None):
    """Updates at ``rate`` Hz with estimates from [(from_time, estimate)] runs."""
    end = end if end is not None else pairs[-1][0] + 5.0
    times = np.arange(0.0, end + 1e-9, 1.0 / rate)
    est = np.full(len(times), -1)
    for t0, e in pairs:
        est[times >= t0] = e
    return times, est


def test_segments_from_truth():
    segs = segments([(0.0, 1), (10.0, 0), (10.5, 0), (20.0, 2)], 30.0)
    assert segs == [Segment(0.0, 10.0, 1), Segment(10.0, 20.0, 0), Segment(20.0, 30.0, 2)]
    assert truth_at(segs, [5.0, 10.0, 29.0, 30.0, 31.0]).tolist() == [1, 0, 2, 2, -1]


def test_accuracy():
    segs = [Segment(0.0, 10.0, 1)]
    times, est = timeline([(0.0, 0), (2.5, 1)], end=10.0)     # wrong for 2.5 s of 10
    assert accuracy(times, est, segs) == pytest.approx(100 * 31 / 41)
    assert math.isnan(accuracy(times, est, []))


def test_delay_recognised_and_never_recognised():
    segs = [Segment(0.0, 10.0, 1), Segment(10.0, 20.0, 0)]
    times, est = timeline([(0.0, 2), (3.0, 1), (12.0, 2)], end=20.0)
    out = delays(times, est, segs)
    assert out[0]['recognised'] and out[0]['delay'] == pytest.approx(3.0)
    # Goal 0 is never the estimate during the second segment: its full length, reported.
    assert not out[1]['recognised'] and out[1]['delay'] == pytest.approx(10.0)


def test_flicker_shorter_than_a_second_is_not_recognition():
    segs = [Segment(0.0, 10.0, 1)]
    # Right at 1.0-1.5 s (a flicker), wrong until 4 s, right from then on.
    times, est = timeline([(0.0, 2), (1.0, 1), (1.75, 2), (4.0, 1)], end=10.0)
    out = delays(times, est, segs)
    assert out[0]['delay'] == pytest.approx(4.0)
    # A hold that would end after the segment does not count either.
    late = delays(*timeline([(0.0, 2), (9.5, 1)], end=10.0), segs)
    assert not late[0]['recognised']


def test_changes_per_minute():
    # Three changes (2 -> 1 -> 2 -> 1) over 30 s of updates.
    times, est = timeline([(0.0, 2), (3.0, 1), (12.0, 2), (13.0, 1)], end=30.0)
    assert changes_per_minute(times, est) == pytest.approx(6.0)
    assert changes_per_minute(*timeline([(0.0, 1)], end=30.0)) == 0.0
    assert changes_per_minute([5.0], [1]) == 0.0


def test_log_loss():
    segs = [Segment(0.0, 1.0, 0)]
    times = np.array([0.0, 0.5, 1.0])
    beliefs = np.array([[0.1, 0.9], [0.01, 0.99], [1.0, 0.0]])
    assert log_loss(times, beliefs, segs) == pytest.approx((1.0 + 2.0 + 0.0) / 3)


def test_time_in_loa_and_first_after():
    loa = [(0.0, 1), (12.0, 2), (30.0, 1)]
    assert time_in_loa(loa, 2.0, 40.0) == {1: pytest.approx(20.0), 2: pytest.approx(18.0)}
    assert first_after([5.0, 12.0, 30.0], 10.0, 5.0) == 12.0
    assert first_after([5.0, 30.0], 10.0, 5.0) is None


def test_click_wait_counts_each_change_until_the_click_on_its_goal():
    segs = segments([(0.0, 1), (10.0, 0), (20.0, 2)], 30.0)
    # The first leg's click is no change; A is clicked 1.5 s after its change (a click on
    # C before that does not name it); C is clicked 0.5 s before its change.
    clicks = [(0.0, 1), (10.5, 2), (11.5, 0), (19.5, 2)]
    assert click_wait(segs, clicks) == (pytest.approx(1.5), 2)
    # Without a click on the new goal within its segment a change is not counted.
    assert click_wait(segs, [(0.0, 1), (25.0, 0)]) == (0.0, 0)
    assert click_wait(segs[:1], clicks) == (0.0, 0)
