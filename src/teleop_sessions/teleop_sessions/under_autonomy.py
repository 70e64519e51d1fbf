"""The operator's own commands while autonomy drives (scripts/commands_under_autonomy.sh).

Records scenario m4_change_under_autonomy in pairs that share operator, seed and simulator:
arm ``read`` (the default filter: the operator's steering while autonomy drives is
evidence) and arm ``hands off`` (``command_beta`` 0: the belief is held meanwhile); in both
the simulated operators steer toward their own goal while autonomy drives
(config/commands_under_autonomy/). MI fuzzy_intent, the expert serving the inferred goal.
Writes docs/results/commands_under_autonomy.md: per operator and seed set, completion,
operator switches and the live filter's accuracy and delay with paired Wilcoxon tests, and
an offline sweep of ``command_beta`` on the read sessions.
"""
import argparse
from concurrent.futures import ProcessPoolExecutor
import itertools
import os
import sys
import time

import numpy as np

from teleop_common.cli import positive

from .evaluation import evaluate, intent_scores, Variant
from .metrics import wilcoxon_text
from .reproduce import PROFILES, run_all, _ms
from .session_data import load_session

SCENARIO = 'm4_change_under_autonomy'
# Arm -> parameter file under config/commands_under_autonomy/ (the first is the reference).
ARMS = {'hands_off': 'hands_off.yaml', 'read': 'read.yaml'}
TUNING_SEEDS = (1, 2)
# (key of session_row, column heading)
METRICS = (('completion', 'completion (s)'), ('operator_switches', 'operator switches'),
           ('accuracy', 'accuracy (%)'), ('delay', 'delay (s)'))
SWEEP = (0.0, 0.5, 1.0, 2.0, 4.0, 8.0)


def trials(seeds, config_dir):
    """Both arms of every operator profile on every seed, as reproduce.run_all takes them."""
    return [{'name': f'm4-{profile}-s{seed}-{arm}', 'scenario': SCENARIO, 'profile': profile,
             'seed': seed, 'mi': 'fuzzy_intent', 'target': 'intent', 'loa': 1, 'arm': arm,
             'params': os.path.join(config_dir, ARMS[arm])}
            for profile, seed, arm in itertools.product(PROFILES, seeds, ARMS)]


def session_row(report):
    """What the page reports of one session, from :func:`evaluation.evaluate`'s report:
    the MI's completion, switches and collisions, and the live filter's accuracy and
    mean delay. Raises ValueError for a session without them (no MI or no live belief)."""
    mi, live = report.get('mi') or {}, report.get('intent', {}).get('live')
    if not mi or live is None:
        raise ValueError(f"{report.get('bag')}: no MI timeline or live intent belief "
                         'recorded (is it an m4 session with the MI and the filter on?)')
    return {'completion': mi['completion_time'], 'operator_switches': mi['operator_switches'],
            'collisions': mi['collisions'], 'accuracy': live['accuracy'],
            'delay': live['mean_delay'], 'false_switches': mi['false_switches'],
            'false_at': mi['false_switch_times'],
            'live_vs_offline': report.get('live_vs_offline', {})}


def _pairs(rows, seeds, key, profiles=PROFILES):
    """The paired values of ``key`` (hands off, read) over the profiles and seeds that
    have both arms with a value (a task not completed has no completion time)."""
    common = [(p, s) for p in profiles for s in seeds
              if (p, s, 'hands_off') in rows and (p, s, 'read') in rows
              and rows[(p, s, 'hands_off')][key] is not None
              and rows[(p, s, 'read')][key] is not None]
    return ([rows[(p, s, 'hands_off')][key] for p, s in common],
            [rows[(p, s, 'read')][key] for p, s in common])


def seed_table(rows, seeds, title):
    """Markdown lines: one row per operator profile and one for all, each metric for both
    arms, then the paired tests and the collisions and false switches."""
    heads = ' | '.join(f'{h}, {arm.replace("_", " ")}' for _, h in METRICS for arm in ARMS)
    lines = [f'**{title}**', '', f'| operator | sessions | {heads} |',
             '|---|---:|' + '---:|' * (2 * len(METRICS))]
    for label, profiles in [(p, (p,)) for p in PROFILES] + [('all', PROFILES)]:
        pairs = {key: _pairs(rows, seeds, key, profiles) for key, _ in METRICS}
        n = len(pairs['accuracy'][0])
        if not n:
            continue
        cells = ' | '.join(_ms(side, 2 if key == 'operator_switches' else 1)
                           for key, _ in METRICS for side in pairs[key])
        lines.append(f'| {label} | {n} | {cells} |')
    tests = ', '.join(f'{h.split(" (")[0]} {wilcoxon_text(*_pairs(rows, seeds, key))}'
                      for key, h in METRICS)
    total = {arm: [rows[k] for k in rows if k[1] in seeds and k[2] == arm] for arm in ARMS}
    n = len(_pairs(rows, seeds, 'accuracy')[0])
    lines += ['', f'Paired Wilcoxon p over the {n} pairs: {tests}. Collisions: '
              + ' and '.join(str(sum(r['collisions'] for r in total[a])) for a in ARMS)
              + '; false switches: '
              + ' and '.join(str(sum(r['false_switches'] for r in total[a])) for a in ARMS)
              + ' (hands off and read).']
    false = [f'{p} seed {s} {a.replace("_", " ")} at '
             f'{", ".join(f"{t:.1f}" for t in r["false_at"])} s'
             for (p, s, a), r in sorted(rows.items()) if s in seeds and r['false_at']]
    if false:
        lines.append('False switches: ' + '; '.join(false) + '.')
    return lines


def _scored(args):
    """One session loaded once: its report and, for a read session, the sweep's
    [(accuracy, delay)] per SWEEP value (None otherwise)."""
    path, swept = args
    session = load_session(path)
    report, _, _ = evaluate(session)
    if not swept:
        return path, report, None
    variants = [Variant.parse(f'cb{v:g}:profile=progress,command_beta={v:g}') for v in SWEEP]
    return path, report, [(s['accuracy'], s['mean_delay'])
                          for s in intent_scores(session, variants)]


def sweep_table(sweeps, tuning, held_out):
    """Markdown lines of the offline ``command_beta`` sweep: ``sweeps`` maps (profile,
    seed) of a read session to its [(accuracy, delay)] per SWEEP value."""
    lines = ['| command_beta (offline) | tuning acc. (%) | held-out acc. (%) | held-out delay '
             '(s) |', '|---:|---:|---:|---:|']
    for i, value in enumerate(SWEEP):
        tune = [v[i][0] for k, v in sweeps.items() if k[1] in tuning]
        held = [v[i] for k, v in sweeps.items() if k[1] in held_out]
        tuned = f'{np.mean(tune):.1f}' if tune else '-'
        acc = f'{np.mean([h[0] for h in held]):.1f}' if held else '-'
        delay = f'{np.nanmean([h[1] for h in held]):.2f}' if held else '-'
        lines.append(f'| {value:g} | {tuned} | {acc} | {delay} |')
    return lines


def _summary(rows, seeds):
    """One sentence of the held-out (or tuning) means, read against hands off."""
    (c0, c1), (s0, s1), (a0, a1), (d0, d1) = (
        [np.mean(side) for side in _pairs(rows, seeds, key)]
        for key, _ in METRICS)
    return (f'completion {c1:.1f} against {c0:.1f} s, {s1:.2f} against {s0:.2f} operator '
            f'take-overs a session, the right goal named {a1:.1f} against {a0:.1f} % of the '
            f'time, delay {d1:.2f} against {d0:.2f} s')


INTRO = """# The operator's own commands while autonomy drives

Scenario `m4_change_under_autonomy`: the operator heads for A, stops (distracted) from 6 to
16 s, so that the MI hands control to autonomy, which drives on toward A; at 18 s, while
autonomy still drives, the operator decides on B. The simulated operators steer toward
their own goal while autonomy drives (`watch_steer: 0.5`: half their speed, turning toward
the way to their goal; the mixer does not forward it), and take control back after 6 s of
autonomy not getting them closer. MI `fuzzy_intent`, expert target `intent` (autonomy
serves the inferred goal), real simulator, camera off.

- **hands off** (`config/commands_under_autonomy/hands_off.yaml`): the intent filter with
  `command_beta: 0`: the belief is held while autonomy drives, so autonomy serves A until
  the operator takes control back.
- **read** (`config/commands_under_autonomy/read.yaml`): the default (`command_beta` 2 per
  metre, as `beta`): the operator's steering is evidence meanwhile, the belief moves to B,
  and autonomy re-plans to it.

Same operator, seed and simulator in each pair; accuracy and delay are the live filter's
(as published); a false switch is the evaluator's (a robot take-over while the operator
makes deliberate progress to their goal). Written by `scripts/commands_under_autonomy.sh`
(sessions in `sessions/under_autonomy/`; recorded ones are reused)."""


def _agreement(rows):
    """How far the live filter's published beliefs and the offline re-run agree, over the
    read sessions."""
    checks = [r['live_vs_offline'] for k, r in rows.items() if k[2] == 'read'
              and r['live_vs_offline']]
    if not checks:
        return 'no live belief to compare'
    same = sum(c['equal_estimates'] for c in checks)
    shared = sum(c['matched_updates'] for c in checks)
    live = sum(c['live_updates'] for c in checks)
    worst = max(c['max_abs_difference'] for c in checks)
    return (f'live and offline name the same goal at {same} of the {shared} updates both '
            f'made ({live} live), their beliefs at most {worst:.2g} apart')


def page(rows, sweeps, seeds, rtf, minutes=None):
    """The whole Markdown page."""
    tuning = tuple(s for s in seeds if s in TUNING_SEEDS)
    held = tuple(s for s in seeds if s not in TUNING_SEEDS)
    lines = [INTRO, '']
    if held:
        lines += [f'Held out (seeds {", ".join(map(str, held))}), read against hands off: '
                  f'{_summary(rows, held)}.'
                  + (f' Tuning seeds: {_summary(rows, tuning)}.' if tuning else ''), '']
    lines += [f'{len(rows)} sessions at a real-time factor of {rtf:g}'
              + (f', {minutes:.0f} min on {os.cpu_count()} cores' if minutes else '') + '.', '']
    for chosen, title in ((tuning, 'Tuning seeds'), (held, 'Held-out seeds')):
        if chosen:
            lines += seed_table(rows, chosen, f'{title} {", ".join(map(str, chosen))}') + ['']
    lines += sweep_table(sweeps, tuning, held) + [
        '', 'The last table re-runs the filter offline on the read sessions with other values '
        'of `command_beta` (as `scripts/evaluate.sh <session> --variant '
        'cb4:profile=progress,command_beta=4`); its 2 row re-runs the live filter\'s '
        f'configuration ({_agreement(rows)}). It is open '
        'loop (autonomy had re-planned to B in those sessions whatever the variant reads), so '
        'its 0 row is lower than the hands-off sessions, where the operator took control back '
        'and drove.', '']
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.environ.get('SHARED_CONTROL_ROOT', '.'))
    parser.add_argument('--out', help='session folder (default <root>/sessions/under_autonomy)')
    parser.add_argument('--results', help='page folder (default <root>/docs/results)')
    parser.add_argument('--seeds', type=positive(int), default=5,
                        help='seeds 1..N per operator profile (1 and 2 are the tuning seeds)')
    parser.add_argument('--workers', type=positive(int), default=os.cpu_count() or 2)
    parser.add_argument('--rtf', type=positive(float), default=6.0)
    parser.add_argument('--domain', type=int, default=160, help='first ROS_DOMAIN_ID used')
    parser.add_argument('--force', action='store_true', help='re-run recorded sessions too')
    args = parser.parse_args(argv)
    root = os.path.abspath(args.root)
    out_dir = os.path.abspath(args.out or os.path.join(root, 'sessions', 'under_autonomy'))
    results = os.path.abspath(args.results or os.path.join(root, 'docs', 'results'))
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(results, exist_ok=True)
    seeds = tuple(range(1, args.seeds + 1))
    every = trials(seeds, os.path.join(root, 'config', 'commands_under_autonomy'))
    todo = [t for t in every if args.force or not os.path.exists(
        os.path.join(out_dir, t['name'], 'metadata.yaml'))]
    print(f'{len(every)} sessions, {len(todo)} to run, {args.workers} at a time', flush=True)
    started = time.monotonic()
    failed = run_all(root, out_dir, todo, args.workers, args.domain, args.rtf) if todo else []
    minutes = (time.monotonic() - started) / 60 if todo else None
    if failed:
        print(f'{len(failed)} sessions failed: {failed}; no page written', flush=True)
        return 1
    paths = {(t['profile'], t['seed'], t['arm']): os.path.join(out_dir, t['name'])
             for t in every}
    print(f'evaluating {len(paths)} sessions ...', flush=True)
    with ProcessPoolExecutor(args.workers) as pool:
        scored = {path: (report, swept) for path, report, swept in pool.map(
            _scored, [(p, k[2] == 'read') for k, p in paths.items()])}
    rows = {k: session_row(scored[p][0]) for k, p in paths.items()}
    swept = {k[:2]: scored[p][1] for k, p in paths.items() if k[2] == 'read'}
    target = os.path.join(results, 'commands_under_autonomy.md')
    with open(target, 'w', encoding='utf-8') as handle:
        handle.write(page(rows, swept, seeds, args.rtf, minutes))
    print(f'wrote {target}', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
