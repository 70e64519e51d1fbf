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
    sampler.pose(0.0, 0.0, 0.0)
    odom = {}

    def drive(t0, t1, speed, expert=True):
        for k in range(int(round(t0 * 50)), int(round(t1 * 50))):
            if expert and k % 5 == 0:
                sampler.expert(k / 50, 0.4)
            got = sampler.odom(k / 50, speed)
            if got is not None:
                odom[round(k / 50, 2)] = got
    drive(0.0, 0.3, 0.0)
    assert odom == {} and sampler.status == TaskStatus.IDLE       # no path yet
    sampler.path_end(0.3, (8.0, 0.0))
    drive(0.3, 0.5, 0.0)
    assert odom == {}                                             # the operator has not started
    drive(0.5, 0.7, 0.3)
    # Samples fall due at 0.05 s past each 0.2 s period, on the odometry stamps.
    assert sorted(odom) == [0.66]
    first = odom[0.66]
    assert first.error == pytest.approx(0.1) and first.switch     # E = 0.1 > 0.07 at once
    drive(0.7, 1.1, 0.3)
    assert [odom[t].holding for t in sorted(odom)[1:]] == [True, True]    # the hold-off
    drive(1.1, 2.5, 0.3, expert=False)                # the suggestions stop: stale
    assert max(odom) == 1.86
    sampler.pose(2.5, 7.5, 0.0)
    drive(2.5, 2.7, 0.3)
    assert sampler.status == TaskStatus.REACHED and max(odom) == 1.86


def test_sampler_uses_what_had_come_by_the_odometry_stamp():
    """Odometry that arrives late is judged with the inputs of its own time (by arrival:
    a bag without send times is re-run so)."""
    sampler = MISampler(MIController(ThresholdDecision(0.07), init_samples=1), TaskClassifier())
    sampler.set_loa(0.0, 1)
    sampler.pose(0.0, 0.0, 0.0)
    sampler.path_end(0.0, (8.0, 0.0))
    sampler.expert(0.0, 0.4)
    sampler.odom(0.0, 0.3)
    sampler.expert(0.3, 0.0)                 # arrives before the odometry stamped 0.25
    late = sampler.odom(0.26, 0.3)
    assert late.error == pytest.approx(0.1)  # against the suggestion of 0.0 s, not 0.3 s


def test_sampler_drops_inputs_that_are_not_finite_or_out_of_order():
    sampler = MISampler(MIController(ThresholdDecision(0.07), init_samples=1), TaskClassifier())
    sampler.expert(0.0, math.nan)
    assert sampler.odom(math.inf, 0.1) is None
    sampler.belief(0.0, [0.5, math.nan])
    assert not sampler.set_loa(0.0, 7)
    sampler.odom(1.0, 0.1)
    assert sampler.odom(0.5, 0.1) is None
    assert sampler.dropped == {'expert': 1, 'odom': 1, 'belief': 1, 'loa': 1,
                               'odom_out_of_order': 1}


def test_sampler_holds_off_from_the_first_sample_that_knows_an_loa_change():
    # Not from its arrival: that differs between the node and the offline re-run.
    mi = MIController(ThresholdDecision(0.07), init_samples=1, holdoff=2.0)
    sampler = MISampler(mi, TaskClassifier())
    sampler.set_loa(0.0, 1)
    sampler.odom(0.05, 0.0)
    sampler.set_loa(1.0, 2)
    sampler.odom(1.05, 0.0)
    assert mi.hold_until == pytest.approx(3.05)


def _sent_sampler():
    sampler = MISampler(MIController(ThresholdDecision(0.07), init_samples=1), TaskClassifier(),
                        order='sent')
    sampler.set_loa(0.0, 1, sent=0)
    sampler.pose(0.0, 0.0, 0.0)
    sampler.path_end(0.0, (8.0, 0.0), sent=0)
    sampler.odom(-0.1, 0.0, sent=1)
    return sampler


def test_sampler_ordered_by_send_time_takes_what_was_sent_before_the_odometry():
    # A suggestion sent after the odometry message but arriving before it is not used:
    # the offline re-run, which takes the messages in send order, does not have it either.
    sampler = _sent_sampler()
    sampler.expert(0.0, 0.32, sent=100)
    sampler.odom(0.0, 0.3, sent=150)
    sampler.expert(0.2, 0.0, sent=300)
    assert sampler.odom(0.25, 0.3, sent=250).error == pytest.approx(0.02)   # 0.32 m/s
    assert not sampler.late
    sampler.expert(0.3, 0.5, sent=240)          # sent before that sample, arrived after it
    assert sampler.late == {'expert': 1}


def test_sampler_ordered_by_send_time_judges_freshness_on_the_odometry_clock():
    # A suggestion's arrival time differs between processes; the stamp of the last
    # odometry message sent before it does not: stale 1 s after that, however it arrived.
    for arrival in (0.3, 1.2):
        sampler = _sent_sampler()
        sampler.odom(0.0, 0.3, sent=90)
        sampler.expert(arrival, 0.32, sent=100)
        assert sampler.odom(0.85, 0.3, sent=200) is not None
        assert sampler.odom(1.05, 0.3, sent=300) is None


def test_sampler_ordered_by_send_time_refuses_inputs_without_one():
    sampler = _sent_sampler()
    sampler.expert(0.0, 0.4)
    assert sampler.odom(0.05, 0.3) is None
    assert sampler.dropped == {'expert_unsent': 1, 'odom_unsent': 1}
    with pytest.raises(ValueError, match='order'):
        MISampler(MIController(ThresholdDecision(0.07)), TaskClassifier(), order='stamp')


def test_sampler_restarts_on_a_clock_that_jumps_back():
    mi = MIController(ThresholdDecision(0.07), init_samples=1, holdoff=10.0)
    sampler = MISampler(mi, TaskClassifier(), input_timeout=1.0)
    sampler.set_loa(0.0, 1)
    sampler.path_end(0.0, (80.0, 0.0))
    t = 0.0
    while t < 100.0:                             # a long session with a switch at its end
        sampler.pose(t, 0.3 * t * 0.01, 0.0)
        sampler.expert(t, 0.4)
        sampler.odom(t, 0.3)
        t = round(t + 0.02, 2)
    assert mi.hold_until > 100.0
    before = sampler.dropped['odom_out_of_order']
    sampler.odom(99.5, 0.3)                      # a little out of order: dropped
    assert sampler.dropped['odom_out_of_order'] == before + 1
    samples = []
    for k in range(1, 15 * 50):                  # the clock restarts from 1 s
        t = 1.0 + k * 0.02
        sampler.pose(t, 0.5, 0.0)
        sampler.expert(t, 0.4)
        got = sampler.odom(t, 0.3)
        if got is not None:
            samples.append(got)
        if k == 1:
            assert sampler.clock_jumps == 1
            assert mi.hold_until <= t + 10.0     # not ~110 s: the hold-off ends on time
    assert sampler.clock_jumps == 1
    judged = [s for s in samples if not s.holding]
    assert judged and judged[0].t == pytest.approx(11.05, abs=0.05)
    assert sampler.loa == LOA.TELEOP             # the LOA it knew is kept
