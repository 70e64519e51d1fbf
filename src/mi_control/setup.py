"""ament_python build of mi_control."""
from setuptools import find_packages, setup

PACKAGE = 'mi_control'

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
    description='Expert planner, navigator, MI controllers and control mixer.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'control_mixer = mi_control.control_mixer_node:main',
            'expert_planner = mi_control.expert_planner_node:main',
            'mi_controller = mi_control.mi_controller_node:main',
            'navigator = mi_control.navigator_node:main',
        ],
    },
)
