"""ament_python build of teleop_sessions."""
from setuptools import find_packages, setup

PACKAGE = 'teleop_sessions'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Shared-control maintainers',
    maintainer_email='maintainers@users.noreply.sharedcontrolteleoperation.example',
    description='Recorder, replay, offline evaluation, metrics, plots, reproduction.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'session_recorder = teleop_sessions.session_recorder_node:main',
        ],
    },
)
