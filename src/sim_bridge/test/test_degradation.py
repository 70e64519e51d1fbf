"""Degradation events: windows, areas, camera noise and latency."""
import numpy as np
import pytest

from sim_bridge.degradation import Degradation
from teleop_common.scenario import parse_scenario


def events(*specs):
    scen = parse_scenario({'name': 'd', 'world': {'bounds': [-5, -5, 5, 5]},
                           'robot': {'start': {'x': 0, 'y': 0}}, 'degradation': list(specs)},
                          'd')
    return Degradation(scen.degradation)


def test_camera_noise_inside_a_rectangle_only():
    deg = events({'type': 'camera_noise', 'sigma': 20.0, 'area': {'min': [1, 1], 'max': [2, 2]}})
    image = np.full((240, 320, 3), 128, dtype=np.uint8)
    rng = np.random.default_rng(0)
    assert deg.camera_noise(image, 0.0, 0.0, 0.0, rng) is image
    noisy = deg.camera_noise(image, 0.0, 1.5, 1.5, rng)
    assert noisy.dtype == np.uint8
    assert np.std(noisy.astype(float) - 128) == pytest.approx(20.0, rel=0.05)


def test_latency_adds_up_in_window_and_circle():
    deg = events({'type': 'camera_latency', 'delay': 0.2, 'window': [10, 20]},
                 {'type': 'camera_latency', 'delay': 0.5, 'area': {'center': [0, 0], 'radius': 1}})
    assert deg.camera_delay(5.0, 3.0, 3.0) == 0.0
    assert deg.camera_delay(15.0, 3.0, 3.0) == pytest.approx(0.2)
    assert deg.camera_delay(15.0, 0.5, 0.0) == pytest.approx(0.7)
    assert deg.camera_delay(20.0, 0.5, 0.0) == pytest.approx(0.5)   # window end excluded


def test_laser_noise_respects_range_and_sees_phantoms():
    deg = events({'type': 'laser_noise', 'sigma': 1.0, 'phantom': 0.2})
    ranges = np.array([0.2, 5.0, 9.9, np.inf, -np.inf] * 400, dtype=np.float32)
    out = deg.laser(ranges, 0.0, 0.0, 0.0, np.random.default_rng(1), 0.1, 10.0)
    finite = np.isfinite(ranges)
    assert out[finite].min() >= 0.1 and out[finite].max() <= 10.0
    assert not np.array_equal(out[finite], ranges[finite])
    # About a fifth of the no-return beams read a phantom return within the range.
    empty = np.isposinf(ranges)
    phantoms = np.isfinite(out[empty])
    assert phantoms.mean() == pytest.approx(0.2, abs=0.05)
    assert out[empty][phantoms].min() >= 0.1 and out[empty][phantoms].max() <= 10.0
    assert np.isneginf(out[np.isneginf(ranges)]).all()
    # Without phantoms, no-return beams stay so.
    quiet = events({'type': 'laser_noise', 'sigma': 1.0, 'phantom': 0.0})
    out = quiet.laser(ranges, 0.0, 0.0, 0.0, np.random.default_rng(1), 0.1, 10.0)
    assert np.isposinf(out[empty]).all()
