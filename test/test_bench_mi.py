"""scripts/bench_mi.sh runs and prints its latency rows, the click's among them (a benchmark
is not run by the suite otherwise)."""
import os
import subprocess

from ros_harness import WORKSPACE


def test_the_mi_benchmark_times_commands_and_clicks():
    run = subprocess.run([os.path.join(WORKSPACE, 'scripts', 'bench_mi.sh'), '--count', '20',
                          '--clicks', '4', '--click-period', '0.5'],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    rows = {line.split(' | ')[0].lstrip('| '): line.strip('|').split(' | ')[1:]
            for line in run.stdout.splitlines() if line.startswith('| /')}
    mixer = rows['/teleop/cmd_vel -> control_mixer -> /cmd_vel (2 hops)']
    assert int(mixer[0]) == 20
    click, own = (v for k, v in rows.items() if k.startswith('/clicked_point'))
    assert int(click[0]) == 4 and int(own[0]) == 4, run.stdout
    # With click_update false a click joins the first update stamped more than
    # click_latency (0.2 s) after it; by default it is an update of its own, made when it
    # arrives.
    assert float(click[1]) >= 200.0, click
    assert float(own[1]) < float(click[1]) / 2, run.stdout
