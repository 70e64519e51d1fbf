"""Reproduce the thesis' experiment table (scripts/reproduce_thesis_table.sh).

Runs every trial of SPEC section 5 through scripts/run_session.sh - the intent scenarios
(3 operator profiles x 5 seeds per row) and the MI scenarios for the three controllers -
in parallel over the machine's cores, each worker on its own ROS_DOMAIN_ID, then evaluates
the bags offline: the original parameters (boir), the best configuration found by a grid
search on seeds 1-2, and a Euclidean-distance baseline, with paired Wilcoxon tests. Writes
docs/results/intent_table.md, docs/results/mi_table.md and their plots.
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
from scipy import stats

from .evaluation import evaluate, intent_metrics, mi_metrics, replay_intent, Variant
from . import metrics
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
SEARCH = {
    'w_phi': (0.3, 0.6, 1.0),
    'w_l': (0.2, 0.4, 0.8, 1.6),
    'delta': (0.05, 0.2, 0.35),
    'l_norm_auto': (False, True),
}


def trials(seeds, mi_seeds):
    out = []
    for scenario in THESIS:
        for profile, seed in itertools.product(PROFILES, seeds):
            out.append({'name': f'{scenario}-{profile}-s{seed}', 'scenario': scenario,
                        'profile': profile, 'seed': seed, 'mi': 'off', 'loa': 1})
    for scenario, opts in MI_SCENARIOS.items():
        for controller, profile, seed in itertools.product(CONTROLLERS, PROFILES, mi_seeds):
            out.append({'name': f'{scenario}-{controller}-{profile}-s{seed}',
                        'scenario': scenario, 'profile': profile, 'seed': seed,
                        'mi': controller, 'loa': opts['loa']})
    return out


def run_trial(root, out_dir, trial, domain, rtf):
    """One session via run_session.sh; returns (trial name, ok, wall seconds)."""
    start = time.monotonic()
    args = [os.path.join(root, 'scripts', 'run_session.sh'), '--scenario', trial['scenario'],
            '--profile', trial['profile'], '--seed', str(trial['seed']), '--mi', trial['mi'],
            '--loa', str(trial['loa']), '--rtf', str(rtf), '--camera', 'off', '--name',
            trial['name'], '--out', out_dir, '--no-eval', '--timeout', '900']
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


def _progress(items, total, what):
    """Yield ``items``, printing how far along and how long to go at every tenth."""
    started = time.monotonic()
    step = max(1, round(total / 10))
    for done, item in enumerate(items, 1):
        if done % step == 0 or done == total:
            eta = (time.monotonic() - started) / done * (total - done)
            print(f'  {what}: {done}/{total}, about {eta / 60:.1f} min to go', flush=True)
        yield item


def _session_paths(out_dir, names):
    return [os.path.join(out_dir, n) for n in names
            if os.path.exists(os.path.join(out_dir, n, 'metadata.yaml'))]


def _accuracy_of(args):
    """Mean accuracy of one variant over sessions (for the grid search)."""
    variant, paths = args
    values = []
    for path in paths:
        session = load_session(path)
        segs = metrics.segments(session.truth, session.end)
        values.append(intent_metrics(replay_intent(session, variant), segs)['accuracy'])
    return float(np.mean(values))


def grid_search(paths, workers):
    combos = [dict(zip(SEARCH, values)) for values in itertools.product(*SEARCH.values())]
    variants = [Variant('search', overrides=tuple((k, v) for k, v in c.items()
                                                  if k != 'l_norm_auto'),
                        l_norm_auto=c['l_norm_auto']) for c in combos]
    with ProcessPoolExecutor(workers) as pool:
        scores = list(_progress(pool.map(_accuracy_of, [(v, paths) for v in variants]),
                                len(variants), 'configurations'))
    best = int(np.argmax(scores))
    return variants[best], scores[best], sorted(zip(scores, [v.describe() for v in variants]),
                                                reverse=True)[:5]


def _ms(values, digits=1):
    values = [v for v in values if v is not None]
    if not values:
        return '-'
    sd = np.std(values, ddof=1) if len(values) > 1 else 0.0
    return f'{np.mean(values):.{digits}f} ± {sd:.{digits}f}'


def _wilcoxon(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) < 2 or np.allclose(a, b):
        return '-'
    return f'{stats.wilcoxon(a, b).pvalue:.3g}'


def intent_table(out_dir, names, best, search_top, results_dir):
    variants = (Variant('boir'), best, Variant('euclidean', path_model='euclidean'))
    rows, lines, plot_rows = {}, [], []
    paths = _session_paths(out_dir, names)
    for path in _progress(paths, len(paths), 'intent trials evaluated'):
        session = load_session(path)
        report, _, _ = evaluate(session, variants)
        scenario = session.info['scenario']
        rows.setdefault(scenario, []).append(report)
    lines += ['# Intent recognition: this project against the thesis', '',
              'Each row: 15 trials (3 simulated operator profiles x 5 seeds), mean ± SD. '
              'The thesis column is the human-operator result in Gazebo (SPEC section 5); '
              'the others re-run the filter offline on the same recorded sessions:',
              '', '- **boir**: the original code\'s parameters (w_phi 0.6, w_L 0.4, '
              'L_norm 25 m, Delta 0.2, 4 Hz), geodesic path lengths (the live node\'s '
              'configuration in these sessions);',
              f'- **best**: the best configuration of a grid search on the seeds 1-2 trials '
              f'({best.describe()});',
              '- **euclidean**: boir with straight-line distances instead of path lengths.',
              '', 'p: paired Wilcoxon signed-rank test on the per-trial accuracy against boir.',
              '', '| scenario | task | thesis acc. (%) | thesis delay (s) | boir acc. (%) | '
              'boir delay (s) | best acc. (%) | best delay (s) | euclid. acc. (%) | '
              'euclid. delay (s) | p best | p euclid. |',
              '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for scenario, (task, acc, delay) in THESIS.items():
        reports = rows.get(scenario, [])
        if not reports:
            continue
        get = {v.name: [r['intent'][v.name] for r in reports] for v in variants}
        acc_of = {k: [x['accuracy'] for x in v] for k, v in get.items()}
        delay_of = {k: [x['mean_delay'] for x in v] for k, v in get.items()}
        thesis_delay = f'{delay[0]:.2f} ± {delay[1]:.2f}' if delay else '-'
        lines.append(
            f'| {scenario.upper()} | {task} | {acc[0]:.2f} ± {acc[1]:.2f} | {thesis_delay} | '
            f"{_ms(acc_of['boir'])} | {_ms(delay_of['boir'], 2)} | {_ms(acc_of[best.name])} | "
            f"{_ms(delay_of[best.name], 2)} | {_ms(acc_of['euclidean'])} | "
            f"{_ms(delay_of['euclidean'], 2)} | {_wilcoxon(acc_of['boir'], acc_of[best.name])} "
            f"| {_wilcoxon(acc_of['boir'], acc_of['euclidean'])} |")
        plot_rows.append((scenario.upper(), {
            'thesis': acc, **{k: (np.mean(v), np.std(v)) for k, v in acc_of.items()}}))
    lines += ['', 'Grid search (mean accuracy on the seeds 1-2 trials), best five:', '']
    lines += [f'- {score:.2f} %: {desc}' for score, desc in search_top]
    held_out = [r['intent'][best.name]['accuracy'] - r['intent']['boir']['accuracy']
                for reports in rows.values() for r in reports
                if r['session'].get('seed', 0) > 2]
    if held_out:
        lines += ['', f'On the held-out seeds 3-5 only, best minus boir accuracy: '
                      f'{np.mean(held_out):+.2f} points on average over {len(held_out)} '
                      'trials.']
    lines += ['', '![accuracy per scenario](intent_accuracy.png)', '']
    with open(os.path.join(results_dir, 'intent_table.md'), 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(lines))
    bars(os.path.join(results_dir, 'intent_accuracy.png'), plot_rows,
         'Intent accuracy per scenario (mean ± SD)', 'accuracy (%)')
    return rows


def mi_table(out_dir, names, results_dir):
    cells = {}
    for path in _session_paths(out_dir, names):
        session = load_session(path)
        m = mi_metrics(session)
        cells.setdefault((session.info['scenario'], session.info['mi']), []).append(m)
    lines = ['# Mixed-Initiative control: threshold, fuzzy and intent-aware fuzzy', '',
             'Each cell: 6 closed-loop sessions (3 simulated operator profiles x 2 seeds), '
             'mean ± SD. threshold and fuzzy serve the operator-assigned goal (the task\'s '
             'first goal, the original behaviour); fuzzy_intent serves the inferred goal. '
             'm1: the operator stops for 20 s; m2: the laser degrades in an area while '
             'autonomy drives; m3: the operator deliberately changes goal in '
             'teleoperation. A false switch is a robot-initiated takeover while the operator '
             'makes deliberate progress toward its true goal; the reaction time runs from '
             'the start of a degradation to the robot-initiated switch that answers it.', '',
             '| scenario | controller | completion (s) | robot switches | operator switches | '
             'false switches | reaction (s) | answered | collisions | teleop (s) | '
             'autonomy (s) |', '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    plot_rows = []
    for scenario in MI_SCENARIOS:
        row = {}
        for controller in CONTROLLERS:
            ms = cells.get((scenario, controller), [])
            if not ms:
                continue
            reactions = [r['reaction'] for m in ms for r in m['reactions']]
            answered = sum(r is not None for r in reactions)
            lines.append(
                f'| {scenario} | {controller} | {_ms([m["completion_time"] for m in ms])} | '
                f'{_ms([m["robot_switches"] for m in ms])} | '
                f'{_ms([m["operator_switches"] for m in ms])} | '
                f'{_ms([m["false_switches"] for m in ms])} | {_ms(reactions)} | '
                f'{answered}/{len(reactions)} | {_ms([m["collisions"] for m in ms])} | '
                f'{_ms([m["time_in_loa"].get("teleop", 0.0) for m in ms])} | '
                f'{_ms([m["time_in_loa"].get("autonomy", 0.0) for m in ms])} |')
            false = [m['false_switches'] for m in ms]
            row[controller] = (np.mean(false), np.std(false))
        if row:
            plot_rows.append((scenario.split('_')[0], row))
    lines += ['', '![false switches per scenario](mi_false_switches.png)', '']
    with open(os.path.join(results_dir, 'mi_table.md'), 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(lines))
    bars(os.path.join(results_dir, 'mi_false_switches.png'), plot_rows,
         'False robot-initiated switches per session (mean ± SD)', 'false switches')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.environ.get('SHARED_CONTROL_ROOT', '.'))
    parser.add_argument('--out', help='session folder (default <root>/sessions/thesis)')
    parser.add_argument('--results', help='tables folder (default <root>/docs/results)')
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 2)
    parser.add_argument('--seeds', type=int, default=5, help='seeds per profile and row')
    parser.add_argument('--mi-seeds', type=int, default=2, help='seeds per MI cell')
    parser.add_argument('--rtf', type=float, default=6.0)
    parser.add_argument('--domain', type=int, default=120, help='first ROS_DOMAIN_ID used')
    parser.add_argument('--force', action='store_true', help='re-run recorded trials too')
    parser.add_argument('--only', help='run only trials whose name contains this')
    args = parser.parse_args(argv)
    root = os.path.abspath(args.root)
    out_dir = os.path.abspath(args.out or os.path.join(root, 'sessions', 'thesis'))
    results = os.path.abspath(args.results or os.path.join(root, 'docs', 'results'))
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(results, exist_ok=True)
    every = trials(range(1, args.seeds + 1), range(1, args.mi_seeds + 1))
    if args.only:
        every = [t for t in every if args.only in t['name']]
    todo = [t for t in every if args.force or not os.path.exists(
        os.path.join(out_dir, t['name'], 'metadata.yaml'))]
    print(f'{len(every)} trials, {len(todo)} to run, {args.workers} at a time, real-time '
          f'factor {args.rtf}', flush=True)
    failed = run_all(root, out_dir, todo, args.workers, args.domain, args.rtf) if todo else []
    intent_names = [t['name'] for t in every if t['mi'] == 'off']
    tuning = _session_paths(out_dir, [t['name'] for t in every
                                      if t['mi'] == 'off' and t['seed'] <= 2])
    if tuning:
        print(f'grid search over {np.prod([len(v) for v in SEARCH.values()])} configurations '
              f'on {len(tuning)} trials ...', flush=True)
        best, score, top = grid_search(tuning, args.workers)
        best = Variant('best', best.profile, best.path_model, best.overrides,
                       best.robot_radius, best.l_norm_auto)
        print(f'best: {best.describe()} ({score:.2f} %)', flush=True)
        intent_table(out_dir, intent_names, best, top, results)
    mi_table(out_dir, [t['name'] for t in every if t['mi'] != 'off'], results)
    with open(os.path.join(results, 'trials.json'), 'w', encoding='utf-8') as handle:
        json.dump({'trials': len(every), 'failed': failed}, handle, indent=1)
    print(f'wrote {results}/intent_table.md and mi_table.md'
          + (f'; {len(failed)} trials failed: {failed}' if failed else ''), flush=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
