"""Parameter specifications: YAML defaults checked against declarations and ranges."""
import os

import pytest

from teleop_common.param_spec import check_overrides, defaults_for, file_values, \
    node_defaults, Param, ParameterError, require_at_most

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def test_yaml_with_unknown_or_missing_parameter_is_refused(tmp_path):
    specs = (Param('rate', float, 'r', 0.0, 10.0), Param('mode', str, 'm', choices=('a', 'b')))
    path = tmp_path / 'n.yaml'
    path.write_text('n:\n  ros__parameters:\n    rate: 1.0\n    mode: a\n    extra: 3\n')
    with pytest.raises(ParameterError, match=r"unknown parameter\(s\) for n: \['extra'\]"):
        defaults_for('n', specs, str(path))
    path.write_text('n:\n  ros__parameters:\n    rate: 1.0\n')
    with pytest.raises(ParameterError, match=r"no default for parameter\(s\) \['mode'\]"):
        defaults_for('n', specs, str(path))
    path.write_text('n:\n  ros__parameters:\n    rate: 11.0\n    mode: a\n')
    with pytest.raises(ParameterError,
                       match=r"'rate': 11.0 is not allowed; expected \[0.0, 10.0\]"):
        defaults_for('n', specs, str(path))


def test_check_converts_and_refuses():
    rate = Param('rate', float, 'r', 0.0, 10.0)
    assert rate.check(3) == 3.0
    with pytest.raises(ParameterError, match='expected float'):
        rate.check(True)
    with pytest.raises(ParameterError, match='finite'):
        rate.check(float('nan'))
    with pytest.raises(ParameterError, match="expected one of 'a', 'b'"):
        Param('mode', str, 'm', choices=('a', 'b')).check('c')
    with pytest.raises(ParameterError, match='expected int'):
        Param('n', int, 'n', 0, 5).check(2.5)


SPECS = {'op': {'speed': 0.4, 'seed': 1, 'expert.noise': 0.1},
         'filter': {'beta': -1.0, 'seed': 1, 'mode': 'a'}}


def test_user_parameter_file_is_checked_against_each_node(tmp_path):
    path = tmp_path / 'mine.yaml'
    path.write_text('/op:\n  ros__parameters:\n    speed: 1\n    expert: {noise: 0.5}\n'
                    '/**:\n  ros__parameters:\n    seed: 4\n    use_sim_time: true\n')
    # The shipped defaults: one section per node, the robot description is none.
    shipped = node_defaults(CONFIG)
    assert {'sim_operator', 'intent_filter', 'husky_sim'} <= set(shipped)
    assert 'robot' not in shipped and shipped['sim_operator']['novice.speed'] == 0.38
    assert check_overrides(str(path), SPECS) == {
        'op': {'speed': 1.0, 'expert.noise': 0.5, 'seed': 4, 'use_sim_time': True},
        'filter': {'seed': 4, 'use_sim_time': True}}
    # What ROS applies to one node: its own section and /**, in file order.
    assert file_values(str(path), 'filter') == {'seed': 4, 'use_sim_time': True}
    assert file_values(str(path), 'other') == {'seed': 4, 'use_sim_time': True}


@pytest.mark.parametrize('text, message', [
    ('opp:\n  ros__parameters:\n    speed: 1.0\n', "section 'opp' names no node"),
    ('op:\n  ros__parameters:\n    sped: 1.0\n', "no parameter 'sped' in op"),
    ('op:\n  ros__parameters:\n    expert: {nois: 1.0}\n', "no parameter 'expert.nois'"),
    ('/**:\n  ros__parameters:\n    sped: 1.0\n', "/\\*\\*: no parameter 'sped'"),
    ('op:\n  ros__parameters:\n    speed: fast\n', r"op: parameter 'speed': expected float"),
    ('/**:\n  ros__parameters:\n    seed: 1.5\n', r"/\*\*: parameter 'seed': expected int"),
    ('filter:\n  ros__parameters:\n    mode: 2\n', r"parameter 'mode': expected str"),
    ('op:\n  speed: 1.0\n', "section 'op': expected ros__parameters"),
    ('- op\n', 'expected <node>: ros__parameters'),
    ('op: [\n', 'not valid YAML'),
])
def test_bad_user_parameter_file_is_refused_naming_what_is_wrong(tmp_path, text, message):
    path = tmp_path / 'mine.yaml'
    path.write_text(text)
    with pytest.raises(ParameterError, match=message):
        check_overrides(str(path), SPECS)


def test_a_nodes_parameters_are_described_with_their_ranges_and_defaults(capsys):
    from teleop_common.describe import describe, main
    from teleop_common.paths import installed_config_dir
    lines = describe('husky_sim', installed_config_dir()).splitlines()
    at = lines.index('  real_time_factor (float, [0.0, 1000.0]; default 1.0)')
    assert lines[at + 1].strip().startswith('Simulated seconds per wall second')
    assert "  map_frame (str; default 'map')" in lines
    assert main(['no_such_node']) == 2
    assert "no installed node 'no_such_node'" in capsys.readouterr().err


def test_a_count_or_a_duration_must_be_above_zero():
    import argparse
    from teleop_common.cli import positive
    assert positive(int)('3') == 3 and positive(float)('0.5') == 0.5
    for kind, text, says in ((int, '0', 'expected a whole number above 0'),
                             (int, '2.5', "expected a whole number, got '2.5'"),
                             (float, '-1', 'expected a number above 0'),
                             (float, 'inf', 'expected a number above 0')):
        with pytest.raises(argparse.ArgumentTypeError, match=says):
            positive(kind)(text)


def test_a_start_above_its_top_is_refused_naming_both():
    require_at_most({'start': 0.4, 'top': 0.4}, 'start', 'top', 'm/s')
    with pytest.raises(ParameterError, match=r"parameter 'start': 0.5 m/s is above top "
                                             r"\(0.4 m/s\)"):
        require_at_most({'start': 0.5, 'top': 0.4}, 'start', 'top', 'm/s')
