"""Which laser scans cannot be used."""
import math

import pytest

from teleop_common.laser import scan_problem


@pytest.mark.parametrize('ranges, angle_min, step, frame, problem', [
    ([1.0, 2.0], -0.1, 0.1, 'laser', None),
    ([], -0.1, 0.1, 'laser', 'empty'),
    ([1.0], math.nan, 0.1, 'laser', 'geometry'),
    ([1.0], 0.0, 0.0, 'laser', 'geometry'),
    ([1.0], 0.0, 0.1, 'base_link', 'frame'),
])
def test_scans_autonomy_cannot_use_are_named(ranges, angle_min, step, frame, problem):
    assert scan_problem(ranges, angle_min, step, frame, 'laser') == problem
    if problem == 'frame':
        assert scan_problem(ranges, angle_min, step, frame) is None     # frame not checked
