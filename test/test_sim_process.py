"""husky_sim start-up and shut-down: bad input refused with a message, clean exits."""
import os
import signal
import subprocess

import pytest
from rosgraph_msgs.msg import Clock

from ros_harness import CLOCK, NodeProcess, Probe

HERE = os.path.dirname(os.path.abspath(__file__))


def test_bad_scenario_exits_non_zero_naming_file_and_field(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: bad\nworld:\n  bounds: [-5, -5, 5, 5]\n  boxes:\n'
                   '    - {center: [1, 1], size: [1, "wide"]}\nrobot:\n  start: {x: 0, y: 0}\n')
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': str(bad), 'camera_enabled': False})
    assert sim.wait(timeout=30) != 0
    out = sim.output()
    assert f'{bad}: world.boxes[0].size[1]: Input should be a valid number' in out


def test_missing_scenario_file_exits_non_zero(tmp_path):
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': str(tmp_path / 'none.yaml')})
    assert sim.wait(timeout=30) != 0
    assert 'none.yaml: cannot read scenario file' in sim.output()


def test_out_of_range_parameter_is_refused():
    sim = NodeProcess('sim_bridge', 'husky_sim', {'real_time_factor': -2.0})
    assert sim.wait(timeout=30) != 0
    out = sim.output()
    assert "parameter 'real_time_factor'" in out and '[0.0, 1000.0]' in out


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_good_start_runs_until_signalled_then_exits_cleanly(sig):
    scenario = os.path.join(HERE, 'scenarios', 'facing_wall.yaml')
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': scenario,
                                                  'real_time_factor': 0.0})
    probe = Probe()
    try:
        clock = probe.subscribe('/clock', Clock, CLOCK)
        probe.wait_for(lambda: len(clock) > 10, 30, '/clock')
        assert sim.proc.poll() is None
    finally:
        probe.close()
    assert sim.stop(sig) == 0
    out = sim.output()
    assert 'Traceback' not in out, out[-2000:]
    assert "scenario 'facing_wall'" in out


def test_duration_ends_the_run_with_success():
    scenario = os.path.join(HERE, 'scenarios', 'facing_wall.yaml')
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': scenario, 'duration': 2.0,
                                                  'real_time_factor': 0.0,
                                                  'camera_enabled': False})
    assert sim.wait(timeout=60) == 0


def test_run_script_starts_the_installed_node():
    script = os.path.join(os.path.dirname(HERE), 'scripts', 'run_sim.sh')
    out = subprocess.run([script, '--ros-args', '-p', 'duration:=1.0', '-p',
                          'real_time_factor:=0.0', '-p', 'camera_enabled:=false'],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    log = out.stdout + out.stderr
    assert "scenario 'wall_and_boxes'" in log and 'publishing /clock 100 Hz' in log
    assert 'stopped at t=1.00 s' in log


def test_run_script_help_describes_the_parameters_and_a_stray_argument_is_refused():
    script = os.path.join(os.path.dirname(HERE), 'scripts', 'run_sim.sh')
    out = subprocess.run([script, '--help'], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.startswith('Usage: run_sim.sh [--ros-args')
    assert 'real_time_factor (float, [0.0, 1000.0]; default' in out.stdout
    out = subprocess.run([script, '-p', 'duration:=1.0'], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2
    assert "run_sim.sh: expected --ros-args -p name:=value ... (or --help), got '-p'" \
        in out.stderr
