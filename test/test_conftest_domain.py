"""The test run's DDS domain is its own, whatever ROS_DOMAIN_ID the shell has."""
import os
import subprocess
import sys

CONFTEST = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'conftest.py')


def domain_with(**env):
    """The ROS_DOMAIN_ID the test conftest sets, run in a shell with ``env``."""
    shell = {k: v for k, v in os.environ.items()
             if k not in ('ROS_DOMAIN_ID', 'TEST_ROS_DOMAIN_ID')}
    shell.update(env)
    run = subprocess.run(
        [sys.executable, '-c', f'import os, runpy; runpy.run_path({CONFTEST!r}); '
                               'print(os.environ["ROS_DOMAIN_ID"])'],
        capture_output=True, text=True, env=shell, timeout=30, check=True)
    return run.stdout.strip()


def test_a_users_domain_or_an_empty_one_is_not_joined():
    for value in ('0', ''):
        domain = domain_with(ROS_DOMAIN_ID=value)
        assert domain.isdigit() and 1 <= int(domain) <= 100, (value, domain)


def test_test_ros_domain_id_chooses_it():
    assert domain_with(ROS_DOMAIN_ID='0', TEST_ROS_DOMAIN_ID='42') == '42'
    assert domain_with(TEST_ROS_DOMAIN_ID='') != ''
