"""Intent inference on maps and operators it was never tuned on (scripts/validate_unseen.sh).

Generates office floors (rooms on both sides of a corridor, one door each, a goal and a
desk in every room), warehouses (rows of shelves with a gap, goals in the aisles) and open
rooms (goals side by side along the far wall) from a seed, and on request ring corridors
(round a central block, so most goals have two ways) and pillar fields (goals scattered
among columns); writes them as scenario files into the output folder (they are not
shipped and no parameter was chosen on them), records sessions on them with the
simulated operator through run_session.sh (the real simulator, MI off, the default intent
profile live), and re-runs the filter profiles offline. Writes docs/results/unseen_maps.md.

With ``--operators FILE`` it records the thesis scenarios instead, driven by simulated
operators that are not the shipped profiles (each a shipped profile with some of its
fields changed, given to run_session.sh as a --params file), and writes
docs/results/unseen_operators.md.
"""
import argparse
from concurrent.futures import ProcessPoolExecutor
import itertools
import math
import os
import sys

import numpy as np
import yaml

from teleop_common.cli import positive

from .evaluation import evaluate, Variant
from .metrics import wilcoxon_text
from .reproduce import _ms, _progress, PROFILES, run_all, THESIS
from .session_data import load_session
from .session_tool import check_params

KINDS = ('office', 'warehouse', 'open')     # the default draw; the others on request
VARIANTS = (Variant('progress', profile='progress'), Variant('boir'),
            Variant('euclidean', path_model='euclidean'))


def office(seed):
    """Six rooms off a corridor along x, one door per room at a random place."""
    rng = np.random.default_rng([seed, 11])
    width, height, walls, boxes, goals = 30.0, 20.0, [], [], []
    for side, (y0, y1, wall_y) in enumerate(((0.0, 8.5, 8.5), (11.5, height, 11.5))):
        start = 0.0
        for room in range(3):
            door = room * 10 + rng.uniform(2.5, 7.5)
            walls.append({'from': [start, wall_y], 'to': [door - 0.7, wall_y],
                          'thickness': 0.2})
            start = door + 0.7
            goal = (room * 10 + rng.uniform(1.5, 8.5), rng.uniform(y0 + 1.5, y1 - 1.5))
            goals.append({'name': f'{"SN"[side]}{room + 1}', 'x': round(float(goal[0]), 2),
                          'y': round(float(goal[1]), 2)})
            desk = (goal[0] + rng.choice([-2.0, 2.0]), goal[1] + rng.uniform(-1.0, 1.0))
            if 0.8 < desk[0] % 10 < 9.2 and y0 + 0.8 < desk[1] < y1 - 0.8:
                boxes.append({'center': [round(float(desk[0]), 2), round(float(desk[1]), 2)],
                              'size': [1.2, 0.6]})
        walls.append({'from': [start, wall_y], 'to': [width, wall_y], 'thickness': 0.2})
        for k in (1, 2):
            walls.append({'from': [k * 10.0, y0], 'to': [k * 10.0, y1], 'thickness': 0.2})
    return {'world': {'bounds': [0.0, 0.0, width, height], 'walls': walls, 'boxes': boxes},
            'robot': {'start': {'x': 1.5, 'y': 10.0, 'yaw': 0.0}}, 'goals': goals}


def warehouse(seed):
    """Five rows of shelves, each with one gap at a random place, goals in the aisles."""
    rng = np.random.default_rng([seed, 12])
    boxes, goals = [], []
    for row in range(5):
        x, gap = 3.0 + 4.0 * row, rng.uniform(5.0, 13.0)
        boxes.append({'center': [x, round((1.0 + gap) / 2, 2)], 'size': [1.0, gap - 3.0]})
        boxes.append({'center': [x, round((gap + 17.0) / 2, 2)], 'size': [1.0, 15.0 - gap]})
    for k in range(5):
        aisle = int(rng.integers(0, 5))
        goals.append({'name': f'W{k + 1}', 'x': 5.0 + 4.0 * aisle,
                      'y': round(float(rng.uniform(3.0, 15.0)), 2)})
    return {'world': {'bounds': [0.0, 0.0, 24.0, 18.0], 'boxes': boxes},
            'robot': {'start': {'x': 1.0, 'y': 1.0, 'yaw': 0.0}}, 'goals': goals}


def open_room(seed):
    """One open room, four goals side by side along its far wall, the robot at the near
    wall facing them, and two loose boxes on the floor between."""
    rng = np.random.default_rng([seed, 13])
    width, height = float(rng.uniform(12.0, 18.0)), float(rng.uniform(9.0, 13.0))
    gaps = rng.uniform(2.5, 4.5, size=4)
    xs = np.cumsum(gaps) - gaps[0] + (width - (gaps.sum() - gaps[0])) / 2
    goals = [{'name': f'O{k + 1}', 'x': round(float(x), 2),
              'y': round(height - float(rng.uniform(1.2, 2.5)), 2)} for k, x in enumerate(xs)]
    boxes = [{'center': [round(float(rng.uniform(2.0, width - 2.0)), 2),
                         round(float(rng.uniform(3.5, height - 4.0)), 2)],
              'size': [0.6, 0.6]} for _ in range(2)]
    start = {'x': round(float(rng.uniform(2.0, width - 2.0)), 2), 'y': 1.2, 'yaw': 1.5708}
    return {'world': {'bounds': [0.0, 0.0, round(width, 2), round(height, 2)],
                      'boxes': boxes},
            'robot': {'start': start}, 'goals': goals}


def ring(seed):
    """A corridor round a central block: goals along its four sides, the robot at the
    middle of one short side, so that a goal can be reached either way round."""
    rng = np.random.default_rng([seed, 14])
    width, height = float(rng.uniform(20.0, 26.0)), float(rng.uniform(14.0, 18.0))
    lane = float(rng.uniform(2.6, 3.4))
    mid = lane / 2
    # (x, y) of five goals on the lane's centre line: two on each long side, one on the
    # far short side.
    spots = [(rng.uniform(0.2, 0.45), 0.0), (rng.uniform(0.6, 0.85), 0.0),
             (1.0, rng.uniform(0.3, 0.7)), (rng.uniform(0.15, 0.4), 1.0),
             (rng.uniform(0.55, 0.8), 1.0)]
    goals = [{'name': f'R{k + 1}', 'x': round(mid + float(u) * (width - lane), 2),
              'y': round(mid + float(v) * (height - lane), 2)}
             for k, (u, v) in enumerate(spots)]
    block = {'center': [round(width / 2, 2), round(height / 2, 2)],
             'size': [round(width - 2 * lane, 2), round(height - 2 * lane, 2)]}
    return {'world': {'bounds': [0.0, 0.0, round(width, 2), round(height, 2)],
                      'boxes': [block]},
            'robot': {'start': {'x': round(mid, 2), 'y': round(height / 2, 2),
                                'yaw': 1.5708}}, 'goals': goals}


def pillars(seed):
    """Five goals scattered at least 4 m apart over a field of 28 columns (0.25-0.6 m),
    the robot at the middle of one side facing them."""
    rng = np.random.default_rng([seed, 15])
    width, height = 22.0, 18.0
    goals, columns = [], []
    while len(goals) < 5:
        x, y = float(rng.uniform(8.0, width - 1.5)), float(rng.uniform(1.5, height - 1.5))
        if all(math.hypot(x - g['x'], y - g['y']) > 4.0 for g in goals):
            goals.append({'name': f'P{len(goals) + 1}', 'x': round(x, 2), 'y': round(y, 2)})
    while len(columns) < 28:
        x, y = float(rng.uniform(3.0, width - 1.0)), float(rng.uniform(1.0, height - 1.0))
        r = float(rng.uniform(0.25, 0.6))
        # Clear of the goals and of each other by more than the robot's width.
        if all(math.hypot(x - g['x'], y - g['y']) > r + 1.2 for g in goals) and \
                all(math.hypot(x - c['center'][0], y - c['center'][1]) >
                    r + c['radius'] + 1.3 for c in columns):
            columns.append({'center': [round(x, 2), round(y, 2)], 'radius': round(r, 2)})
    return {'world': {'bounds': [0.0, 0.0, width, height], 'cylinders': columns},
            'robot': {'start': {'x': 1.5, 'y': height / 2, 'yaw': 0.0}}, 'goals': goals}


GENERATORS = {'office': office, 'warehouse': warehouse, 'open': open_room, 'ring': ring,
              'pillars': pillars}
DESCRIPTIONS = {
    'office': 'office floors (six rooms off a corridor, one door each, a goal and a desk per '
              'room)',
    'warehouse': 'warehouses (five shelf rows with one gap each, five goals in the aisles)',
    'open': 'open rooms (four goals side by side along the far wall, two loose boxes)',
    'ring': 'ring corridors (round a central block, five goals along it, most of them '
            'reachable either way round)',
    'pillars': 'pillar fields (five goals at least 4 m apart among 28 columns)'}
EXTRA_KINDS = tuple(k for k in GENERATORS if k not in KINDS)


def validation_trials(folder, seeds, kinds=KINDS):
    """The sessions to record: every generated map with each operator profile. A map's
    seed is also its sessions' seed, so that the random legs differ from map to map."""
    return [{'name': f'{os.path.basename(path)[:-5]}-{p}-s{seed}', 'scenario': path,
             'profile': p, 'seed': seed, 'mi': 'off', 'loa': 1}
            for path, seed in write_scenarios(folder, seeds, kinds) for p in PROFILES]


def write_scenarios(folder, seeds, kinds=KINDS):
    """Scenario files for every kind (of ``GENERATORS``), seed and click setting; returns
    (path, map seed) pairs."""
    os.makedirs(folder, exist_ok=True)
    paths = []
    for kind, seed, clicks in itertools.product(kinds, seeds, (False, True)):
        name = f'{kind}{seed}' + ('-clicks' if clicks else '')
        spec = GENERATORS[kind](seed)
        spec = {'name': name, 'description': f'generated {kind} (seed {seed}), not shipped',
                **spec, 'task': {'random_legs': {'count': 3}, 'reach_distance': 0.8,
                                 'clicks': clicks}}
        path = os.path.join(folder, name + '.yaml')
        with open(path, 'w', encoding='utf-8') as handle:
            yaml.safe_dump(spec, handle, sort_keys=False)
        paths.append((path, seed))
    return paths


def load_operators(path):
    """{name: (base profile, {field: value})} from an operators file (see
    config/unseen_operators.yaml); ValueError naming the entry for a bad one."""
    with open(path, encoding='utf-8') as handle:
        raw = yaml.safe_load(handle)
    if not isinstance(raw, dict) or not raw:
        raise ValueError(f'{path}: expected name: {{base: PROFILE, changes: {{...}}}} entries')
    out = {}
    for name, entry in raw.items():
        if not isinstance(entry, dict) or entry.get('base') not in PROFILES \
                or not isinstance(entry.get('changes'), dict) or not entry['changes'] \
                or not str(name).isidentifier():
            raise ValueError(f'{path}: operator {name!r}: expected a name (letters, digits, '
                             f'_) with base (one of {", ".join(PROFILES)}) and changes '
                             '(field: value)')
        out[str(name)] = (entry['base'], dict(entry['changes']))
    return out


def operator_trials(folder, operators, seeds):
    """The thesis scenarios with each operator and seed; each operator's changes written
    as a parameter file for run_session.sh --params."""
    os.makedirs(folder, exist_ok=True)
    out = []
    for name, (base, changes) in operators.items():
        params = os.path.join(folder, name + '.yaml')
        with open(params, 'w', encoding='utf-8') as handle:
            yaml.safe_dump({'sim_operator': {'ros__parameters': {base: changes}}}, handle,
                           sort_keys=False)
        out += [{'name': f'{scenario}-{name}-s{seed}', 'scenario': scenario, 'profile': base,
                 'seed': seed, 'mi': 'off', 'loa': 1, 'params': params, 'operator': name}
                for scenario in THESIS for seed in seeds]
    return out


def _report(path):
    session = load_session(path)
    report, _, _ = evaluate(session, VARIANTS)
    return session.info['scenario'], report


def map_row(scenario, _):
    """Row key of a generated map's session: (map kind, whether it clicks)."""
    kind = ''.join(c for c in scenario.split('-')[0] if c.isalpha())
    return kind, 'yes' if scenario.endswith('-clicks') else 'no'


def operator_row(scenario, path):
    """Row key of an unseen operator's session: (operator, scenario)."""
    return os.path.basename(path).split('-')[1], scenario.upper()


def table(paths, workers, row=map_row, heads=('maps', 'clicks')):
    """Mean ± SD per row (``row(scenario, path)`` gives its two key columns, headed
    ``heads``), and Wilcoxon p against boir."""
    rows = {}
    with ProcessPoolExecutor(workers) as pool:
        for path, (scenario, report) in zip(paths, _progress(pool.map(_report, paths),
                                                             len(paths), 'sessions evaluated')):
            rows.setdefault(row(scenario, path), []).append(report)
    lines = [f'| {heads[0]} | {heads[1]} | trials | progress acc. (%) | progress delay (s) | '
             'boir acc. (%) | boir delay (s) | euclid. acc. (%) | progress log-loss | '
             'boir log-loss | p progress vs boir |', '|---|---|---:|' + '---:|' * 8]
    for (first, second), reports in sorted(rows.items()):
        get = {v.name: [r['intent'][v.name] for r in reports] for v in VARIANTS}
        acc = {k: [x['accuracy'] for x in v] for k, v in get.items()}
        lines.append(
            f'| {first} | {second} | {len(reports)} | '
            f'{_ms(acc["progress"])} | {_ms([x["mean_delay"] for x in get["progress"]], 2)} | '
            f'{_ms(acc["boir"])} | {_ms([x["mean_delay"] for x in get["boir"]], 2)} | '
            f'{_ms(acc["euclidean"])} | {_ms([x["log_loss"] for x in get["progress"]], 3)} | '
            f'{_ms([x["log_loss"] for x in get["boir"]], 3)} | '
            f'{wilcoxon_text(acc["boir"], acc["progress"])} |')
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.environ.get('SHARED_CONTROL_ROOT', '.'))
    parser.add_argument('--out', help='session folder (default <root>/sessions/unseen, '
                        'with --operators <root>/sessions/unseen_operators)')
    parser.add_argument('--results', help='report folder (default <root>/docs/results)')
    parser.add_argument('--seeds', type=int, nargs='+',
                        help='map seeds, each gives one map of every kind '
                        '(default 101 102 103); with --operators the sessions\' seeds '
                        '(default 3 4 5)')
    parser.add_argument('--kinds', nargs='+', choices=sorted(GENERATORS),
                        help=f'map kinds to generate (default {" ".join(KINDS)}; also '
                        f'{" ".join(EXTRA_KINDS)})')
    parser.add_argument('--operators', help='operators file (config/unseen_operators.yaml): '
                        'the thesis scenarios with these operators instead of generated maps')
    parser.add_argument('--workers', type=positive(int), default=os.cpu_count() or 2)
    parser.add_argument('--rtf', type=float, default=6.0)
    parser.add_argument('--domain', type=int, default=160, help='first ROS_DOMAIN_ID used')
    args = parser.parse_args(argv)
    if args.operators and args.kinds:
        parser.error('--kinds is for generated maps, not with --operators')
    args.kinds = args.kinds or KINDS
    root = os.path.abspath(args.root)
    results = os.path.abspath(args.results or os.path.join(root, 'docs', 'results'))
    if args.operators:
        seeds = args.seeds or [3, 4, 5]
        out = os.path.abspath(args.out or os.path.join(root, 'sessions', 'unseen_operators'))
        try:
            operators = load_operators(args.operators)
            trials = operator_trials(os.path.join(out, 'params'), operators, seeds)
            check_params(sorted({t['params'] for t in trials}))
        except (OSError, ValueError, yaml.YAMLError) as exc:
            print(f'unseen: {args.operators}: {exc}', file=sys.stderr)
            return 2
        what = f'{len(operators)} operators on the {len(THESIS)} thesis scenarios'
    else:
        seeds = args.seeds or [101, 102, 103]
        out = os.path.abspath(args.out or os.path.join(root, 'sessions', 'unseen'))
        trials = validation_trials(os.path.join(out, 'scenarios'), seeds, args.kinds)
        what = f'{len({t["scenario"] for t in trials})} generated maps'
    todo = [t for t in trials if not os.path.exists(os.path.join(out, t['name'],
                                                                 'metadata.yaml'))]
    print(f'{len(trials)} sessions, {what}, {len(todo)} to run', flush=True)
    failed = run_all(root, out, todo, args.workers, args.domain, args.rtf) if todo else []
    paths = [os.path.join(out, t['name']) for t in trials
             if os.path.exists(os.path.join(out, t['name'], 'metadata.yaml'))]
    if args.operators:
        described = '; '.join(
            f'**{name}**: {base} with ' + ', '.join(f'{k} {v}' for k, v in changes.items())
            for name, (base, changes) in operators.items())
        name = 'unseen_operators.md'
        lines = ['# Intent recognition with operators it was not tuned on', '',
                 f'The thesis scenarios driven by simulated operators that are not the three '
                 f'shipped profiles (`{os.path.basename(args.operators)}`: {described}), '
                 f'seeds {", ".join(map(str, seeds))}; the real simulator, MI off '
                 f'(`scripts/validate_unseen.sh --operators`). No parameter was chosen on '
                 f'these operators. Mean ± SD over the seeds; p: paired Wilcoxon test on the '
                 f'per-session accuracy.', '']
        lines += table(paths, args.workers, operator_row, ('operator', 'scenario'))
    else:
        name = 'unseen_maps.md'
        kinds = [DESCRIPTIONS[k] for k in args.kinds]
        kinds = ', '.join(kinds[:-1]) + ' and ' + kinds[-1] if len(kinds) > 1 else kinds[0]
        lines = ['# Intent recognition on maps it was not tuned on', '',
                 f'Generated {kinds}, seeds {", ".join(map(str, seeds))}; '
                 f'three random legs per session (drawn from the map\'s seed), without and '
                 f'with clicks; '
                 f'the three simulated operator profiles; the real simulator '
                 f'(`scripts/validate_unseen.sh`). No parameter was chosen on these maps. '
                 f'Mean ± SD over the sessions; p: paired Wilcoxon test on the per-session '
                 f'accuracy.', ''] + table(paths, args.workers)
    if failed:
        lines += ['', f'Sessions that failed and are left out: {", ".join(failed)}']
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, name), 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(lines) + '\n')
    print(f'wrote {results}/{name}', flush=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
