"""Small helpers for scripts/run_session.sh (python -m teleop_sessions.session_tool ...)."""
from collections import Counter
import fnmatch
import json
import os
import shutil
import sys
import time

import yaml

from intent_inference.filter import PROFILES
from teleop_common.param_spec import check_overrides, file_values, node_defaults, \
    ParameterError
from teleop_common.paths import installed_config_dir
from teleop_common.scenario import load_scenario, ScenarioError

from teleop_common.scenario import leg_plan


def first_goal(scenario_path, seed):
    """Name of the goal of the task's first leg (the operator-assigned goal)."""
    scenario = load_scenario(scenario_path)
    if scenario.task is None:
        return scenario.goals[0][0] if scenario.goals else ''
    return scenario.goals[leg_plan(scenario, int(seed))[0][0]][0]


def task_legs(scenario, seed):
    """The goal names of a loaded scenario's task legs, in order (empty without a task)."""
    if scenario.task is None:
        return []
    return [scenario.goals[goal][0] for goal, _, _ in leg_plan(scenario, int(seed))]


def copy_scenario(source, directory):
    """Copy a scenario into a session folder as scenario.yaml, with its map file (and the
    map's image) beside it, so that the session can be evaluated on its own."""
    with open(source, encoding='utf-8') as handle:
        data = yaml.safe_load(handle)
    map_file = (data.get('world') or {}).get('map')
    if map_file:
        map_path = map_file if os.path.isabs(map_file) else os.path.join(
            os.path.dirname(os.path.abspath(source)), map_file)
        with open(map_path, encoding='utf-8') as handle:
            image = yaml.safe_load(handle)['image']
        image_path = image if os.path.isabs(image) else os.path.join(
            os.path.dirname(map_path), image)
        shutil.copy(map_path, os.path.join(directory, 'map.yaml'))
        shutil.copy(image_path, os.path.join(directory, os.path.basename(image_path)))
        with open(os.path.join(directory, 'map.yaml'), encoding='utf-8') as handle:
            map_data = yaml.safe_load(handle)
        map_data['image'] = os.path.basename(image_path)
        with open(os.path.join(directory, 'map.yaml'), 'w', encoding='utf-8') as handle:
            yaml.safe_dump(map_data, handle, sort_keys=False)
        data['world']['map'] = 'map.yaml'
    with open(os.path.join(directory, 'scenario.yaml'), 'w', encoding='utf-8') as handle:
        yaml.safe_dump(data, handle, sort_keys=False)


def unreachable_goals(scenario):
    """A line for each goal the robot cannot drive to from its start on the map the
    simulator publishes, as the planners inflate it: such a leg is given up after
    ``leg_give_up`` seconds of driving, and its intent figures mean nothing."""
    # Imported here: scipy's is half a second of every other subcommand's start.
    from teleop_common.distance_field import FieldConfig, MapUnusable, PlanningGrid
    sim = file_values(os.path.join(installed_config_dir(), 'husky_sim.yaml'), 'husky_sim')
    grid = scenario.world.rasterise(sim['map_resolution'])
    cfg = FieldConfig()
    try:
        planning = PlanningGrid(grid, cfg)
    except MapUnusable as exc:
        return [str(exc)]
    start = scenario.spec.robot.start
    home = planning.component(start.x, start.y)
    return [f'goal {name} ({x}, {y}) cannot be reached from robot.start: no free path '
            f'{2 * cfg.robot_radius:g} m wide joins them on the map'
            for name, x, y in scenario.goals if planning.component(x, y) != home]


# (node, parameter (a pattern: every operator profile's), the control mixer's limit it must
# stay within): the mixer drops every command beyond its limits (counted in its log), so a
# source set faster drives in fits.
COMMAND_LIMITS = (
    ('sim_operator', '*.speed', 'max_linear'), ('sim_operator', '*.max_angular', 'max_angular'),
    ('navigator', 'v_max', 'max_linear'), ('navigator', 'w_max', 'max_angular'),
    ('operator_console', 'max_linear', 'max_linear'),
    ('operator_console', 'max_angular', 'max_angular'),
    ('keyboard_teleop', 'max_linear', 'max_linear'),
    ('keyboard_teleop', 'max_angular', 'max_angular'))


def check_params(paths):
    """Check users' parameter files against the nodes' parameters (raises ParameterError
    naming the file and the parameter); returns every node's values with the files'
    over the defaults, later files winning."""
    values = node_defaults()
    for path in paths:
        for node, changed in check_overrides(path, values).items():
            values[node].update(changed)
    return values


def commands_beyond_the_mixer(values):
    """A line for each command source set faster than the control mixer lets through."""
    mixer = values['control_mixer']
    return [f'{node} {name} {values[node][name]:g} is above control_mixer {limit} '
            f'{mixer[limit]:g}: the mixer drops every command beyond it'
            for node, pattern, limit in COMMAND_LIMITS
            for name in fnmatch.filter(values[node], pattern)
            if values[node][name] > mixer[limit]]


def add_params(directory, paths):
    """Copy parameter files into the session folder (params/NN-name) and list them in its
    session.yaml as params_files; returns the copies' paths, in order."""
    os.makedirs(os.path.join(directory, 'params'), exist_ok=True)
    copies = []
    for k, path in enumerate(paths, 1):
        relative = os.path.join('params', f'{k:02d}-{os.path.basename(path)}')
        shutil.copy(path, os.path.join(directory, relative))
        copies.append(relative)
    info_path = os.path.join(directory, 'session.yaml')
    with open(info_path, encoding='utf-8') as handle:
        info = yaml.safe_load(handle) or {}
    info['params_files'] = copies
    with open(info_path, 'w', encoding='utf-8') as handle:
        yaml.safe_dump(info, handle, sort_keys=False)
    return [os.path.join(directory, c) for c in copies]


def unmatched(endpoints, answers):
    """What DDS has not matched yet: ``endpoints`` {node: {'publishers': [topic],
    'subscriptions': [topic]}} as the ROS graph shows the session's nodes, ``answers``
    {node: its endpoints_matched counts (node_runner.matched_counts)}. An endpoint is
    matched once it has as many peers as the graph shows nodes at the other end."""
    publishers, subscribers = Counter(), Counter()
    for seen in endpoints.values():
        publishers.update(set(seen['publishers']))
        subscribers.update(set(seen['subscriptions']))
    out = [f'{name}: not in the graph yet' for name in answers if name not in endpoints]
    for name, counts in answers.items():
        if counts is None:
            out.append(f'{name}: no endpoints_matched answer')
            continue
        for kind, peers in (('publishers', subscribers), ('subscriptions', publishers)):
            for topic, matched in counts[kind].items():
                if matched < peers[topic]:
                    out.append(f'{name}: {topic} {kind[:-1]} matched with {matched} of '
                               f'{peers[topic]}')
    return out


def _graph_endpoints(node, names):
    """{name: its publishers' and subscriptions' topics} of those of ``names`` in the graph."""
    out = {}
    for name, namespace in node.get_node_names_and_namespaces():
        if name in names:
            try:
                out[name] = {
                    'publishers': [t for t, _ in node.get_publisher_names_and_types_by_node(
                        name, namespace)],
                    'subscriptions': [t for t, _ in node.get_subscriber_names_and_types_by_node(
                        name, namespace)]}
            except RuntimeError:     # rclpy's NodeNameNonExistentError: gone meanwhile
                continue
    return out


def resume(nodes=(), timeout=20.0, when=None, when_timeout=300.0):
    """Resume a paused husky_sim (its sim/pause service) once DDS has matched every
    endpoint of ``nodes`` with every peer the graph shows among them: a message sent before
    would be lost. The expected peers come from this tool's own view of the graph, since a
    node's own view can lag behind its peers'. After ``timeout`` s it resumes anyway,
    saying what is not matched. With ``when`` (a path), it first waits for that file to
    exist (up to ``when_timeout`` s): started beside the nodes, the tool's own start-up
    and discovery overlap theirs."""
    import rclpy
    from rclpy.exceptions import NotInitializedException
    from rclpy.executors import ExternalShutdownException
    from std_srvs.srv import SetBool, Trigger
    from teleop_common.node_runner import MATCHED_SERVICE
    rclpy.init()
    node = None
    try:
        node = rclpy.create_node('session_resume')
        clients = {name: node.create_client(Trigger, f'/{name}/{MATCHED_SERVICE}')
                   for name in nodes}
        pause = node.create_client(SetBool, 'sim/pause')
        if when is not None:
            given_up = time.monotonic() + when_timeout
            while not os.path.exists(when):
                if not rclpy.ok():          # rclpy's own SIGINT/SIGTERM handler shut it down
                    raise KeyboardInterrupt
                if time.monotonic() > given_up:
                    raise OSError(f'{when} did not appear within {when_timeout:g} s')
                time.sleep(0.05)
        deadline = time.monotonic() + timeout
        missing = list(clients)
        while missing and time.monotonic() < deadline:
            answers = _ask(node, clients)
            missing = unmatched(_graph_endpoints(node, set(clients)), answers)
            if missing:
                time.sleep(0.1)
        if missing:
            print(f'[session] resuming after {timeout:g} s with endpoints DDS has not matched: '
                  + '; '.join(missing), file=sys.stderr)
        if not pause.wait_for_service(timeout_sec=timeout):
            raise OSError(f'no sim/pause service after {timeout} s')
        future = pause.call_async(SetBool.Request(data=False))
        rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
        if not future.done() or not future.result().success:
            raise OSError('the simulator did not resume')
    except ExternalShutdownException:
        raise KeyboardInterrupt from None
    # rclpy's errors on a context a signal shut down meanwhile (right after rclpy.init(),
    # creating the node says rclpy is not initialised).
    except (RuntimeError, NotInitializedException):
        if rclpy.ok():
            raise
        raise KeyboardInterrupt from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def _ask(node, clients, timeout=1.0):
    """{name: its endpoints_matched counts, or None (no service yet, no answer within
    ``timeout`` s)} for the clients {name: client}, asked all at once: a request whose
    answer is lost (the service seen before its reply path is matched) costs one wait."""
    import rclpy
    futures = {name: client.call_async(client.srv_type.Request())
               for name, client in clients.items() if client.service_is_ready()}
    deadline = time.monotonic() + timeout
    while not all(f.done() for f in futures.values()) and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    return {name: json.loads(futures[name].result().message)
            if name in futures and futures[name].done() else None for name in clients}


def _typed(value):
    """A number or true/false as such, any other text as text (YAML would read 'off' as a
    boolean)."""
    if value in ('true', 'false'):
        return value == 'true'
    for kind in (int, float):
        try:
            return kind(value)
        except ValueError:
            pass
    return value


def recorded_defaults(pairs=()):
    """session.yaml's record of the installed defaults the evaluator cannot take from a later
    install: whether the intent filter makes a click an update of its own and, for the
    session's ``intent_profile`` (one of the key=value ``pairs``), how it reads path
    lengths."""
    click_update = node_defaults()['intent_filter']['click_update']
    out = [f'intent_click_update={str(bool(click_update)).lower()}']
    profile = dict(p.partition('=')[::2] for p in pairs).get('intent_profile')
    if profile in PROFILES:
        out.append(f'intent_length_lookup={PROFILES[profile].length_lookup}')
    return out


def write_info(path, pairs):
    """session.yaml from key=value pairs (numbers and true/false typed)."""
    info = {}
    for pair in pairs:
        key, _, value = pair.partition('=')
        info[key] = _typed(value)
    with open(path, 'w', encoding='utf-8') as handle:
        yaml.safe_dump(info, handle, sort_keys=False)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        if argv[:1] == ['prepare'] and len(argv) >= 4:
            # prepare SCENARIO SEED SESSION_DIR [k=v ...]: copy the scenario, write
            # session.yaml (an empty fixed_goal becomes the assigned goal), print that goal.
            goal = first_goal(argv[1], argv[2])
            copy_scenario(argv[1], argv[3])
            write_info(os.path.join(argv[3], 'session.yaml'), recorded_defaults(argv[4:])
                       + [f'fixed_goal={goal}' if p == 'fixed_goal=' else p for p in argv[4:]])
            print(goal)
        elif argv[:1] == ['check'] and len(argv) >= 3:
            # check SCENARIO SEED [PARAMS_FILE ...]: everything a session is refused for
            # before it starts (one process: each costs a second of imports), a warning
            # for goals it cannot drive to; prints the goals of the task's legs (nothing:
            # no task).
            warnings = commands_beyond_the_mixer(check_params(argv[3:]))
            scenario = load_scenario(argv[1])
            for line in warnings + unreachable_goals(scenario):
                print(f'[session] warning: {line}', file=sys.stderr)
            print(' '.join(task_legs(scenario, argv[2])))
        elif argv[:2] == ['resume', '--when'] and len(argv) >= 3:
            # resume --when FILE [NODE ...]: the same, once FILE exists.
            resume(argv[3:], when=argv[2])
        elif argv[:1] == ['resume']:
            # resume [NODE ...]: start simulated time once those nodes' endpoints match.
            resume(argv[1:])
        elif argv[:2] == ['params', 'add'] and len(argv) > 3:
            print('\n'.join(add_params(argv[2], argv[3:])))
        else:
            print('usage: session_tool prepare SCENARIO SEED DIR [k=v ...] | '
                  'resume [--when FILE] [NODE ...] | '
                  'check SCENARIO SEED [PARAMS_FILE ...] | params add DIR FILE...',
                  file=sys.stderr)
            return 2
    except ParameterError as exc:
        print(exc, file=sys.stderr)
        return 2
    except (ScenarioError, OSError, KeyError) as exc:
        print(exc, file=sys.stderr)
        return 1
    except KeyboardInterrupt:       # a session stopped while it started (resume --when)
        return 130
    return 0


if __name__ == '__main__':
    sys.exit(main())
