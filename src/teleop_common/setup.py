"""ament_python build of teleop_common; installs the workspace's config/ into share/."""
from glob import glob
import os

from setuptools import find_packages, setup

PACKAGE = 'teleop_common'
# Parameter files, scenarios, maps and rule bases live at the workspace root (config/) so
# that every node's defaults are in one place; they are installed into this package's
# share/ (the package every node depends on) so the nodes find them without a checkout.
CONFIG = os.path.join('..', '..', 'config')


def config_files(pattern):
    return sorted(glob(os.path.join(CONFIG, pattern)))


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', config_files('*.yaml')),
        ('share/' + PACKAGE + '/config/scenarios', config_files('scenarios/*.yaml')),
        ('share/' + PACKAGE + '/config/fuzzy', config_files('fuzzy/*.fll')),
        ('share/' + PACKAGE + '/config/commands_under_autonomy',
         config_files('commands_under_autonomy/*.yaml')),
        ('share/' + PACKAGE + '/config/maps',
         config_files('maps/*.yaml') + config_files('maps/*.png') + config_files('maps/*.pgm')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Shared-control maintainers',
    maintainer_email='maintainers@users.noreply.sharedcontrolteleoperation.example',
    description='Interface contract, node and parameter helpers, scenarios, maps, fields.',
    license='Apache-2.0',
    tests_require=['pytest'],
)
