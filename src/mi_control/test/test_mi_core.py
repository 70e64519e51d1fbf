"""Error filter, switching decisions, hold-off and the task classifier."""
import math

import pytest

from mi_control.mi_core import ErrorFilter, FuzzyDecision, MIController, MISampler, \
    raw_error, Task, TaskClassifier, TaskStatus, ThresholdDecision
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


GOALS = [(8.0, 0.0), (-4.0, 4.5), (0.0, -4.0)]


def test_task_classifier_navigating_only_toward_the_served_goal():
    tc = TaskClassifier(margin=0.1)
    assert tc.task() == Task.EXPLORING               # nothing known yet
    tc.goals(GOALS)
    tc.belief([0.8, 0.1, 0.1])
    assert tc.task() == Task.EXPLORING               # the expert serves nothing yet
    tc.served((8.0, 0.0))
    assert tc.served_index() == 0 and tc.task() == Task.NAVIGATING
    tc.belief([0.1, 0.8, 0.1])                       # the operator heads for another goal
    assert tc.task() == Task.EXPLORING
    tc.served((-4.0, 4.5))                           # the expert follows the inference
    assert tc.task() == Task.NAVIGATING
    tc.belief([0.42, 0.48, 0.1])                     # no goal stands out
    assert tc.task() == Task.EXPLORING
    tc.served((3.0, 3.0))                            # a target that is not one of the goals
    assert tc.served_index() is None and tc.task() == Task.EXPLORING
    with pytest.raises(ValueError, match='margin'):
        TaskClassifier(margin=1.5)


def test_sampler_judges_only_an_active_task_with_fresh_inputs():
    sampler = MISampler(MIController(ThresholdDecision(0.07), init_samples=1, holdoff=2.0),
                        TaskClassifier(), goal_tolerance=1.0, input_timeout=1.0)
    sampler.set_loa(0.0, 1)
    sampler.expert(0.0, 0.4)
    sampler.odom(0.0, 0.0)
    sampler.pose(0.0, 0.0)
    assert sampler.sample(0.2) is None and sampler.status == TaskStatus.IDLE   # no path
    sampler.path_end((8.0, 0.0))
    assert sampler.sample(0.4) is None               # the operator has not started
    sampler.odom(0.5, 0.3)
    sampled = sampler.sample(0.6)
    assert sampled is not None and sampled.error == pytest.approx(0.1)
    assert sampled.switch                            # E = 0.1 > 0.07 on its first sample
    assert sampler.sample(1.0).holding               # the hold-off
    assert sampler.sample(3.0) is None               # inputs older than 1 s
    sampler.pose(7.5, 0.0)
    sampler.expert(3.0, 0.4)
    sampler.odom(3.0, 0.3)
    assert sampler.sample(3.1) is None and sampler.status == TaskStatus.REACHED


def test_sampler_drops_inputs_that_are_not_finite():
    sampler = MISampler(MIController(ThresholdDecision(0.07), init_samples=1), TaskClassifier())
    sampler.expert(0.0, math.nan)
    sampler.odom(math.inf, 0.1)
    sampler.belief([0.5, math.nan])
    assert not sampler.set_loa(0.0, 7)
    assert sampler.dropped == {'expert': 1, 'odom': 1, 'belief': 1, 'loa': 1}
    assert sampler._expert is None and sampler._odom is None and sampler.loa is None
