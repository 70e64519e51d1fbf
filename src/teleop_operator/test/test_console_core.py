"""The console's logic without a browser: message validation, the deadman, who drives."""
import json

import cv2
import numpy as np
import pytest

from teleop_operator.console_core import allowed_origins, ClientMessageError, Clients, \
    DriveGate, is_loopback, map_png, parse_client_message, token_matches


@pytest.mark.parametrize('message, expected', [
    ({'type': 'drive', 'linear': 1, 'angular': -0.5},
     {'type': 'drive', 'linear': 1.0, 'angular': -0.5}),
    ({'type': 'stop'}, {'type': 'stop'}),
    ({'type': 'heartbeat', 'extra': 1}, {'type': 'heartbeat'}),
    ({'type': 'click', 'x': 2.5, 'y': -3}, {'type': 'click', 'x': 2.5, 'y': -3.0}),
    ({'type': 'loa', 'loa': 2}, {'type': 'loa', 'loa': 2}),
])
def test_accepts_well_formed_messages(message, expected):
    assert parse_client_message(json.dumps(message)) == expected


@pytest.mark.parametrize('text, reason', [
    ('{"type": "drive", "linear": 1.5, "angular": 0}', 'out_of_range'),
    ('{"type": "drive", "linear": NaN, "angular": 0}', 'out_of_range'),
    ('{"type": "drive", "linear": "1", "angular": 0}', 'bad_field'),
    ('{"type": "drive", "linear": true, "angular": 0}', 'bad_field'),
    ('{"type": "drive", "angular": 0}', 'bad_field'),
    ('{"type": "click", "x": 1e300, "y": 0}', 'out_of_range'),
    ('{"type": "loa", "loa": 3}', 'out_of_range'),
    ('{"type": "loa", "loa": true}', 'out_of_range'),
    ('{"type": "fly"}', 'unknown_type'),
    ('[1, 2]', 'not_object'),
    ('{"type": "stop"', 'not_json'),
    ('{"type": "stop", "pad": "' + 'x' * 600 + '"}', 'too_large'),
    (b'\x00\x01', 'not_text'),
])
def test_refuses_malformed_messages_with_a_reason(text, reason):
    with pytest.raises(ClientMessageError) as err:
        parse_client_message(text)
    assert err.value.reason == reason


def test_a_held_key_repeats_and_release_gives_one_zero():
    gate = DriveGate(max_linear=0.8, max_angular=1.2, timeout=0.3)
    assert gate.tick(0.0) is None                          # idle: nothing is published
    assert gate.drive(1.0, 0.0, 0.0) == (0.8, 0.0)         # a press is published at once
    assert gate.drive(1.0, 0.0, 0.05) is None              # the same command: the tick repeats
    assert gate.tick(0.1) == (0.8, 0.0)
    assert gate.drive(1.0, 0.5, 0.15) == (0.8, 0.6)        # a change is published at once
    assert gate.stop() == (0.0, 0.0)
    assert gate.stop() is None and gate.tick(0.2) is None  # then silence


def test_the_deadman_stops_a_page_that_goes_quiet():
    gate = DriveGate(0.8, 1.2, 0.3)
    gate.drive(0.5, 0.0, 10.0)
    gate.heartbeat(10.25)
    assert gate.tick(10.5) == (0.4, 0.0)                   # heard 0.25 s ago: still driving
    assert gate.tick(10.6) == (0.0, 0.0)                   # 0.35 s of silence: one zero
    assert gate.tick(10.7) is None and not gate.driving


def test_a_zero_drive_is_a_release():
    gate = DriveGate(0.8, 1.2, 0.3)
    assert gate.drive(0.0, 0.0, 0.0) is None               # nothing was moving
    gate.drive(0.0, 1.0, 0.0)
    assert gate.drive(0.0, 0.0, 0.1) == (0.0, 0.0)


@pytest.mark.parametrize('bad', [0.0, -1.0, float('nan'), 'fast'])
def test_the_gate_refuses_bad_limits(bad):
    with pytest.raises(ValueError, match='max_linear'):
        DriveGate(bad, 1.0, 0.3)


def test_the_first_page_drives_and_the_next_takes_over_when_it_leaves():
    pages = Clients()
    assert pages.add(1) == 'driver' and pages.add(2) == 'viewer' and pages.add(3) == 'viewer'
    assert pages.remove(3) is None                          # a viewer leaving changes nothing
    assert pages.remove(1) == 2 and pages.role(2) == 'driver'
    assert pages.remove(2) is None and pages.driver is None


def test_origins_and_hosts_of_a_loopback_console():
    hosts, origins = allowed_origins('127.0.0.1', 8080)
    assert hosts == {'127.0.0.1:8080', 'localhost:8080'}
    assert 'http://localhost:8080' in origins and 'http://evil.example' not in origins
    assert allowed_origins('10.0.0.5', 80)[1] == {'http://10.0.0.5:80'}
    assert is_loopback('127.0.0.1') and is_loopback('::1') and is_loopback('localhost')
    assert not is_loopback('0.0.0.0') and not is_loopback('10.0.0.5')


def test_token_comparison():
    assert token_matches('abc', 'abc')
    assert not token_matches('abd', 'abc') and not token_matches(None, 'abc')


def test_map_png_puts_the_top_of_the_map_first():
    grid = np.zeros((3, 4), np.int8)
    grid[2, 0] = 100                     # the top row (largest y), first column: occupied
    grid[0, 3] = -1                      # bottom row: unknown
    image = cv2.imdecode(np.frombuffer(map_png(grid), np.uint8), cv2.IMREAD_GRAYSCALE)
    assert image.shape == (3, 4)
    assert image[0, 0] == 40 and image[2, 3] == 205 and image[1, 1] == 255
    with pytest.raises(ValueError, match='2-D'):
        map_png(np.zeros(5))
