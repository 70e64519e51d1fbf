"""Offline evaluation speed: recorded sessions re-evaluated, in multiples of real time,
against reading the same bags with rosbags (the independent reader) in the same run.

Per session, the median of ``--repeats`` runs in this process of:
- the baseline: rosbags opening the bag and deserialising every message of the topics the
  evaluation reads;
- the evaluator's reader (``load_session``: the bag, session.yaml, the scenario, the map);
- one intent filter re-run with the live node's profile, its path model built and the
  events in its order, and what building those adds (the planning grid, the fields
  loaded from the cache, the events ordered);
- the whole default report (``evaluate``: four filter profiles, the live comparison, the
  MI metrics and, for a session with an MI, its open-loop re-run);
and, as a user runs it, what ``scripts/evaluate.sh SESSION --no-plots`` runs after its
set-up check (``python -m teleop_sessions.evaluate_cli``) in a fresh process (median of
as many runs): the time it reports (bag to report) and the process's wall time, which
adds Python's start-up and imports. Run through ``scripts/bench_eval.sh``.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
from teleop_common.cli import positive

from .evaluation import DEFAULT_VARIANTS, evaluate, live_variant, replay_intent
from .session_data import load_session, NEEDED

TARGET = 300.0      # x real time, SPEC section 6


def read_with_rosbags(path):
    """Every message of the evaluation's topics, deserialised by rosbags; returns the count."""
    store = get_typestore(Stores.ROS2_JAZZY)
    count = 0
    with Reader(path) as reader:
        wanted = [c for c in reader.connections if c.topic in NEEDED]
        for connection, _, raw in reader.messages(connections=wanted):
            store.deserialize_cdr(raw, connection.msgtype)
            count += 1
    return count


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def fresh_process(path):
    """(reported seconds, wall seconds) of ``evaluate_cli --no-plots`` in a new process."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        done = subprocess.run([sys.executable, '-m', 'teleop_sessions.evaluate_cli', path,
                               '--no-plots', '--out', out], capture_output=True, text=True,
                              check=False)
        wall = time.perf_counter() - start
    found = re.search(r'evaluated in ([0-9.]+) s', done.stdout)
    if done.returncode != 0 or found is None:
        raise RuntimeError(f'evaluate_cli failed on {path}: {done.stderr[-2000:]}')
    return float(found.group(1)), wall


def measure(path, repeats):
    """One row of figures (seconds) for the session folder ``path``."""
    session = load_session(path)
    live = live_variant(session) or DEFAULT_VARIANTS[0]
    cache = {}
    replay_intent(session, live, cache=cache)
    evaluate(session)                       # warms the field cache and the imports
    fresh = [fresh_process(path) for _ in range(repeats)]
    replay = median_time(lambda: replay_intent(session, live, cache=cache), repeats)
    return {
        'session': os.path.basename(os.path.normpath(path)),
        'duration': session.duration,
        'messages': read_with_rosbags(path),
        'rosbags': median_time(lambda: read_with_rosbags(path), repeats),
        'load': median_time(lambda: load_session(path), repeats),
        'replay': replay,
        'paths': median_time(lambda: replay_intent(session, live, cache={}), repeats) - replay,
        'report': median_time(lambda: evaluate(session), repeats),
        'fresh': statistics.median(r for r, _ in fresh),
        'fresh_wall': statistics.median(w for _, w in fresh),
        'live': live.name,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('sessions', nargs='+', help='recorded session folders '
                        '(scripts/bench_eval.sh records two when none is given)')
    parser.add_argument('--repeats', type=positive(int), default=5,
                        help='runs per figure (the median is given)')
    args = parser.parse_args(argv)
    for path in args.sessions:
        if not os.path.isfile(os.path.join(path, 'metadata.yaml')):
            parser.error(f'{path} is not a recorded session (no metadata.yaml in it)')
    rows = []
    for path in args.sessions:
        print(f'[bench_eval] timing {path}', file=sys.stderr, flush=True)
        rows.append(measure(path, args.repeats))
    print(f'Medians of {args.repeats} runs; target >= {TARGET:.0f}x real time (SPEC section 6)')
    print()
    print('| session | simulated (s) | messages read | baseline: rosbags reads them (ms) | '
          'evaluator reads the session (ms) | building path models, ordering events (ms) | '
          'one filter re-run (ms) | whole report (ms) | whole report, x real time | '
          'evaluate_cli, fresh process: reported (ms) | x real time | process wall with '
          'start-up (s) |')
    print('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|')
    for r in rows:
        whole = r['load'] + r['report']
        print(f"| {r['session']} | {r['duration']:.1f} | {r['messages']} | "
              f"{r['rosbags'] * 1e3:.0f} | {r['load'] * 1e3:.0f} | {r['paths'] * 1e3:.0f} | "
              f"{r['replay'] * 1e3:.0f} ({r['live']}, {r['duration'] / r['replay']:.0f}x) | "
              f"{whole * 1e3:.0f} | {r['duration'] / whole:.0f}x | {r['fresh'] * 1e3:.0f} | "
              f"{r['duration'] / r['fresh']:.0f}x | {r['fresh_wall']:.1f} |")
    print()
    print('Whole report: the evaluator reading the session, then the default report (the '
          'profiles ' + ', '.join(v.name for v in DEFAULT_VARIANTS) + ' re-run, the live '
          'comparison, the MI metrics, the MI re-run where the session had one); no plots.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
