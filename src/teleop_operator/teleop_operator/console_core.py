"""The operator console's logic without ROS or HTTP: what a client may send, the deadman that
turns held keys into commands, who drives, and which pages may connect.

The console node feeds these with its messages and a steady clock (``time.monotonic``), so a
simulated-clock jump never stretches or shortens the deadman.
"""
from dataclasses import dataclass, field
import hmac
import ipaddress
import json
import math

import cv2
import numpy as np

MAX_MESSAGE_BYTES = 512
LOA_VALUES = (0, 1, 2)
# A click further than this from the map origin is not a point on any map we serve.
MAX_COORDINATE = 1.0e5


class ClientMessageError(ValueError):
    """A client message that is not acceptable; ``reason`` is the counter it goes to."""

    def __init__(self, reason, detail):
        super().__init__(f'{reason}: {detail}')
        self.reason = reason


def _number(data, key, lo, hi):
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ClientMessageError('bad_field', f'{key!r} must be a number, got {value!r}')
    value = float(value)
    if not math.isfinite(value) or not lo <= value <= hi:
        raise ClientMessageError('out_of_range', f'{key!r}={value!r} not in [{lo}, {hi}]')
    return value


def parse_client_message(text):
    """Validate one WebSocket text message; return it as a dict with checked fields.

    Accepted: ``drive`` (``linear``, ``angular`` in [-1, 1], fractions of the speed limits),
    ``stop``, ``heartbeat``, ``click`` (``x``, ``y`` in the map frame) and ``loa`` (0, 1, 2).
    Raises :class:`ClientMessageError` for anything else.
    """
    if not isinstance(text, str):
        raise ClientMessageError('not_text', f'expected a text message, got {type(text).__name__}')
    if len(text.encode('utf-8', 'replace')) > MAX_MESSAGE_BYTES:
        raise ClientMessageError('too_large', f'{len(text)} characters (limit '
                                 f'{MAX_MESSAGE_BYTES} bytes)')
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise ClientMessageError('not_json', str(exc)) from None
    if not isinstance(data, dict):
        raise ClientMessageError('not_object', f'expected a JSON object, got {data!r:.60}')
    kind = data.get('type')
    if kind == 'drive':
        return {'type': kind, 'linear': _number(data, 'linear', -1.0, 1.0),
                'angular': _number(data, 'angular', -1.0, 1.0)}
    if kind in ('stop', 'heartbeat'):
        return {'type': kind}
    if kind == 'click':
        return {'type': kind, 'x': _number(data, 'x', -MAX_COORDINATE, MAX_COORDINATE),
                'y': _number(data, 'y', -MAX_COORDINATE, MAX_COORDINATE)}
    if kind == 'loa':
        loa = data.get('loa')
        if isinstance(loa, bool) or loa not in LOA_VALUES:
            raise ClientMessageError('out_of_range', f"'loa' must be one of {LOA_VALUES}, "
                                     f'got {loa!r}')
        return {'type': kind, 'loa': int(loa)}
    raise ClientMessageError('unknown_type', f'type {kind!r}')


class DriveGate:
    """Hold-to-drive with a deadman.

    A ``drive`` starts (or changes) a command, which is repeated at the node's rate while the
    client keeps saying so; a ``stop``, a closed client, or ``timeout`` seconds without a
    drive or heartbeat from the client give one zero command, after which nothing is sent
    until the next ``drive``. Methods return the command to publish now, or None.
    """

    def __init__(self, max_linear, max_angular, timeout):
        for name, value in (('max_linear', max_linear), ('max_angular', max_angular),
                            ('timeout', timeout)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f'DriveGate: {name} must be a positive number, got {value!r}')
        self.max_linear = float(max_linear)
        self.max_angular = float(max_angular)
        self.timeout = float(timeout)
        self.command = None          # (linear m/s, angular rad/s) while driving
        self._heard = 0.0

    @property
    def driving(self):
        return self.command is not None

    def drive(self, linear, angular, now):
        """A held input (fractions of the limits): returns the command when it changed."""
        command = (linear * self.max_linear, angular * self.max_angular)
        self._heard = now
        if command == (0.0, 0.0):
            return self.stop()
        changed = command != self.command
        self.command = command
        return command if changed else None

    def heartbeat(self, now):
        self._heard = now

    def stop(self):
        """Release: one zero if the robot was being driven."""
        if self.command is None:
            return None
        self.command = None
        return (0.0, 0.0)

    def tick(self, now):
        """The periodic repeat: the held command, one zero on deadman timeout, else None."""
        if self.command is None:
            return None
        if now - self._heard > self.timeout:
            return self.stop()
        return self.command


@dataclass
class Clients:
    """Connected clients in arrival order; the first one drives, the others view."""

    order: list = field(default_factory=list)

    def add(self, client_id):
        self.order.append(client_id)
        return self.role(client_id)

    def remove(self, client_id):
        """Forget a client; return the id of a new driver if the driver left, else None."""
        was_driver = self.driver == client_id
        if client_id in self.order:
            self.order.remove(client_id)
        return self.driver if was_driver else None

    @property
    def driver(self):
        return self.order[0] if self.order else None

    def role(self, client_id):
        return 'driver' if client_id == self.driver else 'viewer'


def is_loopback(host):
    """True for 127.0.0.0/8, ::1 and 'localhost'."""
    if host == 'localhost':
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def allowed_origins(host, port):
    """The page origins (and Host headers) a console bound to host:port answers."""
    names = {host}
    if is_loopback(host):
        names |= {'127.0.0.1', 'localhost'}
    hosts = {f'[{name}]:{port}' if ':' in name else f'{name}:{port}' for name in names}
    return hosts, {f'http://{h}' for h in hosts}


def token_matches(given, token):
    """Constant-time comparison of a request's token with the console's."""
    return isinstance(given, str) and hmac.compare_digest(given.encode(), token.encode())


def map_png(data):
    """A PNG of an occupancy grid (rows from the origin up, values -1..100) as the page draws
    it: free white, occupied dark, unknown grey, first image row the map's top."""
    grid = np.asarray(data, dtype=np.int16)
    if grid.ndim != 2 or grid.size == 0:
        raise ValueError(f'map_png: expected a non-empty 2-D grid, got shape {grid.shape}')
    image = np.full(grid.shape, 205, np.uint8)
    image[(grid >= 0) & (grid < 50)] = 255
    image[grid >= 50] = 40
    ok, encoded = cv2.imencode('.png', image[::-1])
    if not ok:
        raise ValueError('map_png: OpenCV could not encode the map')
    return encoded.tobytes()
