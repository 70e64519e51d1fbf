"""ament_python build of sim_bridge."""
from setuptools import find_packages, setup

PACKAGE = 'sim_bridge'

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
    description='PyBullet Husky simulator publishing laser, pose, camera, map and clock.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'husky_sim = sim_bridge.husky_sim_node:main',
        ],
    },
)
