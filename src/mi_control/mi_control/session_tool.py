"""Small helpers for scripts/run_session.sh (python -m mi_control.session_tool ...)."""
import sys

import yaml

from sim_bridge.scenario import load_scenario, ScenarioError

from .operator import leg_plan


def first_goal(scenario_path, seed):
    """Name of the goal of the task's first leg (the operator-assigned goal)."""
    scenario = load_scenario(scenario_path)
    if scenario.task is None:
        return scenario.goals[0][0] if scenario.goals else ''
    return scenario.goals[leg_plan(scenario, int(seed))[0][0]][0]


def write_info(path, pairs):
    """session.yaml from key=value pairs (numbers and booleans typed)."""
    info = {}
    for pair in pairs:
        key, _, value = pair.partition('=')
        info[key] = yaml.safe_load(value) if value else ''
    with open(path, 'w', encoding='utf-8') as handle:
        yaml.safe_dump(info, handle, sort_keys=False)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        if argv[:1] == ['first-goal'] and len(argv) == 3:
            print(first_goal(argv[1], argv[2]))
        elif argv[:1] == ['write-info'] and len(argv) >= 2:
            write_info(argv[1], argv[2:])
        else:
            print('usage: session_tool first-goal SCENARIO SEED | write-info FILE k=v ...',
                  file=sys.stderr)
            return 2
    except ScenarioError as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
