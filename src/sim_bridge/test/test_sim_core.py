"""The PyBullet world without ROS: laser geometry, motion, contacts, repeatability."""
import math

import numpy as np
import pytest

from sim_bridge.runner import Frame, RunnerConfig, Scan, SimRunner
from teleop_common.scenario import parse_scenario
from sim_bridge.sim_core import HuskySim, LaserConfig


def scenario(**extra):
    data = {
        'name': 'facing_wall',
        'world': {'bounds': [-5, -5, 5, 5],
                  'walls': [{'from': [2.05, -1.5], 'to': [2.05, 1.5], 'thickness': 0.1}],
                  'boxes': [{'center': [-2.0, 0.0], 'size': [0.6, 0.6]}]},
        'robot': {'start': {'x': 0.0, 'y': 0.0, 'yaw': 0.0}},
    }
    data.update(extra)
    return parse_scenario(data, 'facing_wall')


@pytest.fixture
def sim():
    s = HuskySim(scenario().world, (0.0, 0.0, 0.0))
    yield s
    s.close()


def drive(sim, v, w, seconds):
    for _ in range(int(round(seconds / sim.dt))):
        sim.command(v, w)
        sim.step()


def test_beam_ahead_reads_the_wall_distance_minus_mount(sim):
    ranges = sim.scan()
    ahead = ranges[len(ranges) // 2]
    assert ahead == pytest.approx(2.0 - sim.laser.mount_x, abs=0.005)


def test_laser_never_sees_the_robot_itself():
    empty = parse_scenario({'name': 'e', 'world': {'bounds': [-3, -3, 3, 3]},
                            'robot': {'start': {'x': 0, 'y': 0}}}, 'e')
    s = HuskySim(empty.world, (0.0, 0.0, 0.0), laser=LaserConfig(beams=360))
    try:
        ranges = s.scan()
        angles = s.laser.angles()
        # Every beam hits the room's walls (inner faces at 2.95 m), none the robot.
        mx = s.laser.mount_x
        with np.errstate(divide='ignore'):
            tx = np.where(np.cos(angles) > 0, (2.95 - mx) / np.cos(angles),
                          (-2.95 - mx) / np.cos(angles))
            ty = np.abs(2.95 / np.sin(angles))
        expected = np.minimum(np.where(tx > 0, tx, np.inf), ty)
        assert np.allclose(ranges, expected, atol=0.01)
    finally:
        s.close()


def test_drive_distance_then_deadman(sim):
    drive(sim, 0.3, 0.0, 2.0)
    x, y, _ = sim.pose()
    # 0.6 m less the acceleration ramp (0.3^2 / (2 * 3) = 0.015 m).
    assert x == pytest.approx(0.585, abs=0.005) and abs(y) < 1e-6
    assert sim.twist()[0] == pytest.approx(0.3, abs=1e-3)
    for _ in range(100):
        sim.step()
    assert sim.pose()[0] == pytest.approx(0.585 + 0.3 * 0.5 + 0.015, abs=0.01)
    assert sim.twist() == (0.0, 0.0)


def test_turning_in_place(sim):
    drive(sim, 0.0, 1.0, math.pi / 2)
    assert sim.pose()[2] == pytest.approx(math.pi / 2 - 1 / 6 / 2, abs=0.02)


def test_contact_with_a_box_counts_once(sim):
    assert sim.collisions == 0
    drive(sim, -0.5, 0.0, 6.0)         # backs into the box behind it and keeps pushing
    x = sim.pose()[0]
    # Stopped by the box: its face is at x = -1.7, the rear bumper 0.5 m behind base_link.
    assert x == pytest.approx(-1.2, abs=0.05)
    assert sim.collisions == 1
    assert sim.twist()[0] == pytest.approx(0.0, abs=0.01)
    drive(sim, 0.5, 0.0, 1.0)          # free again ...
    drive(sim, -0.5, 0.0, 3.0)         # ... and a second contact
    assert sim.collisions == 2


DEGRADATION = [
    {'type': 'laser_noise', 'sigma': 0.05, 'window': [1.0, 2.0]},
    {'type': 'laser_dropout', 'probability': 0.2, 'area': {'center': [0.5, 0], 'radius': 0.3}},
]


def run_outputs(seed, degradation=DEGRADATION, seconds=3.0):
    runner = SimRunner(scenario(degradation=degradation), RunnerConfig(camera_enabled=False),
                       seed=seed)
    scans = []
    try:
        for k in range(int(seconds * 100)):
            runner.command(0.3, 0.2 * math.sin(k / 50))
            scans += [o for o in runner.step() if isinstance(o, Scan)]
        return scans, runner.sim.pose()
    finally:
        runner.close()


def test_runs_repeat_exactly_for_a_seed():
    scans_a, pose_a = run_outputs(7)
    scans_b, pose_b = run_outputs(7)
    scans_c, _ = run_outputs(8)
    assert pose_a == pose_b
    assert len(scans_a) == len(scans_b) == 30
    for a, b in zip(scans_a, scans_b):
        assert a.stamp == b.stamp
        np.testing.assert_array_equal(a.ranges, b.ranges)
    noisy = [k for k, s in enumerate(scans_a) if 1.0 <= s.stamp < 2.0]
    assert any(not np.array_equal(scans_a[k].ranges, scans_c[k].ranges, equal_nan=True)
               for k in noisy)


def test_degradation_only_inside_its_window_and_area():
    degraded, _ = run_outputs(3)
    clean, _ = run_outputs(3, degradation=[])
    for d, c in zip(degraded, clean):
        x = 0.3 * d.stamp    # about where the robot is; it enters the area near t = 0.7 s
        diff = (d.ranges - c.ranges)[np.isfinite(c.ranges) & ~np.isnan(d.ranges)]
        dropped = np.isnan(d.ranges).mean()
        if 1.0 <= d.stamp < 2.0:
            assert np.std(diff) == pytest.approx(0.05, rel=0.3), d.stamp
        else:
            assert np.all(diff == 0), d.stamp
        if 0.25 < x < 0.75:
            assert dropped == pytest.approx(0.2, abs=0.08), d.stamp
        elif not 0.15 < x < 0.85:
            assert dropped == 0.0, d.stamp


def test_camera_frames_rendered_and_delayed():
    scen = scenario(degradation=[{'type': 'camera_latency', 'delay': 0.3, 'window': [0.5, 5]}])
    runner = SimRunner(scen, RunnerConfig(camera_enabled=True), seed=1)
    frames = []
    try:
        for _ in range(150):
            for out in runner.step():
                if isinstance(out, Frame):
                    frames.append((runner.time, out))
    finally:
        runner.close()
    assert [f.index for _, f in frames] == list(range(len(frames)))
    published, first = frames[0]
    assert first.rgb.shape == (240, 320, 3) and first.rgb.std() > 5
    lags = [(t - f.stamp) for t, f in frames]
    assert max(lag for (t, f), lag in zip(frames, lags) if f.stamp < 0.5) <= 0.1 + 1e-9
    assert min(lag for (t, f), lag in zip(frames, lags) if f.stamp >= 0.5) >= 0.3 - 1e-9
