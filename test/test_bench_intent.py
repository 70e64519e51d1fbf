"""scripts/bench_intent.sh runs and prints its table (a benchmark is not run by the suite
otherwise, so a change to the node's callbacks could break it unseen)."""
import os
import subprocess

from ros_harness import WORKSPACE


def test_the_intent_benchmark_prints_a_row_per_goal_count():
    run = subprocess.run([os.path.join(WORKSPACE, 'scripts', 'bench_intent.sh'), '--goals', '3',
                          '--updates', '50', '--baseline-seconds', '0.5'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    rows = [line for line in run.stdout.splitlines() if line.startswith('| 3 |')]
    assert len(rows) == 1
    cells = [c.strip() for c in rows[0].strip('|').split('|')]
    # Every column is filled: field build, filter steps, updates, node callback, markers,
    # both baselines and the speed-up.
    assert len(cells) == 10 and all(cells), cells
    assert cells[-1].endswith('x') and float(cells[-1][:-1]) > 1
