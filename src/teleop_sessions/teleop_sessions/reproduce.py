"""Reproduce the thesis' experiment table (scripts/reproduce_thesis_table.sh).

Runs every trial of SPEC section 5 through scripts/run_session.sh - the intent scenarios
(3 operator profiles x 5 seeds per row) and the MI scenarios for the three controllers -
in parallel over the machine's cores, each worker on its own ROS_DOMAIN_ID, then evaluates
the bags offline: the original parameters (boir), the best configuration found by a grid
search on seeds 1-2, and a Euclidean-distance baseline, with paired Wilcoxon tests. Writes
docs/results/intent_table.md, the ablation of the default (intent_ablation.md),
docs/results/mi_table.md and their plots. With --scenarios it records the intent trials of
other scenarios instead, for python -m teleop_sessions.ablation to score.
"""
import argparse
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
import itertools
import json
import os
import subprocess
import sys
import time

import numpy as np

from teleop_common.cli import positive

from . import ablation
from .evaluation import evaluate, intent_scores, mi_agreement, mi_metrics, replay_mi, Variant
from .metrics import wilcoxon_text
from .plots import bars
from .session_data import load_session

PROFILES = ('expert', 'novice', 'distracted')
# SPEC section 5: the thesis' results (humans, Gazebo): accuracy (%), delay (s), mean +- SD.
THESIS = {
    's1a': ('drive to B', (100.0, 0.0), None),
    's1b': ('head for B, change to A part way', (83.97, 3.51), (3.20, 0.68)),
    's2': ('drive to C around obstacles', (83.25, 7.12), (4.47, 2.07)),
    's3a': ('A then B then C, no clicks', (64.31, 1.67), (36.47, 1.41)),
    's3b': ('A, B, C, click at each change', (93.71, 1.97), (8.33, 2.29)),
    's4a': ('between two random goals, no clicks', (72.23, 15.41), (11.60, 9.23)),
    's4b': ('same with clicks', (90.49, 9.2), (4.27, 4.17)),
}
MI_SCENARIOS = {
    'm1_operator_distraction': {'loa': 1},
    'm2_laser_degradation': {'loa': 2},
    'm3_conflict_for_control': {'loa': 1},
}
CONTROLLERS = ('threshold', 'fuzzy', 'fuzzy_intent')
TARGETS = ('fixed', 'intent')
# The grid searched on the seeds 1-2 trials, per profile: the original's constants, and
# the progress profile's (angle weight, 0 for none; progress per metre; a turn's spreading
# of the belief, 0 for none; transition; a weak length term; proximity near a goal; how
# goals the belief cannot tell apart are named, and whether a turn names them afresh).
SEARCH = {
    'boir': {
        'w_phi': (0.3, 0.6, 1.0),
        'w_l': (0.2, 0.4, 0.8, 1.6),
        'delta': (0.05, 0.2, 0.35),
        'l_norm_auto': (False, True),
    },
    'progress': {
        'w_phi': (0.0, 0.6, 1.2),
        'beta': (1.0, 2.0, 3.0),
        'turn_scale': (0.0, 0.6),
        'delta': (0.02, 0.05, 0.1),
        'w_l': (0.0, 4.0),
        'near_radius': (3.0,),
        'near_weight': (0.0, 1.0),
        'tie_margin': (0.0, 0.1, 0.2),
        'tie_break': ('nearest', 'original'),
        'turn_releases': (False, True),
    },
}


def trials(seeds, mi_seeds, scenarios=tuple(THESIS)):
    """The trials to record: every profile on every seed of each intent scenario (names
    in config/scenarios or YAML paths), then the MI cells."""
    out = []
    for scenario in scenarios:
        label = os.path.splitext(os.path.basename(scenario))[0]
        for profile, seed in itertools.product(PROFILES, seeds):
            out.append({'name': f'{label}-{profile}-s{seed}', 'scenario': scenario,
                        'profile': profile, 'seed': seed, 'mi': 'off', 'loa': 1})
    for scenario, opts in MI_SCENARIOS.items():
        for controller, target, profile, seed in itertools.product(CONTROLLERS, TARGETS,
                                                                   PROFILES, mi_seeds):
            out.append({'name': f'{scenario}-{controller}-{target}-{profile}-s{seed}',
                        'scenario': scenario, 'profile': profile, 'seed': seed,
                        'mi': controller, 'target': target, 'loa': opts['loa']})
    return out


def run_trial(root, out_dir, trial, domain, rtf):
    """One session via run_session.sh; returns (trial name, ok, wall seconds)."""
    start = time.monotonic()
    args = [os.path.join(root, 'scripts', 'run_session.sh'), '--scenario', trial['scenario'],
            '--profile', trial['profile'], '--seed', str(trial['seed']), '--mi', trial['mi'],
            '--loa', str(trial['loa']), '--rtf', str(rtf), '--camera', 'off', '--name',
            trial['name'], '--out', out_dir, '--no-eval', '--timeout', '900']
    if trial.get('target'):
        args += ['--target', trial['target']]
    if trial.get('params'):
        args += ['--params', trial['params']]
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain)}
    log = os.path.join(out_dir, trial['name'] + '.run.log')
    with open(log, 'w', encoding='utf-8') as handle:
        result = subprocess.run(args, stdout=handle, stderr=subprocess.STDOUT, env=env)
    return trial['name'], result.returncode == 0, time.monotonic() - start


def run_all(root, out_dir, todo, workers, base_domain, rtf):
    done, failed = 0, []
    started = time.monotonic()
    domains = iter(range(base_domain, base_domain + 1000))
    free = [next(domains) for _ in range(workers)]
    with ThreadPoolExecutor(workers) as pool:
        futures = {}
        pending = list(todo)
        while pending or futures:
            while pending and free:
                trial = pending.pop(0)
                domain = free.pop()
                futures[pool.submit(run_trial, root, out_dir, trial, domain, rtf)] = domain
            finished = next(iter(f for f in list(futures) if f.done()), None)
            if finished is None:
                time.sleep(0.2)
                continue
            free.append(futures.pop(finished))
            name, ok, wall = finished.result()
            done += 1
            if not ok:
                failed.append(name)
            elapsed = time.monotonic() - started
            eta = elapsed / done * (len(todo) - done)
            print(f'[{done}/{len(todo)}] {name}: {"ok" if ok else "FAILED"} in {wall:.0f} s; '
                  f'{elapsed / 60:.1f} min so far, about {eta / 60:.1f} min to go', flush=True)
    return failed


def _progress(items, total, what, stream=None):
    """Yield ``items``, printing how far along and how long to go at every tenth (to
    ``stream``, standard output by default)."""
    started = time.monotonic()
    step = max(1, round(total / 10))
    for done, item in enumerate(items, 1):
        if done % step == 0 or done == total:
            eta = (time.monotonic() - started) / done * (total - done)
            print(f'  {what}: {done}/{total}, about {eta / 60:.1f} min to go', flush=True,
                  file=stream or sys.stdout)
        yield item


def _session_paths(out_dir, names):
    return [os.path.join(out_dir, n) for n in names
            if os.path.exists(os.path.join(out_dir, n, 'metadata.yaml'))]


def _accuracies(args):
    """Accuracy of each variant on one session (a worker loads and plans it once)."""
    path, variants = args
    return [m['accuracy'] for m in intent_scores(load_session(path), variants)]


def search_variants():
    """Every configuration of the grid, per profile."""
    out = []
    for profile, grid in SEARCH.items():
        for values in itertools.product(*grid.values()):
            combo = dict(zip(grid, values))
            out.append(Variant('search', profile=profile,
                               overrides=tuple((k, v) for k, v in combo.items()
                                               if k != 'l_norm_auto'),
                               l_norm_auto=combo.get('l_norm_auto', False)))
    return out


def grid_scores(paths, workers, stream=None):
    """Every configuration of the grid and its mean accuracy over ``paths`` (progress to
    ``stream``, standard output by default)."""
    variants = search_variants()
    # With fewer trials than workers each trial's configurations are split between them,
    # so that every worker searches (each part loads and plans its trial once).
    parts = max(1, -(-workers // max(1, len(paths))))
    size = -(-len(variants) // parts)
    parts = -(-len(variants) // size)
    tasks = [(p, variants[i:i + size]) for p in paths for i in range(0, len(variants), size)]
    what = 'tuning trials searched' if parts == 1 else \
        f'tuning trials searched (in {parts} parts each)'
    with ProcessPoolExecutor(workers) as pool:
        done = list(_progress(pool.map(_accuracies, tasks), len(tasks), what, stream))
    per_trial = [sum(done[k:k + parts], []) for k in range(0, len(done), parts)]
    return variants, np.array(per_trial).mean(axis=0)


def grid_search(paths, workers):
    """The configuration with the best mean accuracy over ``paths``, its score, the best
    five (score, description) and the best of each profile."""
    variants, scores = grid_scores(paths, workers)
    best = int(np.argmax(scores))
    ranked = sorted(zip(scores, [v.describe() for v in variants]), reverse=True)
    per_profile = {}
    for score, variant in zip(scores, variants):
        if score > per_profile.get(variant.profile, (-1.0,))[0]:
            per_profile[variant.profile] = (float(score), variant.describe())
    return variants[best], float(scores[best]), ranked[:5], per_profile


def _ms(values, digits=1):
    values = [v for v in values if v is not None]
    if not values:
        return '-'
    sd = np.std(values, ddof=1) if len(values) > 1 else 0.0
    return f'{np.mean(values):.{digits}f} ± {sd:.{digits}f}'


def _evaluated(args):
    path, variants = args
    session = load_session(path)
    report, _, _ = evaluate(session, variants)
    return session.info['scenario'], report


def _targets(means, thesis, waits):
    """The issue's targets on the held-out trials, as lines of text (``waits``: the mean
    share of the time a scenario's changes of goal wait for their click)."""
    hard = ('s2', 's4a', 's4b')
    out = []
    if all(s in means for s in hard):
        acc = {k: np.mean([means[s][k][0] for s in hard]) for k in ('boir', 'progress')}
        delay = {k: np.mean([means[s][k][1] for s in hard]) for k in ('boir', 'progress')}
        out.append(f'- S2, S4A, S4B: progress {acc["progress"]:.1f} % against boir '
                   f'{acc["boir"]:.1f} % ({acc["progress"] - acc["boir"]:+.1f} points; target '
                   f'+10), mean delay {delay["progress"]:.2f} s against {delay["boir"]:.2f} s '
                   f'(target at most half)')
    for s in ('s1b', 's3a', 's3b'):
        if s in means:
            bound = waits.get(s)
            out.append(f'- {s.upper()}: progress {means[s]["progress"][0]:.1f} % against the '
                       f'thesis {thesis[s][1][0]:.1f} % (target +5)' + (
                           '' if bound is None else
                           f'; waiting for the clicks bounds it at {100 - bound:.1f} %'))
    worse = [s.upper() for s in means if means[s]['progress'][0] < means[s]['boir'][0]]
    out.append('- rows where progress is below boir: ' + (', '.join(worse) or 'none'))
    return out


def intent_table(out_dir, names, best, search, results_dir, workers):
    """The intent table on the held-out trials (seeds 3 and up) of ``names``."""
    top, per_profile = search
    default = Variant('progress', profile='progress')
    fast = Variant('progress_20hz', profile='progress', rate=20.0)
    variants = (default, Variant('boir'), best, Variant('euclidean', path_model='euclidean'),
                fast)
    rows, lines, plot_rows = {}, [], []
    paths = [p for p in _session_paths(out_dir, names) if _seed(p) > 2]
    with ProcessPoolExecutor(workers) as pool:
        for scenario, report in _progress(pool.map(_evaluated, [(p, variants) for p in paths]),
                                          len(paths), 'held-out trials evaluated'):
            rows.setdefault(scenario, []).append(report)
    lines += ['# Intent recognition: this project against the thesis', '',
              'Each row: the held-out trials (seeds 3-5: 3 simulated operator profiles x 3 '
              'seeds), mean ± SD; every parameter below was chosen on the seeds 1-2 trials '
              'only. The thesis column is the human-operator result in Gazebo (SPEC '
              'section 5); the others re-run the filter offline on the same recorded '
              'sessions:', '',
              f'- **progress** (the default): {default.describe()}: the goal the operator '
              'makes progress toward (no angle or length term), a turn spreading the belief '
              'and naming tied goals afresh, rates per 0.25 s, path lengths interpolated '
              'between cells;',
              '- **boir**: the original code\'s parameters (w_phi 0.6, w_L 0.4, L_norm 25 m, '
              'Delta 0.2, 4 Hz), geodesic path lengths;',
              f'- **best**: the best configuration of the grid search on the seeds 1-2 trials '
              f'({best.describe()});',
              '- **euclidean**: boir with straight-line distances instead of path lengths.',
              '', 'Delay: mean recognition delay per segment (s). p: paired Wilcoxon '
              'signed-rank test on the per-trial accuracy against boir.', '',
              '| scenario | task | thesis acc. (%) | thesis delay (s) | boir acc. (%) | '
              'boir delay (s) | progress acc. (%) | progress delay (s) | best acc. (%) | '
              'best delay (s) | euclid. acc. (%) | euclid. delay (s) | p progress | p best |',
              '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    means, wait_of, extra = {}, {}, []
    for scenario, (task, acc, delay) in THESIS.items():
        reports = rows.get(scenario, [])
        if not reports:
            continue
        get = {v.name: [r['intent'][v.name] for r in reports] for v in variants}
        acc_of = {k: [x['accuracy'] for x in v] for k, v in get.items()}
        delay_of = {k: [x['mean_delay'] for x in v] for k, v in get.items()}
        loss_of = {k: [x['log_loss'] for x in v] for k, v in get.items()}
        changes_of = {k: [x['changes_per_min'] for x in v] for k, v in get.items()}
        means[scenario] = {k: (np.mean(acc_of[k]), np.mean(delay_of[k])) for k in acc_of}
        thesis_delay = f'{delay[0]:.2f} ± {delay[1]:.2f}' if delay else '-'
        lines.append(
            f'| {scenario.upper()} | {task} | {acc[0]:.2f} ± {acc[1]:.2f} | {thesis_delay} | '
            f"{_ms(acc_of['boir'])} | {_ms(delay_of['boir'], 2)} | "
            f"{_ms(acc_of['progress'])} | {_ms(delay_of['progress'], 2)} | "
            f"{_ms(acc_of[best.name])} | {_ms(delay_of[best.name], 2)} | "
            f"{_ms(acc_of['euclidean'])} | {_ms(delay_of['euclidean'], 2)} | "
            f"{wilcoxon_text(acc_of['boir'], acc_of['progress'])} | "
            f"{wilcoxon_text(acc_of['boir'], acc_of[best.name])} |")
        checked = [r['live_vs_offline'] for r in reports if 'live_vs_offline' in r]
        live = [c['max_abs_difference'] for c in checked]
        arrived = [c['max_abs_difference_once_clicks_arrived'] for c in checked]
        late = sum(c['clicks_received_late'] > 0 for c in checked)
        waits = [r['intent_click_wait']['share'] for r in reports
                 if r['intent_click_wait']['share'] is not None]
        if waits:
            wait_of[scenario] = np.mean(waits)
        extra.append(f"| {scenario.upper()} | {_ms(loss_of['boir'], 3)} | "
                     f"{_ms(loss_of['progress'], 3)} | {_ms(changes_of['boir'])} | "
                     f"{_ms(changes_of['progress'])} | {_ms(acc_of['progress_20hz'])} | "
                     f"{_ms(delay_of['progress_20hz'], 2)} | "
                     f"{sum(d < 1e-6 for d in live)}/{len(live)} | {late} | "
                     f"{sum(d < 1e-6 for d in arrived)}/{len(arrived)} | "
                     f"{_ms(waits, 2)} |")
        plot_rows.append((scenario.upper(), {
            'thesis': acc, **{k: (np.mean(v), np.std(v)) for k, v in acc_of.items()
                              if k != 'progress_20hz'}}))
    lines += ['', 'Log-loss (mean -log10 P(true goal): lower is better calibrated), how '
              'often the estimate changes (per minute; the true goal changes at most twice '
              'a trial), the default at 20 Hz instead of 4 Hz, and the trials whose live '
              'beliefs the offline re-run reproduces (largest difference below 1e-6), '
              'those with a click the recorder received after the update that should have '
              'taken it, and the trials reproduced once every click had arrived (the live '
              'filter re-runs its updates from a late click\'s stamp when it arrives; the '
              'beliefs it published before that could not know the click), and the share '
              'of the time during which a change of goal waits for its click (the simulated '
              'operators act on a change when they click, so until then nothing in their '
              'driving shows it: 100 minus this share bounds the accuracy of an estimate '
              'that named the old goal until the change):',
              '', '| scenario | boir log-loss | progress log-loss | boir changes/min | '
              'progress changes/min | progress 20 Hz acc. (%) | progress 20 Hz delay (s) | '
              'live = offline | with a late click | live = offline once clicks arrived | '
              'waiting for the click (%) |',
              '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    lines += extra
    lines += ['', 'Against the targets (held-out trials):', ''] + _targets(means, THESIS, wait_of)
    lines += ['', 'Grid search (mean accuracy on the seeds 1-2 trials), best five:', '']
    lines += [f'- {score:.2f} %: {desc}' for score, desc in top]
    lines += ['', 'Best of each profile on the seeds 1-2 trials:', '']
    lines += [f'- {profile}: {score:.2f} % ({desc})'
              for profile, (score, desc) in sorted(per_profile.items())]
    lines += ['', '![accuracy per scenario](intent_accuracy.png)', '']
    with open(os.path.join(results_dir, 'intent_table.md'), 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(lines))
    bars(os.path.join(results_dir, 'intent_accuracy.png'), plot_rows,
         'Intent accuracy per scenario, held-out trials (mean ± SD)', 'accuracy (%)')
    return rows


def _seed(path):
    return int(os.path.basename(path).rsplit('-s', 1)[1])


def _pairs(cells, scenario, target, key, a='fuzzy', b='fuzzy_intent'):
    """Paired values of a metric for two controllers (same profile and seed)."""
    left = {m['_trial']: m[key] for m in cells.get((scenario, a, target), [])}
    right = {m['_trial']: m[key] for m in cells.get((scenario, b, target), [])}
    common = sorted(set(left) & set(right))
    return [left[k] for k in common], [right[k] for k in common]


def mi_table(out_dir, names, results_dir):
    cells = {}
    agreement = []
    for path in _session_paths(out_dir, names):
        session = load_session(path)
        m = mi_metrics(session)
        agreement.append(mi_agreement(session, replay_mi(session, session.info['mi'])))
        m['_trial'] = (session.info['profile'], session.info['seed'])
        key = (session.info['scenario'], session.info['mi'], session.info.get('target'))
        cells.setdefault(key, []).append(m)
    seeds = sorted({m['_trial'][1] for cell in cells.values() for m in cell})
    lines = ['# Mixed-Initiative control: each factor on its own', '',
             'Every controller (threshold, fuzzy, intent-aware fuzzy) with the expert serving '
             'either the operator-assigned goal (fixed: the task\'s first goal, the original '
             'behaviour) or the inferred goal (intent). Each cell: 3 simulated operator '
             f'profiles x {len(seeds)} seeds ({", ".join(map(str, seeds))}; seeds 1 and 2 '
             'chose the parameters), closed loop, mean ± SD. m1: the operator stops for 20 '
             's; m2: in autonomy the robot crosses an area where the laser is noisy and '
             'drops 70 % of its beams, with two boxes that are not on the map; m3: the '
             'operator deliberately changes goal in teleoperation. A false switch is a '
             'robot-initiated takeover while the operator makes deliberate progress toward its '
             'true goal; the reaction time runs from the start of a degradation to the '
             'robot-initiated switch that answers it (within 30 s); collisions are counted '
             'while autonomy drives.', '',
             '| scenario | target | controller | completion (s) | robot switches | '
             'operator switches | false switches | reaction (s) | answered | collisions in '
             'autonomy | teleop (s) | autonomy (s) |',
             '|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    plot_rows, tests = [], []
    for scenario in MI_SCENARIOS:
        row = {}
        for target, controller in itertools.product(TARGETS, CONTROLLERS):
            ms = cells.get((scenario, controller, target), [])
            if not ms:
                continue
            reactions = [r['reaction'] for m in ms for r in m['reactions']]
            answered = sum(r is not None for r in reactions)
            lines.append(
                f'| {scenario} | {target} | {controller} | '
                f'{_ms([m["completion_time"] for m in ms])} | '
                f'{_ms([m["robot_switches"] for m in ms])} | '
                f'{_ms([m["operator_switches"] for m in ms])} | '
                f'{_ms([m["false_switches"] for m in ms])} | {_ms(reactions)} | '
                f'{answered}/{len(reactions)} | '
                f'{_ms([m["collisions_in_autonomy"] for m in ms])} | '
                f'{_ms([m["time_in_loa"].get("teleop", 0.0) for m in ms])} | '
                f'{_ms([m["time_in_loa"].get("autonomy", 0.0) for m in ms])} |')
            false = [m['false_switches'] for m in ms]
            row[f'{controller} ({target})'] = (np.mean(false), np.std(false))
        for target, key in itertools.product(TARGETS, ('false_switches', 'completion_time')):
            a, b = _pairs(cells, scenario, target, key)
            if a and all(v is not None for v in a + b):
                tests.append(f'- {scenario}, target {target}, {key.replace("_", " ")}: fuzzy '
                             f'{np.mean(a):.2f}, fuzzy_intent {np.mean(b):.2f} (paired '
                             f'Wilcoxon p {wilcoxon_text(a, b)}, {len(a)} pairs)')
        if row:
            plot_rows.append((scenario.split('_')[0], row))
    lines += ['', 'The intent-aware rule (fuzzy against fuzzy_intent, same target, same '
              'operators and seeds):', ''] + tests

    def share(key, of):
        equal, total = (sum(a[k] for a in agreement) for k in (key, of))
        return f'{equal} of the {total} ({100 * equal / max(total, 1):.1f} %)'
    same = sum(a['offline_switches'] == a['live_switches'] for a in agreement)
    lines += ['', 'The offline re-run of each session\'s controller (the evaluator\'s, '
              'through the node\'s sampling loop, open loop), against the live node: the '
              f'raw error of {share("equal_errors", "live_samples")} live samples and '
              f'{share("equal_decisions", "live_decisions")} decisions equal within 1e-9 (a '
              'decision carries the EMA\'s memory of every earlier error), and as many '
              f'switches in {same} of {len(agreement)} sessions.']
    lines += ['', '![false switches per scenario](mi_false_switches.png)', '']
    with open(os.path.join(results_dir, 'mi_table.md'), 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(lines))
    bars(os.path.join(results_dir, 'mi_false_switches.png'), plot_rows,
         'False robot-initiated switches per session (mean ± SD)', 'false switches')


def _scenario_file(root, name, error):
    """The path of scenario ``name`` (a file, or a name in config/scenarios); ``error``
    (the parser's) if there is none or its name cannot name a trial."""
    path = name if os.path.isfile(name) else \
        os.path.join(root, 'config', 'scenarios', name.removesuffix('.yaml') + '.yaml')
    if not os.path.isfile(path):
        error(f'--scenarios: no scenario {name!r} (neither a file nor in config/scenarios)')
    label = os.path.splitext(os.path.basename(path))[0]
    if not ablation.TRIAL_NAME.match(f'{label}-expert-s1'):
        error(f'--scenarios: {label!r} must be lower case letters, digits and _ (it names '
              'the trials <scenario>-<operator>-s<seed>)')
    return os.path.abspath(path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.environ.get('SHARED_CONTROL_ROOT', '.'))
    parser.add_argument('--out', help='session folder (default <root>/sessions/thesis)')
    parser.add_argument('--results', help='tables folder (default <root>/docs/results)')
    parser.add_argument('--workers', type=positive(int), default=os.cpu_count() or 2)
    parser.add_argument('--seeds', type=int, default=5, help='seeds per profile and row')
    parser.add_argument('--first-seed', type=int, default=1,
                        help='first intent seed (above 2: a further held-out set, no tuning '
                        'trials, so no grid search and no intent table; score it with '
                        'python -m teleop_sessions.ablation)')
    parser.add_argument('--mi-seeds', type=int,
                        help='seeds per MI cell (from seed 3: 1 and 2 chose parameters; '
                        'default 4, none with --scenarios)')
    parser.add_argument('--rtf', type=float, default=6.0)
    parser.add_argument('--domain', type=int, default=120, help='first ROS_DOMAIN_ID used')
    parser.add_argument('--force', action='store_true', help='re-run recorded trials too')
    parser.add_argument('--only', help='run only trials whose name contains this')
    parser.add_argument('--scenarios', nargs='+', metavar='SCENARIO',
                        help='intent scenarios to record instead of the thesis ones (names '
                        'in config/scenarios or YAML paths): no grid search and no intent '
                        'table; score them with python -m teleop_sessions.ablation')
    args = parser.parse_args(argv)
    if args.mi_seeds is None:
        args.mi_seeds = 0 if args.scenarios else 4
    if args.first_seed < 1 or args.seeds < 0 or args.mi_seeds < 0:
        parser.error('--first-seed must be >= 1, --seeds and --mi-seeds >= 0')
    root = os.path.abspath(args.root)
    scenarios = tuple(THESIS)
    if args.scenarios:
        scenarios = tuple(_scenario_file(root, name, parser.error) for name in args.scenarios)
    out_dir = os.path.abspath(args.out or os.path.join(root, 'sessions', 'thesis'))
    results = os.path.abspath(args.results or os.path.join(root, 'docs', 'results'))
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(results, exist_ok=True)
    every = trials(range(args.first_seed, args.first_seed + args.seeds),
                   range(3, 3 + args.mi_seeds), scenarios)
    # --only chooses what is recorded; the tables are always of every trial.
    selected = [t for t in every if args.only in t['name']] if args.only else every
    if not selected:
        parser.error(f'--only {args.only!r}: no trial name contains it (names look like '
                     f"{every[0]['name']!r})" if args.only and every else 'no trials to run')
    todo = [t for t in selected if args.force or not os.path.exists(
        os.path.join(out_dir, t['name'], 'metadata.yaml'))]
    print(f'{len(selected)} trials, {len(todo)} to run, {args.workers} at a time, real-time '
          f'factor {args.rtf}', flush=True)
    failed = run_all(root, out_dir, todo, args.workers, args.domain, args.rtf) if todo else []
    intent_names = [t['name'] for t in every if t['mi'] == 'off']
    tuning_names = [] if args.scenarios else [
        t['name'] for t in every if t['mi'] == 'off' and t['seed'] <= 2]
    tuning = _session_paths(out_dir, tuning_names)
    mi_names = [t['name'] for t in every if t['mi'] != 'off']
    # Not recorded because --only left them out (a failed trial is listed, and the tables
    # are of the others, as without --only).
    missing = [t['name'] for t in every if t['name'] not in failed
               and not os.path.exists(os.path.join(out_dir, t['name'], 'metadata.yaml'))]
    if (tuning_names or mi_names) and missing:
        print(f'{len(missing)} of the {len(every)} trials are not recorded (such as '
              f'{missing[0]}): no table written, since it would be of some trials only; '
              'run without --only to record them'
              + (f'; {len(failed)} trials failed: {failed}' if failed else ''), flush=True)
        return 1 if failed else 0
    written = ['mi_table.md'] if mi_names else []
    if tuning:
        written[:0] = ['intent_table.md', 'intent_ablation.md']
        print(f'grid search over {len(search_variants())} configurations on {len(tuning)} '
              'trials ...', flush=True)
        best, score, top, per_profile = grid_search(tuning, args.workers)
        best = Variant('best', best.profile, best.path_model, best.overrides,
                       best.robot_radius, best.l_norm_auto)
        print(f'best: {best.describe()} ({score:.2f} %)', flush=True)
        intent_table(out_dir, intent_names, best, (top, per_profile), results, args.workers)
        entries = ablation.load_entries(os.path.join(root, 'config', 'intent_ablation.yaml'))
        print(f'ablation: {len(entries)} variants ...', flush=True)
        scores = ablation.score_trials(_session_paths(out_dir, intent_names), entries,
                                       args.workers)
        with open(os.path.join(results, 'intent_ablation.md'), 'w',
                  encoding='utf-8') as handle:
            handle.write('\n'.join(ablation.table(scores, entries)))
    if mi_names:
        mi_table(out_dir, mi_names, results)
    with open(os.path.join(results, 'trials.json'), 'w', encoding='utf-8') as handle:
        json.dump({'trials': len(selected), 'failed': failed}, handle, indent=1)
    print(f'wrote {", ".join(written + ["trials.json"])} in {results}'
          + (f'; {len(failed)} trials failed: {failed}' if failed else ''), flush=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
