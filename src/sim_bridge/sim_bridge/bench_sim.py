"""Simulator benchmark: real-time factor achieved headless, with baselines from the same run.

Rows: empty room and ERL arena, camera on and off, at ``real_time_factor: 0`` with the
default sensor rates. For each row: the husky_sim node as a process (what a user runs, DDS
publishing included), and the same configuration stepped in-process without ROS (the
simulation core alone). Also the physics step cost of the ERL arena as one merged mesh
against the same cells as separate boxes (the layout the mesh replaces).
Run through ``scripts/bench_sim.sh``.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
from teleop_common.cli import positive
from teleop_common.paths import resolve_config_path
from teleop_common.scenario import load_scenario

from .bullet import connect, load_urdf, pybullet_data
from .runner import RunnerConfig, SimRunner
from .sim_core import add_static_mesh, static_meshes

STOPPED = re.compile(r'stopped at t=([\d.]+) s after ([\d.]+) s wall')
LOADED = re.compile(r'loaded in ([\d.]+) s')


def node_run(scenario, camera, duration):
    exe = os.path.join(get_package_prefix('sim_bridge'), 'lib', 'sim_bridge', 'husky_sim')
    args = [exe, '--ros-args', '-p', f'scenario:={scenario}', '-p', 'real_time_factor:=0.0',
            '-p', f'duration:={duration}', '-p', f'camera_enabled:={str(camera).lower()}',
            '-p', 'status_period:=0.0']
    out = subprocess.run(args, capture_output=True, text=True, timeout=600)
    text = out.stdout + out.stderr
    stopped, loaded = STOPPED.search(text), LOADED.search(text)
    if out.returncode != 0 or not stopped or not loaded:
        raise RuntimeError(f'husky_sim failed (exit {out.returncode}):\n{text[-2000:]}')
    return float(stopped.group(1)) / float(stopped.group(2)), float(loaded.group(1))


def core_run(scenario, camera, duration):
    runner = SimRunner(load_scenario(scenario), RunnerConfig(camera_enabled=camera), seed=1)
    try:
        start = time.perf_counter()
        while runner.time < duration - 1e-9:
            runner.step()
        return runner.time / (time.perf_counter() - start)
    finally:
        runner.close()


def step_cost(world, as_mesh, steps):
    """Median seconds per physics step with the robot driving through the world."""
    client = connect()
    client.setAdditionalSearchPath(pybullet_data.getDataPath())
    client.setGravity(0, 0, 0)
    if as_mesh:
        for mesh in static_meshes(world):
            add_static_mesh(client, *mesh)
    else:
        for box in world.solid_boxes():
            shape = client.createCollisionShape(
                client.GEOM_BOX, halfExtents=[box.sx / 2, box.sy / 2, box.height / 2])
            client.createMultiBody(0, shape, -1, [box.cx, box.cy, box.height / 2])
    robot = load_urdf(client, 'husky/husky.urdf', [12.7, -15.8, 0.0])
    times = []
    for _ in range(steps):
        client.resetBaseVelocity(robot, [0.5, 0.0, 0.0], [0.0, 0.0, 0.3])
        start = time.perf_counter()
        client.stepSimulation()
        times.append(time.perf_counter() - start)
    client.disconnect()
    return statistics.median(times)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=positive(int), default=3,
                        help='runs per row (median kept)')
    parser.add_argument('--duration', type=positive(float), default=20.0,
                        help='simulated seconds per run')
    args = parser.parse_args(argv)
    rows = []
    print(f'husky_sim at real_time_factor 0, {args.duration:g} s simulated per run, median '
          f'of {args.repeats}', flush=True)
    for name in ('empty_room', 'erl_arena'):
        path = resolve_config_path(f'config/scenarios/{name}.yaml')
        for camera in (True, False):
            node = [node_run(path, camera, args.duration) for _ in range(args.repeats)]
            core = [core_run(path, camera, args.duration) for _ in range(args.repeats)]
            row = (name, 'on' if camera else 'off',
                   statistics.median(r for r, _ in node), statistics.median(core),
                   statistics.median(t for _, t in node))
            rows.append(row)
            print(f'  {name:<11} camera {row[1]:<3}: node RTF {row[2]:7.2f}, core RTF '
                  f'{row[3]:7.2f}, load {row[4]:.2f} s', flush=True)
    print()
    print('| world | camera | node real-time factor | core (no ROS) | node / core | '
          'load (s) |')
    print('|---|---|---:|---:|---:|---:|')
    for name, cam, node_rtf, core_rtf, load in rows:
        print(f'| {name} | {cam} | {node_rtf:.2f} | {core_rtf:.2f} | '
              f'{node_rtf / core_rtf:.2f} | {load:.2f} |')
    erl = load_scenario(resolve_config_path('config/scenarios/erl_arena.yaml')).world
    mesh = step_cost(erl, True, 2000)
    boxes = step_cost(erl, False, 300)
    print()
    print(f'ERL arena physics step ({len(erl.solid_boxes())} merged boxes): one mesh '
          f'{mesh * 1e6:.0f} us, separate boxes {boxes * 1e6:.0f} us, '
          f'{boxes / mesh:.0f}x faster as a mesh')
    return 0


if __name__ == '__main__':
    sys.exit(main())
