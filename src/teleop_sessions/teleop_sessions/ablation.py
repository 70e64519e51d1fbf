"""The intent ablation: each design choice of the default profile changed on its own.

Re-runs the recorded intent trials offline with every variant of an ablation file
(``config/intent_ablation.yaml``) and writes one table: mean accuracy on the tuning
trials (seeds 1-2) and on the held-out ones (seeds 3 and up), per scenario on the
held-out trials, the log-loss, and a paired Wilcoxon test against the first variant.
"""
import argparse
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
import os
import re
import sys

import numpy as np
import yaml

from teleop_common.cli import positive

from .evaluation import intent_scores, Variant
from .metrics import wilcoxon_text
from .session_data import load_session

TUNING_SEEDS = (1, 2)
# An intent trial's folder: <scenario>-<operator profile>-s<seed> (reproduce.py).
# Scenario and operator names are file names: underscores and digits too (my_room-brisk2-s3).
TRIAL_NAME = re.compile(r'^(?P<scenario>[a-z0-9_]+)-(?P<operator>[a-z0-9_]+)-s(?P<seed>\d+)$')


@dataclass(frozen=True)
class Entry:
    """One row of the ablation: a label and the variant it re-runs."""

    label: str
    variant: Variant


def load_entries(path):
    """The ablation file's entries; ``ValueError`` naming the entry that is wrong."""
    with open(path, encoding='utf-8') as handle:
        data = yaml.safe_load(handle)
    if not isinstance(data, dict) or not isinstance(data.get('variants'), list) \
            or not data['variants']:
        raise ValueError(f'{path}: expected a non-empty list under "variants"')
    entries, labels = [], set()
    for k, item in enumerate(data['variants']):
        where = f'{path}: variants[{k}]'
        if not isinstance(item, dict) or set(item) != {'label', 'variant'}:
            raise ValueError(f'{where}: expected exactly the keys label and variant, got '
                             f'{item!r}')
        label, text = item['label'], item['variant']
        if not isinstance(label, str) or not label or label in labels:
            raise ValueError(f'{where}: label must be a new non-empty text, got {label!r}')
        if not isinstance(text, str):
            raise ValueError(f'{where}: variant must be text, got {text!r}')
        try:
            # Builds the filter's constants: an unknown name or a bad value fails here,
            # not in a worker after minutes of re-runs.
            variant = Variant.parse(f'v{k}:{text}')
        except (TypeError, ValueError) as exc:
            raise ValueError(f'{where} ({label}): {exc}') from None
        labels.add(label)
        entries.append(Entry(label, variant))
    return entries


def trial_paths(folder):
    """The recorded intent trials in ``folder`` (MI trials and other runs are left out)."""
    out = []
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if TRIAL_NAME.match(name) and os.path.exists(os.path.join(path, 'metadata.yaml')):
            out.append(path)
    return out


def _scores(args):
    """(trial name, [(accuracy, log-loss, mean delay) per variant]) of one session."""
    path, variants = args
    return os.path.basename(path), [(m['accuracy'], m['log_loss'], m['mean_delay'])
                                    for m in intent_scores(load_session(path), variants)]


def score_trials(paths, entries, workers=1):
    """{trial name: [(accuracy, log-loss, mean delay) per entry]} over ``paths``."""
    variants = [e.variant for e in entries]
    jobs = [(p, variants) for p in paths]
    if workers <= 1:
        return dict(map(_scores, jobs))
    with ProcessPoolExecutor(workers) as pool:
        return dict(pool.map(_scores, jobs))


def table(scores, entries, tuning_seeds=TUNING_SEEDS, config='config/intent_ablation.yaml'):
    """The ablation as Markdown lines, from :func:`score_trials`' result (``config``: the
    file its variants came from)."""
    if not scores:
        raise ValueError('no intent trials to tabulate')
    split = {'tuning': [], 'held': []}
    for name in sorted(scores):
        match = TRIAL_NAME.match(name)
        if match is None:
            raise ValueError(f'{name!r} is not an intent trial name <scenario>-<operator>-s<seed>')
        held = int(match['seed']) not in tuning_seeds
        split['held' if held else 'tuning'].append((match['scenario'], scores[name]))
    held = split['held']
    scenarios = sorted({s for s, _ in held})
    seeds = sorted({int(TRIAL_NAME.match(n)['seed']) for n in scores} - set(tuning_seeds))

    def mean(rows, k, what=0, digits=1):
        values = [r[k][what] for _, r in rows if np.isfinite(r[k][what])]
        return f'{np.mean(values):.{digits}f}' if values else '-'

    columns = (['change', 'tuning acc. (%)', 'held-out acc. (%)'] + [s.upper() for s in scenarios]
               + ['held-out delay (s)', 'held-out log-loss', 'p (held-out)'])
    lines = ['| ' + ' | '.join(columns) + ' |', '|---|' + '---:|' * (len(columns) - 1)]
    for k, entry in enumerate(entries):
        cells = [mean(held, k)]
        cells += [mean([r for r in held if r[0] == s], k) for s in scenarios]
        cells += [mean(held, k, 2, 2), mean(held, k, 1, 3)]
        cells.append(wilcoxon_text([r[0][0] for _, r in held], [r[k][0] for _, r in held])
                     if k else 'reference')
        label = f'**{entry.label}**' if k == 0 else entry.label
        lines.append(f'| {label} | {mean(split["tuning"], k)} | ' + ' | '.join(cells) + ' |')
    header = [
        '# Intent ablation: each design choice of the default on its own', '',
        f'Every row re-runs the same recorded trials offline with one change from the first '
        f'row: {len(split["tuning"])} tuning trials (seeds '
        f'{", ".join(map(str, tuning_seeds))}, which chose the default) and '
        f'{len(held)} held-out trials (seeds {", ".join(map(str, seeds)) or "-"}), the '
        'per-scenario columns on the held-out trials. Accuracy: the share of the time the '
        'estimate names the true goal; delay: mean time from a change of goal to its '
        'recognition, per segment; log-loss: mean -log10 P(true goal); p: paired '
        'Wilcoxon signed-rank test of the held-out accuracies against the first row. '
        'Regenerate with `python -m teleop_sessions.ablation --sessions DIR'
        + ('' if config == 'config/intent_ablation.yaml' else f' --config {config}')
        + f'` (the variants are data: `{config}`).', '']
    return header + lines + ['']


def grid_lines(tuning, reference, label, workers):
    """Markdown lines: the grid search's best five on ``tuning`` and where the reference
    (mean tuning accuracy ``reference``, named ``label``) stands among its configurations."""
    # reproduce imports this module, so its grid is imported when asked for.
    from .reproduce import grid_scores
    variants, grid = grid_scores(tuning, workers, sys.stderr)
    ranked = sorted(zip(grid, [v.describe() for v in variants]), reverse=True)
    above = int(np.count_nonzero(grid > reference + 1e-9))
    out = ['', f'Grid search over {len(variants)} configurations on the {len(tuning)} tuning '
           f'trials: {label} scores {reference:.2f} %, {above} configurations above it; the '
           'best five:', '']
    return out + [f'- {score:.2f} %: {text}' for score, text in ranked[:5]]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--sessions', required=True, nargs='+', metavar='DIR',
                        help='folders of recorded intent trials (<scenario>-<operator>-s<seed>'
                        '), for example the shipped operators and others on the same seeds')
    parser.add_argument('--config', default=os.path.join(
        os.environ.get('SHARED_CONTROL_ROOT', '.'), 'config', 'intent_ablation.yaml'))
    parser.add_argument('--out', help='Markdown file to write (default: print)')
    parser.add_argument('--workers', type=positive(int), default=os.cpu_count() or 2)
    parser.add_argument('--grid', action='store_true',
                        help='also run the grid search of reproduce_thesis_table.sh on the '
                        'tuning trials and say where the first variant stands in it (about '
                        '2 minutes per trial minute on one core, shared by the workers)')
    args = parser.parse_args(argv)
    try:
        entries = load_entries(args.config)
    except (OSError, ValueError) as exc:
        print(f'error: {exc}', file=sys.stderr)
        return 2
    paths, names = [], {}
    for folder in args.sessions:
        if not os.path.isdir(folder):
            print(f'error: no folder {folder}', file=sys.stderr)
            return 2
        found = trial_paths(folder)
        if not found:
            print(f'error: no intent trials in {folder}', file=sys.stderr)
            return 2
        for path in found:
            name = os.path.basename(path)
            if name in names:
                print(f'error: trial {name} is in both {names[name]} and {folder}',
                      file=sys.stderr)
                return 2
            names[name] = folder
        paths += found
    tuning = [p for p in paths
              if int(TRIAL_NAME.match(os.path.basename(p))['seed']) in TUNING_SEEDS]
    if args.grid and not tuning:
        seeds = ', '.join(map(str, TUNING_SEEDS))
        print(f'error: --grid needs tuning trials (seeds {seeds}), none in '
              f'{" ".join(args.sessions)}', file=sys.stderr)
        return 2
    print(f'{len(entries)} variants on {len(paths)} trials ...', file=sys.stderr, flush=True)
    scores = score_trials(paths, entries, args.workers)
    root = os.environ.get('SHARED_CONTROL_ROOT', '.')
    config = os.path.relpath(os.path.abspath(args.config), os.path.abspath(root))
    text = '\n'.join(table(scores, entries, config=args.config if config.startswith('..')
                           else config))
    if args.grid:
        reference = float(np.mean([scores[os.path.basename(p)][0][0] for p in tuning]))
        text += '\n' + '\n'.join(grid_lines(tuning, reference, entries[0].label, args.workers))
    if args.out:
        with open(args.out, 'w', encoding='utf-8') as handle:
            handle.write(text)
        print(f'wrote {args.out}', file=sys.stderr)
    else:
        print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
