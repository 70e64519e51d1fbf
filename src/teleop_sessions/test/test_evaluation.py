"""Evaluation on synthetic sessions: MI switches by initiator, false switches, reaction
times; messages matched to updates; goal sets changed at run time."""
import math
import os

import numpy as np
import pytest

from teleop_sessions.evaluation import align, in_time_order, IntentRun, late_clicks, \
    live_run, live_variant, mi_metrics, parse_mi_variant, replay_mi, Variant
from teleop_sessions.session_data import Session
from teleop_common.scenario import load_scenario

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def synthetic():
    scenario = load_scenario(os.path.join(CONFIG, 'scenarios', 'm1_operator_distraction.yaml'))
    t = np.arange(0.0, 60.0, 0.05)
    # Drives toward A (6, -3) along y = -3 at 0.3 m/s, except during the scripted stop
    # 12-15 s (autonomy carries on from 15 s); within 0.7 m of A at x = 5.3 m: t = 40.67 s.
    speed = np.where((t >= 12) & (t < 15), 0.0, 0.3)
    x = np.minimum(-6.0 + np.cumsum(speed) * 0.05, 6.0)
    poses = np.column_stack([t, x, np.full_like(t, -3.0), np.zeros_like(t)])
    teleop = np.column_stack([t, np.where((t >= 12) & (t < 32), 0.0, 0.3)])
    s = Session('synthetic', {'mi': 'fuzzy'}, scenario, poses=poses)
    s.grid = scenario.world.rasterise(0.05)
    s.truth = [(0.0, 0)]
    s.loa = [(0.0, 1), (15.2, 2), (38.0, 1), (40.5, 2)]
    s.loa_changes = [15.1, 40.4]          # robot-initiated
    s.loa_requests = [(37.9, 1)]          # the operator took control back
    s.teleop_speed = teleop
    s.start, s.end = 0.0, 60.0
    s.collisions = 1
    return s


def test_switches_by_initiator_false_switches_and_reaction():
    m = mi_metrics(synthetic())
    assert [(sw['t'], sw['by']) for sw in m['switches']] == [
        (15.2, 'robot'), (38.0, 'operator'), (40.5, 'robot')]
    assert m['robot_switches'] == 2 and m['operator_switches'] == 1
    # The takeover during the scripted stop answers it; the one at 40.5 s took control
    # from an operator driving toward its goal: false.
    assert m['false_switches'] == 1 and m['false_switch_times'] == [40.5]
    assert m['reactions'] == [{'degradation': 'operator_pause', 'start': 12.0,
                               'reaction': pytest.approx(3.2)}]
    assert m['time_in_loa'] == {'teleop': pytest.approx(15.2 + 2.5),
                                'autonomy': pytest.approx(60.0 - 17.7)}
    assert m['collisions'] == 1
    assert m['completion_time'] == pytest.approx(40.65, abs=0.06)


def test_a_leg_given_up_is_named_and_leaves_no_completion_time():
    reached = synthetic()
    reached.info['seed'] = 1
    m = mi_metrics(reached)
    assert m['legs_not_reached'] == [] and m['completion_time'] == pytest.approx(40.65, abs=0.06)
    short = synthetic()
    short.info['seed'] = 1
    short.poses = short.poses[short.poses[:, 1] < 4.0]      # never within 0.7 m of A
    m = mi_metrics(short)
    assert m['legs_not_reached'] == ['A'] and m['completion_time'] is None
    # Without the operator's seed the legs are unknown: nothing is claimed.
    assert mi_metrics(synthetic())['legs_not_reached'] == []


def test_variant_parsing():
    v = Variant.parse('fast:profile=thesis,delta=0.1,path_model=euclidean,l_norm_auto=true')
    assert (v.name, v.profile, v.path_model) == ('fast', 'thesis', 'euclidean')
    assert v.l_norm_auto
    assert v.overrides == (('delta', 0.1),)
    with pytest.raises(ValueError):
        Variant.parse(':delta=0.1')
    # A bad value or name is refused where the variant is given, naming it.
    with pytest.raises(ValueError, match="'x:beta=abc': beta expects a number, got 'abc'"):
        Variant.parse('x:beta=abc')
    with pytest.raises(ValueError, match='beta must be >= 0'):
        Variant.parse('x:profile=progress,beta=-1')
    with pytest.raises(ValueError, match="no filter constant 'bta'"):
        Variant.parse('x:profile=progress,bta=1')
    with pytest.raises(ValueError, match='unknown profile'):
        Variant.parse('x:profile=fast')


def pose(t, sent=None):
    return ('pose', t, ((t, 0.0, 0.0, 0.0), 'map', sent))


def test_late_clicks_move_before_the_pose_that_must_see_them():
    click = ('click', 1.31, (4.0, 3.0, 1.0, 'map'))            # stamped 1.0 s
    events = [pose(0.95), pose(1.0), pose(1.05), pose(1.1), pose(1.25), pose(1.3), click,
              pose(1.35)]
    # With a 0.2 s latency the click counts from the first update stamped after 1.2 s: it
    # must come before the pose of 1.25 s, whatever the recorder's order.
    ordered = in_time_order(events, 0.2)
    assert ordered.index(click) == 4 and ordered[5] == pose(1.25)
    assert sorted(map(str, ordered)) == sorted(map(str, events))
    # It is reported late: its stamp and when the recorder got it.
    assert late_clicks(events, 0.2) == [(1.0, 1.31)]
    # A click that arrived in time is not late; it too sits just before that pose.
    click = ('click', 0.96, (4.0, 3.0, 1.0, 'map'))
    early = [pose(0.95), click, pose(1.0), pose(1.25)]
    assert in_time_order(early, 0.2) == [pose(0.95), pose(1.0), click, pose(1.25)]
    assert late_clicks(early, 0.2) == []
    # A recorder that stalled: the click reaches it with poses stamped before the click,
    # but at 1.5 s, after the update it must join (1.25 s) went by live.
    stalled = [pose(0.95), ('pose', 1.5, ((1.0, 0.0, 0.0, 0.0), 'map', None)),
               ('click', 1.5, (4.0, 3.0, 1.0, 'map')), pose(1.25)]
    assert late_clicks(stalled, 0.2) == [(1.0, 1.5)]
    # A recorder whose poses lag 1.3 s: the click, received at once, comes before poses
    # stamped earlier; it moves after them, to the pose that must see it.
    lagging = [('pose', 2.4 + 0.05 * k, ((1.1 + 0.05 * k, 0.0, 0.0, 0.0), 'map', None))
               for k in range(36)]
    ahead = ('click', 2.51, (4.0, 3.0, 2.5, 'map'))
    lagging.insert(3, ahead)
    ordered = in_time_order(lagging, 0.2)
    assert ordered[ordered.index(ahead) + 1][2][0][0] == pytest.approx(2.75)
    assert ordered[ordered.index(ahead) - 1][2][0][0] == pytest.approx(2.7)
    # A stamp the filter clamps (0, or another clock) stays where the click arrived.
    for stamp in (0.0, 1.7e9, 7.0):
        odd = ('click', 1.31, (4.0, 3.0, stamp, 'map'))
        stream = [pose(1.25), pose(1.3), odd, pose(1.35)]
        assert in_time_order(stream, 0.2) == stream
    # One 1.26 s late (a loaded machine) keeps its stamp: it goes before the pose that must
    # see it, as the live filter re-runs its updates from there.
    slow = ('click', 1.31, (4.0, 3.0, 0.04, 'map'))
    assert in_time_order([pose(1.25), pose(1.3), slow, pose(1.35)], 0.2)[0] == slow


def test_an_loa_change_moves_before_the_first_pose_sent_after_it():
    # Poses sent 10 ms apart; LOA 2 sent between the second and the third pose but received
    # after the fourth (the recorder's order), LOA 1 received before a pose sent earlier.
    poses = [pose(1.0 + 0.05 * k, sent=1_000_000_000 + 10_000_000 * k) for k in range(6)]
    late = ('loa', 1.16, (2, 1_015_000_000))
    early = ('loa', 1.17, (1, 1_045_000_000))
    events = poses[:4] + [late, early] + poses[4:]
    assert in_time_order(events, 0.2) == poses[:2] + [late] + poses[2:5] + [early, poses[5]]
    # The operator's commands (no header either) move the same way.
    steer = ('command', 1.16, (0.4, 0.5, 1_015_000_000))
    events = poses[:4] + [steer] + poses[4:]
    assert in_time_order(events, 0.2) == poses[:2] + [steer] + poses[2:]
    # Without send times (a bag from an earlier recorder) the recorder's order stands.
    unsent = [pose(1.0 + 0.05 * k) for k in range(6)]
    events = unsent[:4] + [('loa', 1.16, (2, None))] + unsent[4:]
    assert in_time_order(events, 0.2) == events


def test_variant_rate_and_switches():
    v = Variant.parse('x:profile=progress,rate=20,click_restarts=false,turn_releases=no')
    assert v.rate == 20.0 and ('click_restarts', False) in v.overrides
    assert not v.params().turn_releases and not v.params().click_restarts
    assert '20 Hz' in v.describe()


def test_mi_variant_parsing():
    assert parse_mi_variant('quick:controller=fuzzy,alpha=0.1,init_samples=8') == \
        ('quick', {'controller': 'fuzzy', 'alpha': 0.1, 'init_samples': 8})
    with pytest.raises(ValueError, match='unknown key'):
        parse_mi_variant('x:controller=fuzzy,speed=3')
    with pytest.raises(ValueError, match='controller'):
        parse_mi_variant('x:alpha=0.1')
    with pytest.raises(ValueError, match="controller must be one of .* got 'fuzy'"):
        parse_mi_variant('x:controller=fuzy')
    with pytest.raises(ValueError, match=r'alpha must be in \(0, 1\], got 2.0'):
        parse_mi_variant('x:controller=fuzzy,alpha=2')
    with pytest.raises(ValueError, match="init_samples expects a number, got '8.5'"):
        parse_mi_variant('x:controller=fuzzy,init_samples=8.5')


def test_recorded_messages_are_matched_to_the_updates_they_report():
    updates = [0.0, 0.25, 0.5, 0.75, 1.0]
    values = [0.1, 0.2, 0.3, 0.4, 0.5]
    # One message lost (the update at 0.5): it costs that update only.
    assert list(align(updates, values, [0.01, 0.26, 0.76, 1.01], [0.1, 0.2, 0.4, 0.5])) == \
        [0, 1, 3, 4]
    # One logged 0.3 s late (after the next update), then one on time.
    assert list(align(updates, values, [0.0, 0.55, 0.51], [0.1, 0.2, 0.3])) == [0, 1, 2]
    # A burst logged 2.3 s late (a loaded recorder), values held alike for a while: each
    # message on its own update, in order.
    held = [0.1, 0.1, 0.1, 0.2, 0.3]
    assert list(align(updates, held, [2.3, 2.55, 2.8, 3.05, 3.3], held)) == [0, 1, 2, 3, 4]
    # A recorder whose clock trails a little still finds the right update.
    assert list(align(updates, values, [-0.02, 0.24], [0.1, 0.2])) == [0, 1]
    # Never the same update twice, none out of reach.
    assert list(align(updates, values, [0.26, 0.27], [0.2, 0.2])) == [1, -1]
    assert list(align(updates, values, [7.0, -0.5], [0.5, 0.1])) == [-1, -1]
    assert list(align([], [], [0.1], [0.1])) == [-1]


def test_a_goal_set_changed_at_run_time_is_evaluated_per_goal_set():
    """Three goals, then (at 10 s, on /intent/set_goals) two of them: each set gets its own
    metrics, the true goal renumbered into it, and the run goes on across the change."""
    from types import SimpleNamespace
    from teleop_sessions.evaluation import evaluate, goal_set_spans
    goals = [('A', 5.0, 0.0), ('B', 0.0, 5.0), ('C', -5.0, 0.0)]
    s = Session('two-sets', {}, SimpleNamespace(goals=goals))
    t = np.arange(0.0, 20.0, 0.05)
    s.poses = np.column_stack([t, 0.2 * t, np.zeros_like(t), np.zeros_like(t)])
    s.events = [('pose', stamp, ((stamp, x, y, yaw), 'map', None))
                for stamp, x, y, yaw in s.poses]
    s.goal_sets = [[0.0, ('A', 'B', 'C'), np.array([g[1:] for g in goals])],
                   [10.0, ('B', 'A'), np.array([goals[1][1:], goals[0][1:]])]]
    s.truth = [(0.0, 0)]                                  # heading for A all along
    s.start, s.end = 0.0, 20.0
    report, _, _ = evaluate(s, variants=(Variant('euclidean', path_model='euclidean'),))
    spans = goal_set_spans(s)
    assert [(a, b, names) for a, b, names, _ in spans] == [(0.0, 10.0, ('A', 'B', 'C')),
                                                           (10.0, math.inf, ('B', 'A'))]
    first, second = report['intent_by_goal_set']
    assert first['names'] == ['A', 'B', 'C'] and second['names'] == ['B', 'A']
    # Driving straight at A: recognised in both sets, A being index 1 in the second.
    assert first['intent']['euclidean']['accuracy'] > 0.8
    assert second['intent']['euclidean']['accuracy'] > 0.95
    assert report['intent']['euclidean']['accuracy'] == second['intent']['euclidean'][
        'accuracy']


def test_live_variant_takes_the_filter_settings_of_the_sessions_parameter_files(tmp_path):
    (tmp_path / 'params').mkdir()
    (tmp_path / 'params' / '01-op.yaml').write_text(
        'sim_operator:\n  ros__parameters:\n    novice: {speed: 0.2}\n')
    (tmp_path / 'params' / '02-f.yaml').write_text(
        'intent_filter:\n  ros__parameters:\n    beta: 3.0\n    delta: -1.0\n'
        '    l_norm: 0.0\n    update_rate: 20.0\n    tie_break: nearest\n'
        '    path_model: euclidean\n    profile: boir\n    turn_releases: \'false\'\n'
        '    click_restarts: \'\'\n    click_update: false\n    click_latency: 0.0\n')
    info = {'intent_profile': 'progress'}
    plain = live_variant(Session(str(tmp_path), info, None))
    # Recorded before session.yaml said how lengths were read: at the cell, as then.
    assert plain == Variant('progress', profile='progress', click_update=False,
                            overrides=(('length_lookup', 'cell'),))
    # Another node's settings leave the filter as its profile.
    info['params_files'] = ['params/01-op.yaml']
    assert live_variant(Session(str(tmp_path), info, None)) == plain
    # The filter's: each constant that is not -1, the rate, the path model; the profile
    # stays session.yaml's (run_session.sh's --intent wins over a file).
    info['params_files'] = ['params/01-op.yaml', 'params/02-f.yaml']
    live = live_variant(Session(str(tmp_path), info, None))
    assert (live.profile, live.path_model, live.rate, live.l_norm_auto, live.latency) == \
        ('progress', 'euclidean', 20.0, True, 0.0)
    # A session recorded before session.yaml said (the default was a click that waits).
    assert not plain.click_update and plain.latency == 0.2 and not live.click_update
    assert 'clicks joining the first update 0 s after them' in live.describe()
    # session.yaml says how the node took clicks when it was recorded; a file still wins.
    recorded = {'intent_profile': 'progress', 'intent_click_update': True,
                'intent_length_lookup': 'bilinear'}
    default = live_variant(Session(str(tmp_path), recorded, None))
    assert default == Variant('progress', profile='progress')
    assert 'click' not in default.describe()
    recorded['params_files'] = info['params_files']
    from_files = live_variant(Session(str(tmp_path), recorded, None))
    assert not from_files.click_update
    assert dict(from_files.overrides)['length_lookup'] == 'bilinear'
    assert dict(live.overrides) == {'beta': 3.0, 'tie_break': 'nearest', 'turn_releases': False,
                                    'length_lookup': 'cell'}
    (tmp_path / 'params' / '03-l.yaml').write_text(
        'intent_filter:\n  ros__parameters:\n    length_lookup: cell\n')
    recorded['params_files'] = ['params/03-l.yaml']
    assert live_variant(Session(str(tmp_path), recorded, None)).params().length_lookup == 'cell'
    assert live.params().beta == 3.0 and live.params().delta == plain.params().delta
    assert plain.params().turn_releases and not live.params().turn_releases
    assert live_variant(Session(str(tmp_path), {}, None)) is None


def test_the_live_run_names_the_goal_the_node_published_not_the_most_probable():
    """The node's tie rule can keep a goal that is not the most probable: the live run's
    estimate is the last /intent/goal before the next belief (it follows its belief)."""
    times = np.array([0.0, 0.25, 0.5, 0.75])
    beliefs = np.array([[0.5, 0.5], [0.45, 0.55], [0.4, 0.6], [0.2, 0.8]])
    reference = IntentRun(('A', 'B'), times, beliefs, np.array([0, 0, 0, 1]))
    session = Session('s', {}, None)
    session.live_beliefs = [(t + 0.01, b) for t, b in zip(times, beliefs)]
    # -1 at start, A with the first belief, B with the last (logged just after it).
    session.live_goals = [(-1.0, -1), (0.011, 0), (0.762, 1)]
    run, matched = live_run(session, reference)
    assert list(matched) == [0, 1, 2, 3]
    assert list(run.estimates) == [0, 0, 0, 1]
    # A bag without /intent/goal: the most probable goal.
    session.live_goals = []
    assert list(live_run(session, reference)[0].estimates) == [0, 1, 1, 1]


def test_a_noisy_variant_is_not_taken_for_the_live_run():
    from teleop_sessions.evaluation import _same_run
    live = Variant('live', profile='progress')
    assert _same_run(Variant('progress', profile='progress', rate=4.0), live)
    assert not _same_run(Variant.parse('noisy:profile=progress,pose_noise=0.05'), live)
    assert not _same_run(Variant.parse('thin:profile=progress,pose_rate=5'), live)
    assert not _same_run(Variant('progress', profile='progress', rate=20.0), live)


@pytest.mark.parametrize('text, message', [
    ('- {t: 0, goal: B}\n- {t: 0, goal: A}\n', 'entry 1: t must be'),
    ('- {t: -1, goal: B}\n', 'entry 0: t must be'),
    ('- {t: .nan, goal: B}\n', 'entry 0: t must be'),
    ('- {t: 1, goal: D}\n', "entry 0: no goal 'D'"),
    ('- {t: 1, goal: B, note: x}\n', 'entry 0: expected'),
    ('{t: 1, goal: B}\n', 'expected a list'),
    ('- [unclosed\n', 'not valid YAML'),
])
def test_a_truth_file_is_read_on_the_sessions_clock_and_bad_ones_named(tmp_path, text,
                                                                       message):
    from teleop_sessions.evaluation import truth_from_file, TruthError
    s = Session('person', {}, None)
    s.goal_sets = [[0.0, ('A', 'B', 'C'), np.zeros((3, 2))]]
    s.start = 2.0
    good = tmp_path / 'good.yaml'
    good.write_text('- {t: 0, goal: B}\n- {t: 12.5, goal: A}\n')
    assert truth_from_file(str(good), s) == [(2.0, 1), (14.5, 0)]
    bad = tmp_path / 'bad.yaml'
    bad.write_text(text)
    with pytest.raises(TruthError, match=message):
        truth_from_file(str(bad), s)


def test_a_set_of_sessions_is_tabled_per_scenario_beside_the_thesis():
    from teleop_sessions.evaluate_cli import scenario_table

    def report(scenario, profile, live, boir):
        return {'session': {'scenario': scenario, 'profile': profile},
                'intent': {'live': {'accuracy': live[0], 'mean_delay': live[1]},
                           'boir': {'accuracy': boir[0], 'mean_delay': boir[1]}}}

    free = {'session': {'scenario': 's1b', 'profile': 'human'},
            'intent': {'live': {'accuracy': None, 'mean_delay': float('nan')}}}
    rows = scenario_table([report('s1b', 'human', (80.0, 2.0), (90.0, 1.0)),
                           report('s1b', 'human', (90.0, 4.0), (92.0, 1.5)),
                           report('office', 'human', (70.0, 10.0), (60.0, 20.0)), free])
    assert rows[2] == ('| office | 1 | human | - | - | 70.0 ± 0.0 | 10.00 ± 0.00 | '
                       '60.0 ± 0.0 | 20.00 ± 0.00 |')
    assert rows[3] == ('| s1b | 2 | human | 83.97 ± 3.51 | 3.20 ± 0.68 | 85.0 ± 7.1 | '
                       '3.00 ± 1.41 | 91.0 ± 1.4 | 1.25 ± 0.35 |')
    assert len(rows) == 4                       # the session without a true goal is left out
    assert scenario_table([free]) == []


def _mi_session(expert_logged_after_odom, sent):
    """An MI session's inputs: a suggestion sent before the odometry message of a sample
    but recorded after it (the recorder received it later)."""
    s = Session('mi', {}, None)
    ns = (lambda k: k) if sent else (lambda k: None)
    s.mi_inputs = [('loa', 0.0, 1, ns(1)), ('path', 0.0, (8.0, 0.0), ns(2)),
                   ('pose', 0.0, (0.0, 0.0, 0.0), ns(3)), ('expert', 0.0, 0.32, ns(4)),
                   ('odom', 0.01, (0.0, 0.3), ns(5))]
    late = [('expert', 0.3, 0.0, ns(6)), ('odom', 0.3, (0.25, 0.3), ns(7))]
    s.mi_inputs += late[::-1] if expert_logged_after_odom else late
    return s


def test_the_mi_replay_takes_the_inputs_in_the_order_they_were_sent():
    errors = [replay_mi(_mi_session(after, True), 'threshold', init_samples=1)[-1].error
              for after in (False, True)]
    assert errors == pytest.approx([0.1, 0.1])           # against 0.0 m/s, sent first
    # Without send times (an earlier recorder), by arrival: the suggestion came at 0.3 s,
    # after the sample stamped 0.25 s, which takes the one before (0.32 m/s).
    errors = [replay_mi(_mi_session(after, False), 'threshold', init_samples=1)[-1].error
              for after in (False, True)]
    assert errors == pytest.approx([0.02, 0.02])


def test_the_evaluator_refuses_a_bad_path_or_variant_naming_it(tmp_path, capsys):
    from teleop_sessions.evaluate_cli import main
    loose = tmp_path / 'loose'
    loose.mkdir()
    (loose / 'robot_0.mcap').write_bytes(b'')
    for argv, says in (([str(tmp_path / 'none')], f"no session folder {tmp_path / 'none'}"),
                       ([str(tmp_path)], 'no session bags (metadata.yaml)'),
                       ([str(loose / 'robot_0.mcap')], "is a file: give the bag's folder"),
                       ([str(loose)], 'has .mcap files but no metadata.yaml'),
                       (['--variant', 'x:profile=progress,beta=-1', str(tmp_path)],
                        'beta must be >= 0'),
                       (['--mi-variant', 'y:controller=nope', str(tmp_path)],
                        "got 'nope'")):
        with pytest.raises(SystemExit) as stop:
            main(argv)
        assert stop.value.code == 2
        assert says in capsys.readouterr().err


def _foreign_bag(path):
    """A rosbag2 MCAP bag written by another tool (rosbags' writer): the intent filter's
    goals and the poses of a robot driving from (0, -4) straight at C (4, 3.5), in a map
    frame called ``world`` (the filter's map_frame); no /map, no session or scenario
    file."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import get_typestore, Stores
    store = get_typestore(Stores.ROS2_JAZZY)
    types = store.types
    pose_type, goals_type = 'geometry_msgs/msg/PoseStamped', 'geometry_msgs/msg/PoseArray'
    heading = math.atan2(7.5, 4.0)

    def header(t):
        return types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=int(t), nanosec=round(t % 1 * 1e9)),
            frame_id='world')

    def pose(x, y, yaw=0.0):
        return types['geometry_msgs/msg/Pose'](
            position=types['geometry_msgs/msg/Point'](x=x, y=y, z=0.0),
            orientation=types['geometry_msgs/msg/Quaternion'](
                x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))
    with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
        goals = writer.add_connection('/intent/goals', goals_type, typestore=store)
        poses = writer.add_connection('/pose', pose_type, typestore=store)
        start = 100.0
        writer.write(goals, int(start * 1e9), store.serialize_cdr(types[goals_type](
            header=header(start), poses=[pose(x, 3.5) for x in (-4.0, 0.0, 4.0)]), goals_type))
        for k in range(300):
            t, s = start + 0.05 * k, min(0.4 * 0.05 * k, 7.0)
            writer.write(poses, int(t * 1e9), store.serialize_cdr(types[pose_type](
                header=header(t), pose=pose(s * math.cos(heading),
                                            -4.0 + s * math.sin(heading), heading)),
                pose_type))


def test_a_bag_without_a_map_is_refused_naming_it_and_evaluated_with_one(tmp_path, capsys):
    import cv2
    import json
    import yaml
    from teleop_sessions.evaluate_cli import main
    bag = tmp_path / 'robot'
    _foreign_bag(str(bag))
    # The S1 room as a map_server map: 14 x 10 m at 0.1 m, walls round it.
    image = np.full((100, 140), 254, dtype=np.uint8)
    image[[0, -1], :] = image[:, [0, -1]] = 0
    cv2.imwrite(str(tmp_path / 'room.png'), image)
    (tmp_path / 'room.yaml').write_text(yaml.safe_dump({
        'image': 'room.png', 'resolution': 0.1, 'origin': [-7.0, -5.0, 0.0], 'negate': 0,
        'occupied_thresh': 0.65, 'free_thresh': 0.196}))
    (tmp_path / 'truth.yaml').write_text('[{t: 0.0, goal: G3}]\n')
    assert main([str(bag), '--no-plots', '--out', str(tmp_path / 'none')]) == 1
    said = capsys.readouterr().err
    assert f'{bag}: no /map in the bag' in said and '--map MAP_YAML' in said
    assert not (tmp_path / 'none').exists()
    # Straight-line distances need no map; the map plans the geodesic paths.
    for argv, out in ((['--variant', 'straight:path_model=euclidean'], 'straight'),
                      (['--map', str(tmp_path / 'room.yaml')], 'mapped')):
        assert main([str(bag), '--no-plots', '--truth', str(tmp_path / 'truth.yaml'),
                     '--out', str(tmp_path / out)] + argv) == 0
    with open(tmp_path / 'mapped' / 'robot' / 'evaluation.json', encoding='utf-8') as handle:
        report = json.load(handle)
    assert report['intent']['progress']['accuracy'] > 80
    assert report['intent']['progress']['segments'][0]['goal'] == 'G3'
    with pytest.raises(SystemExit) as stop:
        main([str(bag), '--map', str(tmp_path / 'missing.yaml')])
    assert stop.value.code == 2 and 'missing.yaml' in capsys.readouterr().err


def _driving_at_a_with_a_click_on_c(recorded_at):
    """A session driving toward A for 8 s, with a click on C stamped 5.1 s that the
    recorder logged at ``recorded_at``."""
    from types import SimpleNamespace
    goals = [('A', 5.0, 0.0), ('B', 0.0, 5.0), ('C', -5.0, 0.0)]
    s = Session('click', {}, SimpleNamespace(goals=goals))
    t = np.arange(0.0, 8.0, 0.05)
    events = [('pose', stamp, ((stamp, 0.2 * stamp, 0.0, 0.0), 'map', None)) for stamp in t]
    events.insert(int(np.searchsorted(t, recorded_at)),
                  ('click', recorded_at, (-5.0, 0.0, 5.1, 'map')))
    s.events = events
    s.goal_sets = [[0.0, ('A', 'B', 'C'), np.array([g[1:] for g in goals])]]
    return s


def test_a_click_waits_for_the_poses_its_click_latency_says():
    """The re-run takes the live node's click_latency: a click stamped 5.1 s joins the
    update of 5.25 s with no wait, the one of 5.5 s with the default 0.2 s."""
    from teleop_sessions.evaluation import replay_intent
    s = _driving_at_a_with_a_click_on_c(5.12)
    runs = {latency: replay_intent(s, Variant('e', path_model='euclidean',
                                              click_latency=latency, click_update=False))
            for latency in (0.0, None)}
    for latency, first in ((0.0, 5.25), (None, 5.5)):
        run = runs[latency]
        c = run.beliefs[:, 2]
        rose = run.times[1:][np.diff(c) > 0.05]
        assert rose[0] == pytest.approx(first), latency
    with pytest.raises(ValueError, match='click_latency'):
        Variant.parse('x:click_latency=6')


def test_a_click_as_an_update_of_its_own_is_re_run_and_left_out_of_the_metrics(tmp_path):
    """With click_update (the default; false in the session's parameter files makes a
    click wait) the re-run has the click's own update at its stamp; the metrics count only
    the updates at the poses."""
    from teleop_sessions import metrics
    from teleop_sessions.evaluation import intent_metrics, replay_intent
    # Recorded after poses stamped later: the re-run puts it in its place all the same.
    s = _driving_at_a_with_a_click_on_c(5.3)
    own = replay_intent(s, Variant.parse('e:profile=progress,path_model=euclidean,'
                                         'click_update=1'))
    plain = replay_intent(s, Variant('e', 'progress', 'euclidean', click_latency=0.0,
                                     click_update=False))
    assert own.clicks.tolist().count(True) == 1
    k = int(np.flatnonzero(own.clicks)[0])
    assert own.times[k] == 5.1 and own.estimates[k] == 2 and own.estimates[k - 1] == 0
    segs = [metrics.Segment(0.0, 8.0, 0)]
    assert intent_metrics(own, segs)['updates'] == intent_metrics(plain, segs)['updates'] \
        == len(own.times) - 1
    (tmp_path / 'f.yaml').write_text(
        'intent_filter:\n  ros__parameters:\n    click_update: false\n')
    live = live_variant(Session(str(tmp_path), {'intent_profile': 'boir',
                                                'params_files': ['f.yaml']}, None))
    assert not live.click_update and live.latency == 0.2
    assert 'clicks joining the first update 0.2 s after them' in live.describe()


def test_a_variant_can_thin_the_recorded_poses_to_a_localisers_rate():
    from teleop_sessions.evaluation import replay_intent
    s = _driving_at_a_with_a_click_on_c(5.12)
    full = replay_intent(s, Variant('e', path_model='euclidean')).at_poses()
    thin = replay_intent(s, Variant.parse('e:path_model=euclidean,pose_rate=5')).at_poses()
    # 20 Hz poses, 4 Hz updates: every 0.25 s; at 5 Hz only every fourth pose is read, so
    # an update falls due at the first of those at or after its due time.
    np.testing.assert_allclose(np.diff(full.times), 0.25)
    assert np.all(np.isclose(np.round(thin.times / 0.2) * 0.2, thin.times))
    assert set(np.round(np.diff(thin.times), 6)) <= {0.2, 0.4}
    assert thin.estimates[-1] == full.estimates[-1] == 2       # the click on C holds
    assert Variant.parse('e:pose_rate=5').describe().endswith('poses at 5 Hz at most')
    for bad in ('0', '-1', 'nan'):
        with pytest.raises(ValueError, match='pose_rate must be positive'):
            Variant.parse(f'x:pose_rate={bad}')


def test_localisation_error_independent_and_drifting():
    session = Session('/sessions/s1a-novice-s3', {}, None)
    times = np.arange(0.0, 2000.0, 0.05)
    white = Variant.parse('w:profile=progress,pose_noise=0.1,yaw_noise=0.05').noise(session)
    errors = np.array([white(1.0, 2.0, 0.5, t) for t in times]) - (1.0, 2.0, 0.5)
    assert errors.std(axis=0) == pytest.approx((0.1, 0.1, 0.05), rel=0.05)
    # Independent from one pose to the next.
    assert abs(np.corrcoef(errors[:-1, 0], errors[1:, 0])[0, 1]) < 0.05
    # Drawn from the session's name: a re-run repeats it, another session differs.
    again = Variant.parse('w:profile=progress,pose_noise=0.1,yaw_noise=0.05').noise(session)
    assert again(1.0, 2.0, 0.5, 0.0) == pytest.approx(tuple(errors[0] + (1.0, 2.0, 0.5)))
    other = Variant.parse('w:profile=progress,pose_noise=0.1').noise(
        Session('/sessions/s1a-novice-s4', {}, None))
    assert other(1.0, 2.0, 0.5, 0.0)[0] != pytest.approx(errors[0, 0] + 1.0)
    drifting = Variant.parse('d:profile=progress,pose_drift=0.2,drift_time=5').noise(session)
    offsets = np.array([drifting(0.0, 0.0, 0.0, t) for t in times])
    assert offsets[:, :2].std(axis=0) == pytest.approx((0.2, 0.2), rel=0.15)
    assert np.all(offsets[:, 2] == 0.0)
    # Correlated over drift_time: e^-1 of it stays after 5 s, nearly all after one pose.
    lag = int(5.0 / 0.05)
    assert np.corrcoef(offsets[:-lag, 0], offsets[lag:, 0])[0, 1] == pytest.approx(
        math.exp(-1.0), abs=0.1)
    assert np.corrcoef(offsets[:-1, 0], offsets[1:, 0])[0, 1] > 0.98
    assert Variant.parse('n:profile=progress').noise(session) is None
    with pytest.raises(ValueError, match='drift_time'):
        Variant.parse('d:profile=progress,pose_drift=0.2,drift_time=0').params()
