"""Intent-filter benchmark on the ERL arena map, against the original's planner-per-goal way.

For N goals (3, 10, 100, 1000 by default) at random free places of the arena:
- distance-field build time (total and per goal);
- the filter step alone and the whole estimator update (field lookups, angles, filter),
  for the original's constants (boir) and the default progress profile (no angle term;
  it ranks tied goals), and the node's /pose callback (message in, belief and goal out;
  markers off and on; back to back, and each after a 50 ms wait as the live node's, which
  the machine runs cold); a click with click_update, right after an update and 50 ms on;
- two baselines in the same run, on the same inflated planning grid with scipy's
  Dijkstra: one search per goal per update, as the original called move_base's planner
  once per goal per update; and the honest one, a single search from the robot's cell per
  update, which gives all N path lengths at once.
Then, for 10 goals, the same against the map's size: square crops of the arena about its
centre (``--map-sizes``, in cells of the map, up to the whole 2024 x 2024): planning grid
preparation, field build per goal, update and both baselines. Medians and 99th
percentiles. Run through ``scripts/bench_intent.sh``.
"""
import argparse
import math
import statistics
import sys
import time

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from teleop_common.cli import positive
from teleop_common.map_io import load_map_yaml, OccupancyMap
from teleop_common.paths import resolve_config_path

from teleop_common.distance_field import DistanceFields, FieldConfig, PlanningGrid
from .estimator import IntentEstimator, make_params, Paths
from .filter import angle_observation, GoalFilter
from .goals import GoalSet


# The live node's wait between poses (20 Hz), and how many calls are timed after it.
IDLE = 0.05
IDLE_CALLS = 100


def percentile(values, q):
    return float(np.percentile(np.asarray(values), q))


def grid_graph(planning):
    """The planning grid's free cells as an 8-connected weighted graph."""
    free, index, res = planning.free, planning.index, planning.resolution
    h, w = free.shape
    rows, cols, weights = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        src = (slice(0, h - dr), slice(max(0, -dc), w - max(0, dc)))
        dst = (slice(dr, h), slice(max(0, dc), w - max(0, -dc)))
        both = free[src] & free[dst]
        a, b = index[src][both], index[dst][both]
        rows += [a, b]
        cols += [b, a]
        weights += [np.full(len(a), res * math.hypot(dr, dc))] * 2
    n = planning.free_count
    return coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)).tocsr()


def random_free_points(planning, n, rng):
    rows, cols = np.nonzero(planning.labels == planning.main_component)
    pick = rng.choice(len(rows), size=n, replace=len(rows) < n)
    return np.array([planning.cell_center(r, c) for r, c in zip(rows[pick], cols[pick])])


def trajectory(planning, n, rng, step=0.02):
    """A robot-like path: 1 m/s at 50 Hz through free space, turning away from walls."""
    x, y = random_free_points(planning, 1, rng)[0]
    yaw = rng.uniform(-math.pi, math.pi)
    out = []
    while len(out) < n:
        nx, ny = x + step * math.cos(yaw), y + step * math.sin(yaw)
        if planning.free[planning.cell(nx, ny)]:
            x, y = nx, ny
            yaw += rng.normal(0.0, 0.02)
        else:
            yaw += rng.uniform(0.5, math.pi)
        out.append((x, y, yaw))
    return np.array(out)


def time_calls(fn, args_list):
    out = []
    for args in args_list:
        start = time.perf_counter()
        fn(*args)
        out.append(time.perf_counter() - start)
    return out


def baselines(planning, graph, goal_xy, positions, seconds):
    """Per update (s): one Dijkstra search per goal (the original's planner call per goal),
    and one search from the robot giving every goal's length; median over the updates that
    fit in ``seconds`` (at least 3), and their count."""
    goal_nodes = [planning.snap[planning.cell(x, y)] for x, y in goal_xy]
    per_goal, single = [], []
    budget_end = time.perf_counter() + seconds
    for x, y, _ in positions:
        robot = planning.snap[planning.cell(x, y)]
        start = time.perf_counter()
        for goal in goal_nodes:
            dijkstra(graph, indices=robot)[goal]
        per_goal.append(time.perf_counter() - start)
        start = time.perf_counter()
        dijkstra(graph, indices=robot)[goal_nodes]
        single.append(time.perf_counter() - start)
        if len(per_goal) >= 3 and time.perf_counter() > budget_end:
            break
    return statistics.median(per_goal), statistics.median(single), len(per_goal)


def running_estimator(profile, goals, fields, click_update=False):
    """An estimator of ``profile`` at 50 Hz on ``goals`` and their ``fields``."""
    est = IntentEstimator(make_params(profile), rate=50.0, click_update=click_update)
    est.set_goals(goals)
    est.set_paths(Paths(fields, 25.0), goals)
    return est


def estimator_updates(profile, goals, fields, positions):
    """Times (s) of ``profile``'s estimator update along ``positions``."""
    est = running_estimator(profile, goals, fields)
    return time_calls(est.pose, [(x, y, yaw, 0.02 * k) for k, (x, y, yaw) in enumerate(positions)])


def click_times(goals, fields, positions, idle):
    """Times (s) of a click with ``click_update`` (IntentEstimator.click, its own update),
    one on each goal in turn between updates along ``positions``, each ``idle`` seconds
    after the update before it."""
    est = running_estimator('progress', goals, fields, click_update=True)
    times = []
    for k, (x, y, yaw) in enumerate(positions):
        est.pose(x, y, yaw, 0.02 * k)
        if idle:
            time.sleep(idle)
        gx, gy = goals.xy[k % len(goals)]
        start = time.perf_counter()
        est.click(gx, gy, 0.02 * k + 0.01)
        times.append(time.perf_counter() - start)
    return times


def crop(grid, size):
    """The ``size`` x ``size`` cells of ``grid`` about its centre (all of it if smaller)."""
    h, w = grid.data.shape
    r0, c0 = max((h - size) // 2, 0), max((w - size) // 2, 0)
    data = grid.data[r0:r0 + size, c0:c0 + size]
    return OccupancyMap(data, grid.resolution, grid.origin_x + c0 * grid.resolution,
                        grid.origin_y + r0 * grid.resolution)


def by_map_size(grid, cfg, sizes, n, updates, seconds, rng):
    """Rows of the map-size table."""
    rows = []
    for size in sizes:
        part = crop(grid, size)
        start = time.perf_counter()
        planning = PlanningGrid(part, cfg)
        prep = time.perf_counter() - start
        goals = GoalSet.from_points(random_free_points(planning, n, rng))
        start = time.perf_counter()
        fields = DistanceFields.build(part, goals.xy, cfg, planning)
        build = time.perf_counter() - start
        positions = trajectory(planning, updates, rng)
        update = statistics.median(estimator_updates('progress', goals, fields, positions))
        per_goal, single, runs = baselines(planning, grid_graph(planning), goals.xy,
                                           positions, seconds)
        rows.append(dict(cells=part.data.shape, free=planning.free_count, prep=prep,
                         per_goal=build / n, update=update, base=per_goal, single=single,
                         runs=runs))
        print(f'  {size} cells: {planning.free_count} free planning cells, progress update '
              f'{update * 1e6:.0f} us', flush=True)
    return rows


def node_callback_times(goals, paths, positions, markers, idle=0.0):
    """The intent_filter node's /pose callback, in process, on a fabricated stream, each
    call ``idle`` seconds after the last returned (the live node waits between poses)."""
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from teleop_common.ros_convert import to_stamp, yaw_to_quaternion

    from .intent_filter_node import IntentFilterNode

    context = rclpy.Context()
    rclpy.init(context=context, args=['--ros-args', '-p', "scenario:=''", '-p',
                                      f'marker_rate:={50.0 if markers else 0.0}', '-p',
                                      'status_period:=0.0', '-p', 'update_rate:=50.0'])
    node = IntentFilterNode(context=context)
    try:
        node.estimator.set_goals(goals)
        node.estimator.set_paths(paths, goals)
        times = []
        for k, (x, y, yaw) in enumerate(positions):
            msg = PoseStamped()
            msg.header.frame_id = 'map'
            msg.header.stamp = to_stamp(0.02 * k)
            msg.pose.position.x, msg.pose.position.y = float(x), float(y)
            msg.pose.orientation = yaw_to_quaternion(float(yaw))
            # The message info rclpy passes with each message: its DDS send time.
            info = {'source_timestamp': time.time_ns()}
            if idle:
                time.sleep(idle)
            start = time.perf_counter()
            node._on_pose(msg, info)
            times.append(time.perf_counter() - start)
        return times
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--goals', type=positive(int), nargs='+', default=[3, 10, 100, 1000])
    parser.add_argument('--updates', type=positive(int), default=2000, help='updates timed per N')
    parser.add_argument('--baseline-seconds', type=positive(float), default=20.0,
                        help='time budget of the planner-per-goal baseline per N')
    parser.add_argument('--map-sizes', type=positive(int), nargs='*',
                        default=[256, 512, 1024, 2024],
                        help='square crops of the arena (cells) for the map-size table; '
                        'none to leave it out')
    args = parser.parse_args(argv)
    rng = np.random.default_rng(7)
    map_path = resolve_config_path('config/maps/erl_arena.yaml')
    grid = load_map_yaml(map_path)
    cfg = FieldConfig()
    start = time.perf_counter()
    planning = PlanningGrid(grid, cfg)
    prep = time.perf_counter() - start
    graph = grid_graph(planning)
    print(f'ERL arena {grid.width}x{grid.height} at {grid.resolution} m; planning grid '
          f'{planning.shape[1]}x{planning.shape[0]} at {planning.resolution:g} m, '
          f'{planning.free_count} free cells (prepared in {prep:.2f} s); robot radius '
          f'{cfg.robot_radius} m', flush=True)
    rows, clicks = [], None
    for n in args.goals:
        goals = GoalSet.from_points(random_free_points(planning, n, rng))
        start = time.perf_counter()
        fields = DistanceFields.build(grid, goals.xy, cfg, planning)
        build = time.perf_counter() - start
        positions = trajectory(planning, args.updates, rng)
        obs = [(angle_observation(x, y, yaw, goals.xy), fields.lookup(x, y), 0.25 * k)
               for k, (x, y, yaw) in enumerate(positions)]
        step = {profile: time_calls(GoalFilter(goals.xy, make_params(profile)).update, obs)
                for profile in ('boir', 'progress')}
        update = {profile: estimator_updates(profile, goals, fields, positions)
                  for profile in ('boir', 'progress')}
        paths = Paths(fields, 25.0)
        callback = node_callback_times(goals, paths, positions[:500], False)
        idle = node_callback_times(goals, paths, positions[:IDLE_CALLS], False, IDLE)
        callback_markers = node_callback_times(goals, paths, positions[:200], True) \
            if n <= 100 else None
        baseline, single, runs = baselines(planning, graph, goals.xy, positions,
                                           args.baseline_seconds)
        row = dict(n=n, build=build, per_goal=build / n,
                   step=statistics.median(step['boir']),
                   step_p=statistics.median(step['progress']),
                   step_p99=percentile(step['progress'], 99),
                   update=statistics.median(update['boir']),
                   update_p=statistics.median(update['progress']),
                   update_p99=percentile(update['progress'], 99),
                   cb=statistics.median(callback), cb99=percentile(callback, 99),
                   cbi=statistics.median(idle), cbi99=percentile(idle, 99),
                   cbm=statistics.median(callback_markers) if callback_markers else None,
                   base=baseline, base_runs=runs, single=single)
        if clicks is None:
            clicks = {gap: statistics.median(click_times(goals, fields, positions[:IDLE_CALLS],
                                                         gap)) for gap in (0.0, IDLE)}
        rows.append(row)
        print(f'  N={n}: fields {build:.2f} s, progress update {row["update_p"] * 1e6:.0f} us, '
              f'baselines {row["base"] * 1e3:.1f} / {row["single"] * 1e3:.1f} ms '
              f'({runs} updates)', flush=True)
    sizes = by_map_size(grid, cfg, args.map_sizes, 10, min(args.updates, 1000),
                        min(args.baseline_seconds, 5.0), rng) if args.map_sizes else []
    print()
    print('| N | field build (s) | per goal (ms) | filter step boir / progress median '
          '(p99 progress) (us) | update boir / progress median (p99 progress) (us) '
          '| node callback median / p99 (us) | node callback after 50 ms idle, median / '
          'p99 (us) | markers published too (us) '
          '| baseline: planner per goal (ms/update) | baseline: one search per update '
          '(ms/update) | speed-up vs planner per goal | speed-up vs one search |')
    print('|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|')
    for r in rows:
        markers = f'{r["cbm"] * 1e6:.0f}' if r['cbm'] is not None else '-'
        print(f'| {r["n"]} | {r["build"]:.2f} | {r["per_goal"] * 1e3:.1f} | '
              f'{r["step"] * 1e6:.1f} / {r["step_p"] * 1e6:.1f} ({r["step_p99"] * 1e6:.1f}) | '
              f'{r["update"] * 1e6:.0f} / {r["update_p"] * 1e6:.0f} '
              f'({r["update_p99"] * 1e6:.0f}) | {r["cb"] * 1e6:.0f} / {r["cb99"] * 1e6:.0f} | '
              f'{r["cbi"] * 1e6:.0f} / {r["cbi99"] * 1e6:.0f} | '
              f'{markers} | {r["base"] * 1e3:.1f} (median of {r["base_runs"]}) | '
              f'{r["single"] * 1e3:.1f} | {r["base"] / r["update_p"]:.0f}x | '
              f'{r["single"] / r["update_p"]:.0f}x |')
    print()
    print('Robot path: 1 m/s through free space, one update per 2 cm. Update: field lookups + '
          'angles + filter step (IntentEstimator.pose; progress also ranks tied goals). '
          'Node callback (default profile): PoseStamped in, belief (and '
          'goal on change) published; markers are published at marker_rate (2 Hz by '
          'default), their cost is the column beside. Baselines: Dijkstra on the same '
          'graph, no early exit (an A* with early exit would do about half). After 50 ms '
          'idle: each call made after a 50 ms sleep, as the live node waits for the next '
          '/pose (20 Hz), against the calls back to back in the column before; what it adds '
          'is the machine running the same code cold.')
    if clicks is not None:
        print()
        print(f'A click with click_update (IntentEstimator.click, its own update, '
              f'{rows[0]["n"]} goals), median: {clicks[0.0] * 1e6:.0f} us right after an '
              f'update, {clicks[IDLE] * 1e6:.0f} us {IDLE * 1e3:.0f} ms after it.')
    if sizes:
        print()
        print('| map (cells) | planning grid free cells | planning grid prepared (s) | field '
              'build per goal (ms) | update, progress, median (us) | baseline: planner per '
              'goal (ms/update) | baseline: one search per update (ms/update) | speed-up vs '
              'planner per goal | speed-up vs one search |')
        print('|---|---:|---:|---:|---:|---:|---:|---:|---:|')
        for r in sizes:
            print(f'| {r["cells"][1]} x {r["cells"][0]} | {r["free"]} | {r["prep"]:.2f} | '
                  f'{r["per_goal"] * 1e3:.1f} | {r["update"] * 1e6:.0f} | '
                  f'{r["base"] * 1e3:.1f} (median of {r["runs"]}) | {r["single"] * 1e3:.2f} | '
                  f'{r["base"] / r["update"]:.0f}x | {r["single"] / r["update"]:.0f}x |')
        print()
        print('Map size: 10 goals; square crops of the arena about its centre, at its 0.025 m '
              'cells (planning grid at 0.1 m); the update reads four cells per field (the '
              'default\'s bilinear lookup), whatever the map\'s size.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
