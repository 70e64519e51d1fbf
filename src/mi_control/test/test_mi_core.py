"""Error filter, switching decisions, hold-off and the task classifier."""
import math

import pytest

from mi_control.mi_core import ErrorFilter, FuzzyDecision, MIController, raw_error, \
    Task, TaskClassifier, ThresholdDecision
from teleop_common.contract import LOA


def test_raw_error_is_clipped():
    assert raw_error(0.4, 0.35) == pytest.approx(0.05)
    assert raw_error(0.4, -0.3) == 0.1
    assert raw_error(0.0, 0.0) == 0.0


def test_ema_starts_from_the_mean_then_recurses():
    f = ErrorFilter(alpha=0.06, init_samples=4)
    assert [f.update(e) for e in (0.01, 0.02, 0.03)] == [None, None, None]
    assert f.update(0.04) == pytest.approx(0.025)
    assert f.update(0.1) == pytest.approx(0.06 * 0.1 + 0.94 * 0.025)
    f.restart()
    assert not f.ready and f.update(0.05) is None


def test_threshold_and_fuzzy_init_lengths():
    assert MIController(ThresholdDecision()).filter.init_samples == 25
    assert MIController(FuzzyDecision.__new__(FuzzyDecision)).filter.init_samples == 16


def run(controller, errors, t0=0.0, loa=LOA.TELEOP, dt=0.2):
    samples = []
    for k, e in enumerate(errors):
        samples.append(controller.sample(t0 + k * dt, 0.4, 0.4 - e, loa))
    return samples


def test_threshold_switches_when_the_filtered_error_exceeds_it():
    mi = MIController(ThresholdDecision(0.07))
    low = run(mi, [0.02] * 100)
    assert not any(s.switch for s in low)
    assert low[24].ema == pytest.approx(0.02) and math.isnan(low[23].ema)
    high = run(mi, [0.1] * 100, t0=20.0)
    first = next(s for s in high if s.switch)
    # E climbs from 0.02 towards 0.1 with a = 0.06: above 0.07 after about 17 samples.
    assert 15 <= high.index(first) <= 19


def test_holdoff_blocks_a_second_switch_for_ten_seconds():
    mi = MIController(ThresholdDecision(0.07), init_samples=1, holdoff=10.0)
    samples = run(mi, [0.1] * 200)       # 40 s of constant large error at 5 Hz
    times = [s.t for s in samples if s.switch]
    assert times[0] == 0.0
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert gaps and min(gaps) >= 10.0
    assert all(s.holding for s in samples if 0.0 < s.t < 10.0)
    assert all(not math.isnan(s.error) for s in samples)     # still sampling while holding


def test_operator_switch_also_restarts_the_filter():
    mi = MIController(ThresholdDecision(0.07), init_samples=3, holdoff=2.0)
    run(mi, [0.05] * 5)
    mi.loa_changed(1.0)
    assert not mi.filter.ready
    assert mi.sample(2.5, 0.4, 0.3, LOA.TELEOP).holding is True
    assert mi.sample(3.5, 0.4, 0.3, LOA.TELEOP).holding is False
    assert not mi.filter.ready      # collecting its first samples again


def test_no_switch_at_loa_zero():
    mi = MIController(ThresholdDecision(0.07), init_samples=1)
    assert not any(s.switch for s in run(mi, [0.1] * 10, loa=LOA.STOP))


def test_task_classifier():
    tc = TaskClassifier(hold=5.0, flat=0.5)
    tc.belief([0.8, 0.1, 0.1])
    tc.estimate(0.0, 1)
    assert tc.task(1.0) == Task.NAVIGATING
    tc.estimate(2.0, 0)
    assert tc.task(6.9) == Task.EXPLORING and tc.task(7.1) == Task.NAVIGATING
    tc.belief([0.4, 0.35, 0.25])
    assert tc.task(20.0) == Task.EXPLORING
