"""scripts/bench_intent.sh runs and prints its tables (a benchmark is not run by the suite
otherwise, so a change to the node's callbacks could break it unseen)."""
import os
import subprocess

from ros_harness import WORKSPACE


def cells(line):
    return [c.strip() for c in line.strip().strip('|').split('|')]


def test_the_intent_benchmark_prints_a_row_per_goal_count_and_map_size():
    run = subprocess.run([os.path.join(WORKSPACE, 'scripts', 'bench_intent.sh'), '--goals', '3',
                          '--updates', '50', '--baseline-seconds', '0.5', '--map-sizes', '256',
                          '512'], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    rows = [cells(line) for line in run.stdout.splitlines() if line.startswith('| 3 |')]
    assert len(rows) == 1
    # Every column is filled: field build, filter steps, updates, node callback (back to
    # back and after an idle wait), markers, both baselines and both speed-ups.
    assert len(rows[0]) == 12 and all(rows[0]), rows[0]
    clicks = [line for line in run.stdout.splitlines() if line.startswith('A click with')]
    assert len(clicks) == 1 and clicks[0].count(' us') == 2, run.stdout
    assert all(c.endswith('x') and float(c[:-1]) > 1 for c in rows[0][-2:])
    sizes = [cells(line) for line in run.stdout.splitlines()
             if line.startswith('| ') and ' x ' in cells(line)[0]]
    assert [r[0] for r in sizes] == ['256 x 256', '512 x 512'], run.stdout
    assert all(len(r) == 9 and all(r) for r in sizes), sizes
    # A larger part of the map has more free space to plan in.
    assert int(sizes[1][1]) > int(sizes[0][1])
