"""Offline evaluation of one session bag or a folder of them (scripts/evaluate.sh).

For each session folder: evaluation.json, evaluation.md, belief.png and mi.png beside the
bag (or under --out). For a folder of sessions: the same for each, plus summary.json and
summary.md of all of them. Re-runs the intent filter variants given with --variant (by
default progress, boir, thesis and euclidean), the session's MI controller, and the MI
variants given with --mi-variant, open loop on the recorded inputs, without DDS.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

from teleop_common.map_io import load_map_yaml, MapError

from .bag import BagInUse
from .evaluation import _onsets, DEFAULT_VARIANTS, evaluate, NoMap, parse_mi_variant, \
    truth_from_file, TruthError, Variant
from .plots import belief_plot, mi_plot
from .reproduce import _ms, THESIS
from .session_data import load_session


def _fmt(value, digits=2, unit=''):
    if value is None:
        return '-'
    if isinstance(value, float):
        return f'{value:.{digits}f}{unit}'
    return f'{value}{unit}'


def _at(times):
    """' (at 12.5, 30.1 s)' for a list of times, '' for none."""
    return f" (at {', '.join(f'{t:.1f}' for t in times)} s)" if times else ''


def markdown(report):
    """A short Markdown summary of one session's report."""
    info = report['session']
    lines = [f"# Session {info.get('name', os.path.basename(report['bag']))}", '',
             f"Scenario {info.get('scenario', '?')}, operator {info.get('profile', '?')} "
             f"(seed {info.get('seed', '?')}), MI {info.get('mi', '?')}; "
             f"{report['duration']:.1f} s simulated"
             + (f"; true goals from {report['truth_file']}" if report.get('truth_file')
                else '') + '.', '']
    if report['intent']:
        lines += ['| filter | accuracy (%) | mean delay (s) | unrecognised | log-loss | '
                  'updates |', '|---|---:|---:|---:|---:|---:|']
        for name, r in report['intent'].items():
            lines.append(f"| {name} ({r['config']}) | {_fmt(r['accuracy'], 1)} | "
                         f"{_fmt(r['mean_delay'])} | {r['unrecognised_segments']} | "
                         f"{_fmt(r['log_loss'], 3)} | {r['updates']} |")
        match = report.get('live_vs_offline')
        if match:
            lines += ['', f"Offline re-run ({match['variant']}) against the live beliefs: "
                          f"{match['offline_updates']} / {match['live_updates']} updates, "
                          f"largest difference {match['max_abs_difference']:.2e}."]
    mi = report.get('mi') or {}
    if mi:
        loa = ', '.join(f'{k} {v:.1f} s' for k, v in mi['time_in_loa'].items())
        reactions = ', '.join(f"{r['degradation']} at {r['start']:.1f} s: "
                              f"{_fmt(r['reaction'], 1, ' s')}" for r in mi['reactions'])
        lines += ['', '| completion (s) | robot switches | operator switches | false switches '
                      '| collisions | time in LOA |', '|---:|---:|---:|---:|---:|---|',
                  f"| {_fmt(mi['completion_time'], 1)} | {mi['robot_switches']} | "
                  f"{mi['operator_switches']} | {mi['false_switches']} | {mi['collisions']} | "
                  f'{loa} |']
        if mi.get('legs_not_reached'):
            lines += ['', f"Not reached in the recording (a leg the operator gave up, or a "
                          f"recording that ended first): "
                          f"{', '.join(mi['legs_not_reached'])}; so no completion time."]
        if reactions:
            lines += ['', f'Reaction to degradation: {reactions}.']
        if mi.get('variants'):
            lines.append('')
        for name, v in (mi.get('variants') or {}).items():
            lines.append(variant_line(name, v))
    return '\n'.join(lines) + '\n'


def scenario_table(reports):
    """Markdown lines: per scenario, the sessions' intent accuracy and delay (mean ± SD)
    beside the thesis' (human operators), for a set of sessions such as a person's trials;
    empty when no session has a true goal."""
    groups = {}
    for r in reports:
        if r['intent'].get('live', {}).get('accuracy') is not None:
            groups.setdefault(r['session'].get('scenario', '?'), []).append(r)
    if not groups:
        return []
    lines = ['| scenario | sessions | operators | thesis acc. (%) | thesis delay (s) | '
             'live acc. (%) | live delay (s) | boir acc. (%) | boir delay (s) |',
             '|---|---:|---|---:|---:|---:|---:|---:|---:|']
    for scenario, rows in sorted(groups.items()):
        thesis = THESIS.get(scenario)
        cells = ['-', '-'] if thesis is None else [
            f'{m:.2f} ± {sd:.2f}' if m is not None else '-'
            for m, sd in (thesis[1], thesis[2] or (None, None))]
        for name in ('live', 'boir'):
            got = [row['intent'].get(name) for row in rows]
            cells += [_ms([g['accuracy'] for g in got if g]),
                      _ms([g['mean_delay'] for g in got if g], 2)]
        operators = ', '.join(sorted({str(row['session'].get('profile', '?')) for row in rows}))
        lines.append(f'| {scenario} | {len(rows)} | {operators} | ' + ' | '.join(cells) + ' |')
    return lines


def variant_line(name, v):
    at = ', '.join(f'{t:.1f} s' for t in v['switches']) or 'none'
    return (f"MI variant {name}: {len(v['switches'])} robot-initiated switches ({at}) in "
            f"{v['samples']} samples, open loop.")


def summary_lines(report):
    """A few lines for the terminal at the end of a session."""
    out = []
    for name in ('live', 'boir', 'euclidean'):
        r = report['intent'].get(name)
        if r:
            delays = ', '.join(f"{d['goal']} {d['delay']:.1f} s"
                               + ('' if d['recognised'] else ' (never recognised)')
                               for d in r['segments'])
            out.append(f"  intent {name:<9} accuracy {_fmt(r['accuracy'], 1, ' %')}, "
                       f"delays {delays or '-'}, log-loss {_fmt(r['log_loss'], 3)}")
    mi = report.get('mi') or {}
    if mi:
        out.append(f"  MI: {mi['robot_switches']} robot-initiated and "
                   f"{mi['operator_switches']} operator switches, {mi['false_switches']} "
                   f"false{_at(mi.get('false_switch_times'))}, {mi['collisions']} collisions, "
                   f"task done in "
                   f"{_fmt(mi['completion_time'], 1, ' s')}"
                   + (f" (not reached: {', '.join(mi['legs_not_reached'])})"
                      if mi.get('legs_not_reached') else ''))
        out += ['  ' + variant_line(name, v) for name, v in (mi.get('variants') or {}).items()]
    return out


def evaluate_one(path, variants, out_dir, plots, mi_variants=(), truth=None, grid=None):
    start = time.perf_counter()
    session = load_session(path)
    if grid is not None:
        session.grid = grid
    if truth:
        session.truth = truth_from_file(truth, session)
    report, runs, segs = evaluate(session, variants, mi_variants=mi_variants)
    if truth:
        report['truth_file'] = os.path.abspath(truth)
    compute = time.perf_counter() - start
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, 'evaluation.json'), 'w', encoding='utf-8') as handle:
        json.dump(report, handle, indent=1, sort_keys=True)
        handle.write('\n')
    with open(os.path.join(out_dir, 'evaluation.md'), 'w', encoding='utf-8') as handle:
        handle.write(markdown(report))
    if plots:
        title = report['session'].get('name', os.path.basename(path))
        run = runs.get('live') if runs.get('live') is not None and len(runs['live'].times) \
            else next(iter(runs.values()), None)
        clicks = [e[2][2] for e in session.events if e[0] == 'click']
        if run is not None:
            belief_plot(os.path.join(out_dir, 'belief.png'), run, segs, title, clicks)
        mi_plot(os.path.join(out_dir, 'mi.png'), session, title, _onsets(session))
    return report, compute, time.perf_counter() - start


def session_folders(path):
    if os.path.isfile(path):
        raise ValueError(f"{path} is a file: give the bag's folder (the one with "
                         'metadata.yaml)')
    if not os.path.isdir(path):
        raise ValueError(f'no session folder {path}')
    if os.path.exists(os.path.join(path, 'metadata.yaml')):
        return [path]
    if any(name.endswith('.mcap') for name in os.listdir(path)):
        raise ValueError(f'{path} has .mcap files but no metadata.yaml, so it is not a '
                         'rosbag2 bag (`ros2 bag reindex` writes one)')
    return sorted(os.path.join(path, d) for d in os.listdir(path)
                  if os.path.exists(os.path.join(path, d, 'metadata.yaml')))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('paths', nargs='+', help='session folders or folders of sessions')
    parser.add_argument('--variant', action='append', default=[],
                        help='name:key=value,... e.g. fast:profile=thesis,delta=0.1 '
                             '(repeatable; default: boir, thesis, euclidean)')
    parser.add_argument('--mi-variant', action='append', default=[],
                        help='name:controller=C,key=value,... (keys: rule_base, alpha, '
                             'init_samples, threshold, holdoff, task_margin): the switches '
                             'it would make, open loop (repeatable)')
    parser.add_argument('--out', help='write results here instead of beside each bag')
    parser.add_argument('--no-plots', action='store_true')
    parser.add_argument('--summary', action='store_true', help='print a short summary')
    parser.add_argument('--truth', help="a YAML list of {t, goal}: the true goal from t s "
                        "after the session's start, for one session without a simulated "
                        "operator (a person, a real robot); replaces any recorded truth")
    parser.add_argument('--map', dest='map_file', metavar='MAP_YAML',
                        help='a map_server map (YAML and image) to plan the paths on, for '
                        'bags recorded without /map (a real robot, another tool); replaces '
                        'any recorded map')
    args = parser.parse_args(argv)
    grid = None
    if args.map_file:
        try:
            grid = load_map_yaml(args.map_file)
        except MapError as exc:
            parser.error(f'--map: {exc}')
    try:
        variants = tuple(Variant.parse(v) for v in args.variant) or DEFAULT_VARIANTS
        mi_variants = tuple(parse_mi_variant(v) for v in args.mi_variant)
    except ValueError as exc:
        parser.error(str(exc))
    try:
        folders = [f for p in args.paths for f in session_folders(p)]
    except ValueError as exc:
        parser.error(str(exc))
    if not folders:
        parser.error(f'no session bags (metadata.yaml) under {args.paths}')
    if args.truth and len(folders) != 1:
        parser.error(f'--truth is for one session, got {len(folders)}')
    if args.truth and not os.path.isfile(args.truth):
        parser.error(f'--truth: no file {args.truth}')
    reports, total_sim, total_compute, skipped, failed = [], 0.0, 0.0, [], []
    for k, folder in enumerate(folders):
        out = os.path.join(args.out, os.path.basename(folder)) if args.out else folder
        try:
            report, compute, wall = evaluate_one(folder, variants, out, not args.no_plots,
                                                 mi_variants, args.truth, grid)
        except TruthError as exc:
            print(f'evaluate: --truth {exc}', file=sys.stderr)
            return 2
        except BagInUse as exc:
            print(f'[evaluate] skipped: {exc}', file=sys.stderr, flush=True)
            skipped.append(folder)
            continue
        except ValueError as exc:
            # A bag this evaluation cannot use; the others are still evaluated.
            hint = ('; give the map with --map MAP_YAML (or only variants with '
                    'path_model=euclidean)') if isinstance(exc, NoMap) else ''
            print(f'[evaluate] not evaluated: {exc}{hint}', file=sys.stderr, flush=True)
            failed.append(folder)
            continue
        reports.append(report)
        total_sim += report['duration']
        total_compute += compute
        if len(folders) > 1:
            print(f'[{k + 1}/{len(folders)}] {os.path.basename(folder)}: '
                  f"{report['duration']:.0f} s in {compute:.2f} s", flush=True)
        if args.summary:
            print(f'[evaluate] {folder} ({report["duration"]:.1f} s simulated)')
            for line in summary_lines(report):
                print(line)
            if report['repaired_messages']:
                print(f"  (recovered {report['repaired_messages']} messages of a bag left "
                      'by a killed recorder)')
            print(f'  results: {out}/evaluation.md, evaluation.json'
                  + ('' if args.no_plots else ', belief.png, mi.png'))
    if not reports:
        return 1
    speed = total_sim / max(total_compute, 1e-9)
    print(f'[evaluate] {len(reports)} session(s), {total_sim:.1f} s simulated, evaluated '
          f'in {total_compute:.2f} s without plots: {speed:.0f}x real time'
          + (f'; {len(skipped)} still being recorded, skipped' if skipped else '')
          + (f'; {len(failed)} could not be evaluated' if failed else ''))
    if len(folders) > 1:
        base = args.out or (args.paths[0] if len(args.paths) == 1 else '.')
        with open(os.path.join(base, 'summary.json'), 'w', encoding='utf-8') as handle:
            json.dump(reports, handle, indent=1, sort_keys=True)
            handle.write('\n')
        table = scenario_table(reports)
        with open(os.path.join(base, 'summary.md'), 'w', encoding='utf-8') as handle:
            if table:
                handle.write('# Per scenario\n\n' + '\n'.join(table) + '\n\n')
            handle.write('\n'.join(markdown(r) for r in reports))
        accuracy = [r['intent'].get('live', {}).get('accuracy') for r in reports]
        accuracy = [a for a in accuracy if a is not None]
        if accuracy:
            print(f'[evaluate] live accuracy {np.mean(accuracy):.1f} +- '
                  f'{np.std(accuracy):.1f} % over {len(accuracy)} sessions')
        if table:
            print('[evaluate] per scenario (written to summary.md):\n' + '\n'.join(table))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
