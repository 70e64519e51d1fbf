"""ament_python build of teleop_operator."""
import glob

from setuptools import find_packages, setup

PACKAGE = 'teleop_operator'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/web', glob.glob('web/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Shared-control maintainers',
    maintainer_email='maintainers@users.noreply.sharedcontrolteleoperation.example',
    description='Simulated operator, keyboard teleoperation and the browser console.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'sim_operator = teleop_operator.sim_operator_node:main',
            'keyboard_teleop = teleop_operator.keyboard_teleop_node:main',
            'operator_console = teleop_operator.console_node:main',
            'task_script = teleop_operator.task_script_node:main',
        ],
    },
)
