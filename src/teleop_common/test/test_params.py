"""Parameter specifications: YAML defaults checked against declarations and ranges."""
import pytest

from teleop_common.param_spec import defaults_for, Param, ParameterError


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
