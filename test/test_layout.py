"""The package layout holds: dependencies point one way, every import is declared in its
package.xml, QoS profiles are built in one place, MI proper stays small."""
import ast
import glob
import os
import re
import xml.etree.ElementTree as ET

import pytest

from ros_harness import WORKSPACE

SRC = os.path.join(WORKSPACE, 'src')
PACKAGES = ('teleop_common', 'sim_bridge', 'intent_inference', 'mi_control',
            'teleop_operator', 'teleop_sessions')
# Which workspace packages each may use: everything -> teleop_common; sessions -> the
# ROS-free cores of intent and MI; nothing -> sim_bridge, teleop_operator, teleop_sessions.
ALLOWED = {
    'teleop_common': set(),
    'sim_bridge': {'teleop_common'},
    'intent_inference': {'teleop_common'},
    'mi_control': {'teleop_common'},
    'teleop_operator': {'teleop_common'},
    'teleop_sessions': {'teleop_common', 'intent_inference', 'mi_control'},
}
# Python modules and the rosdep keys that provide them; None: PyPI only (named in a
# package.xml comment and installed from requirements.txt).
KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'cv2': 'python3-opencv',
        'yaml': 'python3-yaml', 'pydantic': 'python3-pydantic',
        'matplotlib': 'python3-matplotlib', 'pybullet': 'python3-pybullet-pip',
        'pybullet_data': 'python3-pybullet-pip', 'pybullet_utils': 'python3-pybullet-pip',
        'aiohttp': 'python3-aiohttp',
        'skfmm': None, 'fuzzylite': None, 'mcap': None, 'rosbags': None, 'playwright': None}
PYPI_NAMES = {'skfmm': 'scikit-fmm', 'fuzzylite': 'pyfuzzylite', 'mcap': 'mcap',
              'rosbags': 'rosbags', 'playwright': 'playwright'}
ROS = re.compile(r'^(rclpy|rcl_interfaces|ament_index_python|builtin_interfaces|\w+_msgs|'
                 r'\w+_srvs)$')


def imports(package):
    """Top-level modules imported by a package's code (not its tests)."""
    found = set()
    for path in glob.glob(os.path.join(SRC, package, package, '*.py')):
        with open(path, encoding='utf-8') as handle:
            tree = ast.parse(handle.read(), path)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                found |= {alias.name.split('.')[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                found.add(node.module.split('.')[0])
    return found


def manifest(package):
    path = os.path.join(SRC, package, 'package.xml')
    root = ET.parse(path).getroot()
    with open(path, encoding='utf-8') as handle:
        text = handle.read()
    return {e.text for e in root.iter('exec_depend')}, text


@pytest.mark.parametrize('package', PACKAGES)
def test_dependencies_point_one_way_and_are_declared(package):
    used = imports(package)
    workspace = (used & set(PACKAGES)) - {package}
    assert workspace <= ALLOWED[package], f'{package} imports {workspace - ALLOWED[package]}'
    declared, text = manifest(package)
    missing = sorted(m for m in workspace | {m for m in used if ROS.match(m)}
                     if m not in declared)
    assert not missing, f'{package}/package.xml does not declare {missing}'
    for module in used & set(KEYS):
        if KEYS[module]:
            assert KEYS[module] in declared, f'{package}/package.xml lacks {KEYS[module]}'
        else:
            assert PYPI_NAMES[module] in text, f'{package}/package.xml does not name ' \
                f'{PYPI_NAMES[module]}'


def test_nothing_outside_the_simulator_imports_it():
    for package in PACKAGES:
        if package != 'sim_bridge':
            assert 'sim_bridge' not in imports(package), package
    for path in glob.glob(os.path.join(SRC, '*', 'test', '*.py')):
        if os.sep + 'sim_bridge' + os.sep not in path:
            with open(path, encoding='utf-8') as handle:
                assert 'sim_bridge' not in handle.read(), path


def test_qos_profiles_are_built_only_in_the_contract():
    contract = os.path.join(SRC, 'teleop_common', 'teleop_common', 'contract.py')
    offenders = []
    for path in glob.glob(os.path.join(SRC, '*', '*', '*.py')) + \
            glob.glob(os.path.join(WORKSPACE, 'test', '*.py')):
        with open(path, encoding='utf-8') as handle:
            text = handle.read()
        if path not in (contract, os.path.abspath(__file__)) and \
                ('QoSProfile(' in text or 'qos_profile_sensor_data' in text):
            offenders.append(os.path.relpath(path, WORKSPACE))
    assert offenders == []


def test_mi_control_is_mi_proper():
    lines = sum(len(open(p, encoding='utf-8').read().splitlines())
                for p in glob.glob(os.path.join(SRC, 'mi_control', 'mi_control', '*.py')))
    assert lines <= 1800, f'src/mi_control holds {lines} lines of code'
    # The operator tools and the session tools live in their own packages.
    names = {os.path.basename(p) for p in glob.glob(os.path.join(SRC, 'mi_control',
                                                                 'mi_control', '*.py'))}
    assert not names & {'operator.py', 'keyboard.py', 'bag.py', 'evaluation.py',
                        'session_recorder_node.py'}
