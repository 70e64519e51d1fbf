"""session.yaml values keep their meaning: 'off' stays a word, numbers become numbers."""
import yaml

from teleop_sessions.session_tool import write_info


def test_session_info_types(tmp_path):
    path = tmp_path / 'session.yaml'
    write_info(str(path), ['mi=off', 'seed=3', 'real_time_factor=6.0', 'camera=false',
                           'intent_profile=progress', 'fixed_goal='])
    info = yaml.safe_load(path.read_text())
    assert info == {'mi': 'off', 'seed': 3, 'real_time_factor': 6.0, 'camera': False,
                    'intent_profile': 'progress', 'fixed_goal': ''}
