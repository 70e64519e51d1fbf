"""Skid-steer kinematics: speed, wheel and acceleration limits, deadman."""
import pytest

from sim_bridge.kinematics import SkidSteer, SkidSteerLimits


def run(drive, seconds, dt=0.01, start=0.0):
    t = start
    for _ in range(int(round(seconds / dt))):
        drive.step(t, dt)
        t += dt
    return t


def test_accelerates_at_the_limit_then_holds_speed():
    drive = SkidSteer(SkidSteerLimits(max_linear_accel=2.0))
    drive.command(0.5, 0.0, 0.0)
    run(drive, 0.1)
    assert drive.linear == pytest.approx(0.2)
    run(drive, 0.2, start=0.1)
    assert drive.linear == pytest.approx(0.5)


def test_speed_limits_clamp_commands():
    drive = SkidSteer(SkidSteerLimits(max_linear=1.0, max_angular=2.0, max_wheel_speed=10))
    drive.command(5.0, -9.0, 0.0)
    assert drive.target(0.0) == (1.0, -2.0)


def test_wheel_limit_keeps_the_turning_radius():
    limits = SkidSteerLimits(max_linear=2.0, max_angular=4.0, max_wheel_speed=1.0,
                             track_width=0.5)
    drive = SkidSteer(limits)
    drive.command(1.0, 2.0, 0.0)          # tracks would need 0.5 and 1.5 m/s
    v, w = drive.target(0.0)
    assert v / w == pytest.approx(0.5)    # same radius
    assert v + w * 0.25 == pytest.approx(1.0)


def test_deadman_stops_after_timeout():
    drive = SkidSteer(SkidSteerLimits(deadman=0.5))
    assert drive.deadman_active(0.0)
    drive.command(0.3, 0.1, 1.0)
    assert drive.target(1.5) == (0.3, 0.1)
    assert not drive.deadman_active(1.5)
    assert drive.target(1.51) == (0.0, 0.0)
    drive.linear = 0.3
    run(drive, 0.5, start=1.6)
    assert drive.linear == 0.0 and drive.angular == 0.0


def test_bad_values_are_refused():
    drive = SkidSteer()
    with pytest.raises(ValueError, match='linear must be finite'):
        drive.command(float('nan'), 0.0, 0.0)
    with pytest.raises(ValueError, match='dt must be positive'):
        drive.step(0.0, 0.0)
    with pytest.raises(ValueError, match='max_linear must be a positive number'):
        SkidSteerLimits(max_linear=-1.0)
