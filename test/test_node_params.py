"""Every node's config/<node>.yaml gives a valid default for each declared parameter."""
import os

import pytest

from intent_inference import intent_filter_node
from mi_control import control_mixer_node, expert_planner_node, mi_controller_node, \
    navigator_node
from sim_bridge import husky_sim_node
from teleop_operator import console_node, keyboard_teleop_node, sim_operator_node, \
    task_script_node
from teleop_sessions import session_recorder_node
from teleop_common.param_spec import defaults_for

CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'config')
NODES = [husky_sim_node, intent_filter_node, console_node, control_mixer_node, expert_planner_node,
         keyboard_teleop_node, mi_controller_node, navigator_node, session_recorder_node,
         sim_operator_node, task_script_node]


@pytest.mark.parametrize('module', NODES, ids=lambda m: m.NODE_NAME)
def test_yaml_defaults_cover_every_declared_parameter(module):
    values = defaults_for(module.NODE_NAME, module.PARAMS,
                          os.path.join(CONFIG, module.NODE_NAME + '.yaml'))
    assert set(values) == {p.name for p in module.PARAMS}
    names = [p.name for p in module.PARAMS]
    assert len(names) == len(set(names))
    for spec in module.PARAMS:
        assert spec.description.strip(), spec.name
