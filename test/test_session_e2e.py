"""The main job end to end: a short accelerated session through run_session.sh (S1B's task
with a click at the change of goal), the bag read back with rosbags, the summary against
evaluate.sh, replay determinism, live beliefs reproduced offline, clicks included, and the
intent table written from it."""
import json
import os
import re
import subprocess

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores

from ros_harness import WORKSPACE

SCRIPTS = os.path.join(WORKSPACE, 'scripts')
SCENARIO = os.path.join(WORKSPACE, 'test', 'scenarios', 'change_with_click.yaml')
RATES = {'/clock': 100, '/pose': 20, '/odom': 50, '/scan': 10, '/camera/camera_info': 10,
         '/camera/image_raw/compressed': 10, '/intent/belief': 4, '/expert/cmd_vel': 10,
         '/nav/cmd_vel': 10, '/teleop/cmd_vel': 20, '/mi/error': 5}
ONCE = ('/map', '/intent/goals', '/intent/goal_names', '/mi/loa', '/sim/collisions',
        '/clicked_point')


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    out = tmp_path_factory.mktemp('sessions')
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario', SCENARIO,
                          '--profile', 'expert', '--seed', '3', '--rtf', '5', '--out', str(out),
                          '--name', 'e2e'], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return os.path.join(str(out), 'e2e'), run.stdout


def test_bag_opens_with_rosbags_with_every_topic_at_a_plausible_count(session):
    path, _ = session
    with Reader(path) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        duration = reader.duration * 1e-9
        typestore = get_typestore(Stores.ROS2_JAZZY)
        first_image = next(raw for c, _, raw in reader.messages()
                           if c.topic == '/camera/image_raw/compressed')
        image = typestore.deserialize_cdr(first_image, 'sensor_msgs/msg/CompressedImage')
    assert 20 < duration < 60
    assert '/camera/image_raw' not in counts            # raw frames are not recorded
    for topic, rate in RATES.items():
        assert counts[topic] == pytest.approx(rate * duration, rel=0.35), topic
    for topic in ONCE:
        assert counts[topic] >= 1, topic
    assert counts['/operator/true_goal'] == 2           # B, then A
    assert 'jpeg' in image.format and len(image.data) > 1000


def test_every_message_keeps_the_time_it_was_sent(session):
    """The publish time of each message is its DDS source timestamp (as rosbag2 records
    it): the wall clock when it was sent, not the simulated time it was logged at."""
    import glob
    import time
    from mcap.reader import make_reader
    path, _ = session
    sent, logged = {}, {}
    for name in sorted(glob.glob(os.path.join(path, '*.mcap'))):
        with open(name, 'rb') as handle:
            for _, channel, message in make_reader(handle).iter_messages(
                    topics=['/pose', '/mi/loa', '/cmd_vel']):
                sent.setdefault(channel.topic, []).append(message.publish_time)
                logged.setdefault(channel.topic, []).append(message.log_time)
    now = time.time_ns()
    for topic, times in sent.items():
        times = np.array(times)
        assert ((now - 3600e9 < times) & (times < now)).all(), topic
        assert not np.isin(times, logged[topic]).any(), topic
    # One publisher sends its poses in order; a reliable topic is delivered in order too.
    assert (np.diff(sent['/pose']) > 0).all() and (np.diff(sent['/cmd_vel']) >= 0).all()


def test_the_operator_drives_from_the_first_command(session):
    """Simulated time starts only once every node's endpoints are matched: the mixer
    forwards the operator's first command (before, in 3 of 105 recorded trials, 7-11 s of
    an operator's commands were lost while the mixer had not matched its publisher)."""
    path, _ = session
    typestore = get_typestore(Stores.ROS2_JAZZY)
    first, now = {}, 0.0
    with Reader(path) as reader:
        conns = [c for c in reader.connections
                 if c.topic in ('/clock', '/teleop/cmd_vel', '/cmd_vel')]
        for connection, _, raw in reader.messages(connections=conns):
            msg = typestore.deserialize_cdr(raw, connection.msgtype)
            if connection.topic == '/clock':
                now = msg.clock.sec + msg.clock.nanosec * 1e-9
            elif msg.linear.x != 0.0:
                first.setdefault(connection.topic, now)
            if len(first) == 2:
                break
    assert first['/cmd_vel'] - first['/teleop/cmd_vel'] <= 0.2, first


def test_summary_matches_evaluate_sh(session, tmp_path):
    path, stdout = session
    out = subprocess.run([os.path.join(SCRIPTS, 'evaluate.sh'), path, '--out', str(tmp_path),
                          '--no-plots', '--mi-variant', 'eager:controller=threshold,'
                          'threshold=0.0', '--mi-variant', 'never:controller=threshold,'
                          'threshold=0.1'], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    with open(tmp_path / 'e2e' / 'evaluation.json', encoding='utf-8') as handle:
        report = json.load(handle)
    live = report['intent']['live']
    printed = re.search(r'intent live\s+accuracy ([\d.]+) %, delays (.*), log-loss ([\d.]+)',
                        stdout)
    assert printed, stdout[-2000:]
    assert float(printed.group(1)) == pytest.approx(live['accuracy'], abs=0.05)
    assert float(printed.group(3)) == pytest.approx(live['log_loss'], abs=5e-4)
    delays = [float(d) for d in re.findall(r' ([\d.]+) s', printed.group(2))]
    assert delays == [float(f"{s['delay']:.1f}") for s in live['segments']]
    mi = re.search(r'MI: (\d+) robot-initiated and (\d+) operator switches, (\d+) false'
                   r'(?: \(at ([\d., ]+) s\))?, (\d+) collisions', stdout)
    expected = [report['mi'][k] for k in ('robot_switches', 'operator_switches',
                                          'false_switches', 'collisions')]
    assert [int(v) for v in mi.group(1, 2, 3, 5)] == expected
    # The false switches' times are printed as the report has them.
    printed_at = [float(t) for t in mi.group(4).split(', ')] if mi.group(4) else []
    assert printed_at == [round(t, 1) for t in report['mi']['false_switch_times']]
    # MI variants re-run open loop: a threshold of 0 switches, one of 0.1 (the error's
    # ceiling) never does.
    variants = report['mi']['variants']
    assert variants['eager']['switches'] and variants['never']['switches'] == []
    assert os.path.exists(os.path.join(path, 'belief.png'))
    assert os.path.exists(os.path.join(path, 'mi.png'))


def test_a_truth_file_scores_a_session_as_its_recorded_truth_does(session, tmp_path, capsys):
    # In process (evaluate.sh runs this main; the tests above run the script itself).
    from teleop_sessions import evaluate_cli
    from teleop_sessions.session_data import load_session
    path, _ = session
    s = load_session(path)
    names = s.goal_sets[0][1]
    truth = tmp_path / 'truth.yaml'
    truth.write_text(''.join(f'- {{t: {t - s.start}, goal: {names[g]}}}\n' for t, g in s.truth))

    def evaluate(*extra):
        return evaluate_cli.main([path, '--out', str(tmp_path / str(len(extra))),
                                  '--no-plots', *extra])
    assert evaluate() == 0 and evaluate('--truth', str(truth)) == 0, capsys.readouterr().err
    reports = [json.loads((tmp_path / str(k) / 'e2e' / 'evaluation.json').read_text())
               for k in (0, 2)]
    assert reports[1]['truth_file'] == str(truth)
    for name in ('live', 'boir'):
        assert reports[1]['intent'][name]['accuracy'] == reports[0]['intent'][name]['accuracy']
    # Another truth gives another score; a goal the session does not have is refused.
    truth.write_text(f'- {{t: 0.0, goal: {names[2]}}}\n')
    assert evaluate('--truth', str(truth)) == 0
    report = json.loads((tmp_path / '2' / 'e2e' / 'evaluation.json').read_text())
    assert report['intent']['live']['accuracy'] < reports[0]['intent']['live']['accuracy']
    truth.write_text('- {t: 0.0, goal: Z}\n')
    capsys.readouterr()
    assert evaluate('--truth', str(truth)) == 2
    assert "entry 0: no goal 'Z' in this session" in capsys.readouterr().err


def test_evaluation_is_deterministic_and_reproduces_the_live_beliefs(session, tmp_path):
    path, _ = session
    reports = []
    for k in range(2):
        subprocess.run([os.path.join(SCRIPTS, 'evaluate.sh'), path, '--out',
                        str(tmp_path / str(k)), '--no-plots'], check=True, timeout=300,
                       capture_output=True)
        with open(tmp_path / str(k) / 'e2e' / 'evaluation.json', 'rb') as handle:
            reports.append(handle.read())
    assert reports[0] == reports[1]
    match = json.loads(reports[0])['live_vs_offline']
    # The MI re-run through the node's sampling loop: the same samples and switches, and
    # the raw error (the inputs) of nearly every sample: the inputs in the order they were
    # sent, as the node takes them, so only one sent before an odometry message that
    # reached the node after it gives another value. A decision also carries the EMA's
    # memory of every error before it.
    mi = json.loads(reports[0])['mi']['offline']['against_live']
    assert abs(mi['offline_samples_while_live'] - mi['live_samples']) <= 2
    assert mi['live_samples'] <= mi['offline_samples'] <= mi['live_samples'] + 10
    assert mi['offline_switches'] == mi['live_switches']
    assert mi['equal_errors'] >= 0.9 * mi['live_samples'] > 0
    assert mi['equal_decisions'] >= 0.8 * mi['live_decisions'] > 0
    # The recorder stops first: the filter's last update or two may not be in the bag.
    assert 60 < match['live_updates'] <= match['offline_updates'] <= match['live_updates'] + 2
    assert match['max_abs_difference'] < 1e-6
    # The goal the node named (/intent/goal, the tie rule's choice) at every update but
    # perhaps one logged after the next belief.
    assert match['equal_estimates'] >= match['matched_updates'] - 1


def test_offline_filter_reproduces_every_live_update(session):
    from teleop_sessions.evaluation import replay_intent, Variant
    from teleop_sessions.session_data import load_session
    path, _ = session
    s = load_session(path)
    assert s.info['intent_profile'] == 'progress'
    assert [kind for kind, _, _ in s.events].count('click') == 1
    run = replay_intent(s, Variant('progress', profile='progress'))
    live = np.array([b for _, b in s.live_beliefs])
    assert len(live) <= len(run.beliefs) <= len(live) + 2
    np.testing.assert_allclose(run.beliefs[:len(live)], live, atol=1e-6)
    # The click counted: after it, the belief in A rose above every other goal's.
    t_click = next(payload[2] for kind, _, payload in s.events if kind == 'click')
    after = run.times > t_click + 0.5
    assert np.argmax(run.beliefs[after][0]) == 0
    # And a different configuration does not match (the comparison can fail).
    for other in (Variant('boir'), Variant('x', profile='progress', overrides=(('delta', 0.2),))):
        assert np.abs(replay_intent(s, other).beliefs[:len(live)] - live).max() > 1e-3


def test_localisation_noise_is_repeatable_and_grows_with_its_size(session):
    from teleop_sessions.evaluation import replay_intent, Variant
    from teleop_sessions.session_data import load_session
    s = load_session(session[0])
    clean = replay_intent(s, Variant('progress', profile='progress')).beliefs
    runs = {}
    for sigma in (0.02, 0.2):
        text = f'noisy:profile=progress,pose_noise={sigma},yaw_noise={sigma / 2}'
        runs[sigma] = replay_intent(s, Variant.parse(text)).beliefs
        again = replay_intent(s, Variant.parse(text)).beliefs
        assert np.array_equal(runs[sigma], again)
        assert runs[sigma].shape == clean.shape
    gaps = [np.abs(runs[sigma] - clean).mean() for sigma in (0.02, 0.2)]
    assert 0 < gaps[0] < gaps[1]
    with pytest.raises(ValueError, match='pose_noise'):
        Variant.parse('x:pose_noise=-0.1').params()


def test_ablation_script_tabulates_the_recorded_session_as_the_evaluator_scores_it(
        session, tmp_path, monkeypatch, capsys):
    path, _ = session
    out = subprocess.run([os.path.join(SCRIPTS, 'evaluate.sh'), path, '--out',
                          str(tmp_path / 'eval'), '--no-plots'], capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    with open(tmp_path / 'eval' / 'e2e' / 'evaluation.json', encoding='utf-8') as handle:
        intent = json.load(handle)['intent']
    # The same bag as a held-out trial (seed 3) and, in a second folder, a tuning trial.
    trials, more = tmp_path / 'trials', tmp_path / 'more'
    trials.mkdir()
    more.mkdir()
    os.symlink(path, trials / 's1b-expert-s3')
    os.symlink(path, more / 's1b-expert-s1')
    config = tmp_path / 'ablation.yaml'
    config.write_text('variants:\n  - {label: the default, variant: "profile=progress"}\n'
                      '  - {label: the original, variant: "profile=boir"}\n')
    table = tmp_path / 'ablation.md'
    run = subprocess.run([os.path.join(SCRIPTS, 'intent_ablation.sh'), '--sessions',
                          str(trials), str(more), '--config', str(config), '--out',
                          str(table), '--workers', '1'], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = {line.split(' | ')[0]: line.split(' | ')[1:]
            for line in table.read_text().splitlines() if line.startswith('| ')}
    default, original = rows['| **the default**'], rows['| the original']
    for row, name in ((default, 'progress'), (original, 'boir')):
        m = intent[name]
        # tuning, held-out, S1B, delay, log-loss
        assert row[:5] == [f"{m['accuracy']:.1f}"] * 3 + [f"{m['mean_delay']:.2f}",
                                                          f"{m['log_loss']:.3f}"], (name, row)
    assert default[4] != original[4]
    # A file naming an unknown constant is refused before any re-run, naming it.
    config.write_text('variants:\n  - {label: x, variant: "profile=progress,betta=2"}\n')
    bad = subprocess.run([os.path.join(SCRIPTS, 'intent_ablation.sh'), '--sessions',
                          str(trials), '--config', str(config)], capture_output=True,
                         text=True, timeout=300)
    assert bad.returncode == 2 and 'betta' in bad.stderr and 'variants[0]' in bad.stderr
    # A trial in two of the folders would be counted twice: refused, naming it.
    os.symlink(path, more / 's1b-expert-s3')
    twice = subprocess.run([os.path.join(SCRIPTS, 'intent_ablation.sh'), '--sessions',
                            str(trials), str(more)], capture_output=True, text=True,
                           timeout=300)
    assert twice.returncode == 2 and 's1b-expert-s3 is in both' in twice.stderr
    os.unlink(more / 's1b-expert-s3')
    # The grid search on the tuning trial says where the default stands in it. In process,
    # on a part of the grid round the defaults (the whole grid takes 40 s on this one trial;
    # test_reproduce_cli.py checks that it holds every profile's default).
    from teleop_sessions import ablation, reproduce
    monkeypatch.setattr(reproduce, 'SEARCH', {
        'boir': {'w_phi': (0.3, 0.6), 'w_l': (0.4, 1.6), 'delta': (0.2,)},
        'progress': {'beta': (1.0, 2.0, 3.0), 'delta': (0.02, 0.05)}})
    config.write_text('variants:\n  - {label: the default, variant: "profile=progress"}\n')
    assert ablation.main(['--sessions', str(trials), str(more), '--config', str(config),
                          '--grid', '--workers', '2']) == 0
    grid = capsys.readouterr().out
    said = re.search(r'Grid search over (\d+) configurations on the 1 tuning trials: the '
                     r'default scores ([\d.]+) %, (\d+) configurations above it', grid)
    assert said, grid[-2000:]
    assert int(said[1]) == 10 and said[2] == f"{intent['progress']['accuracy']:.2f}"
    five = [float(x) for x in re.findall(r'^- ([\d.]+) %: profile ', grid, re.M)]
    assert len(five) == 5 and five == sorted(five, reverse=True)
    above = int(said[3])
    assert all(x >= float(said[2]) for x in five[:above]), (above, five)
    assert all(x <= float(said[2]) for x in five[above:]), (above, five)
    alone = subprocess.run([os.path.join(SCRIPTS, 'intent_ablation.sh'), '--sessions',
                            str(trials), '--config', str(config), '--grid'],
                           capture_output=True, text=True, timeout=300)
    assert alone.returncode == 2 and '--grid needs tuning trials' in alone.stderr


def test_the_report_says_how_long_the_change_of_goal_waited_for_its_click(session):
    from teleop_sessions.evaluation import evaluate
    from teleop_sessions.session_data import load_session
    path, _ = session
    s = load_session(path)
    report, _, segs = evaluate(s)
    wait = report['intent_click_wait']
    changed = segs[1].start                      # the operator's change of goal, to A
    clicked = next(payload[2] for kind, _, payload in s.events if kind == 'click')
    assert wait['changes_with_a_click'] == 1
    assert wait['seconds'] == pytest.approx(clicked - changed, abs=1e-6)
    assert 0.0 < wait['seconds'] < 5.0           # the expert clicks once it reacts
    scored = segs[-1].end - segs[0].start
    assert wait['share'] == pytest.approx(100.0 * wait['seconds'] / scored)


def test_the_intent_table_rows_are_the_evaluators_figures_and_the_bound_its_click_wait(
        session, tmp_path):
    import yaml
    from teleop_sessions import reproduce
    from teleop_sessions.evaluation import evaluate, Variant
    from teleop_sessions.session_data import load_session
    path, _ = session
    # The recorded session as two held-out S3B trials and one tuning trial, which the
    # table leaves out.
    trials, results = tmp_path / 'trials', tmp_path / 'results'
    results.mkdir()
    for name in ('s3b-expert-s3', 's3b-expert-s4', 's3b-expert-s1'):
        trial = trials / name
        trial.mkdir(parents=True)
        for entry in os.listdir(path):
            if entry != 'session.yaml':
                os.symlink(os.path.join(path, entry), trial / entry)
        with open(os.path.join(path, 'session.yaml'), encoding='utf-8') as handle:
            info = yaml.safe_load(handle)
        (trial / 'session.yaml').write_text(yaml.safe_dump({**info, 'scenario': 's3b'}))
    best = Variant('best', 'progress', rate=1.0)
    reproduce.intent_table(str(trials), sorted(os.listdir(trials)), best,
                           ([(80.0, best.describe())], {}), str(results), 1)
    report, _, _ = evaluate(load_session(path), [Variant('progress', profile='progress'),
                                                 Variant('boir'), best])
    text = (results / 'intent_table.md').read_text()
    rows = [line.split(' | ') for line in text.splitlines() if line.startswith('| S3B |')]
    assert len(rows) == 2, text
    # accuracy and delay of boir, progress and best (two copies of one trial: SD 0)
    cells = [f"{report['intent'][k]['accuracy']:.1f} ± 0.0" if n == 0 else
             f"{report['intent'][k]['mean_delay']:.2f} ± 0.00"
             for k in ('boir', 'progress', 'best') for n in (0, 1)]
    assert rows[0][4:10] == cells, rows[0]
    assert rows[0][6:8] != rows[0][8:10], rows[0]
    share = report['intent_click_wait']['share']
    assert rows[1][-1] == f'{share:.2f} ± 0.00 |'
    assert rows[1][7] == '2/2'                 # live = offline, both held-out trials
    assert f'waiting for the clicks bounds it at {100 - share:.1f} %' in text
    assert (results / 'intent_accuracy.png').stat().st_size > 0


def test_the_evaluation_benchmark_times_the_recorded_session(session, tmp_path):
    """scripts/bench_eval.sh on a given session: a row with every figure, the messages it
    reads counted as rosbags counts the evaluation's topics; a folder that is not a
    session is refused, named, before anything is recorded or timed."""
    from teleop_sessions.session_data import NEEDED
    path, _ = session
    run = subprocess.run([os.path.join(SCRIPTS, 'bench_eval.sh'), path, '--repeats', '1'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    rows = [line for line in run.stdout.splitlines() if line.startswith('| e2e |')]
    assert len(rows) == 1, run.stdout
    cells = [c.strip() for c in rows[0].strip('|').split('|')]
    assert len(cells) == 12 and all(cells), cells
    with Reader(path) as reader:
        expected = sum(c.msgcount for c in reader.connections if c.topic in NEEDED)
    assert int(cells[2]) == expected
    assert cells[8].endswith('x') and float(cells[8][:-1]) > 1
    bad = subprocess.run([os.path.join(SCRIPTS, 'bench_eval.sh'), str(tmp_path), '--repeats',
                          '1'], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and f'{tmp_path} is not a recorded session' in bad.stderr
    assert '[bench_eval] recording' not in bad.stderr
