"""What a node must find again when it is restarted after being killed.

A node keeps a small JSON file while it runs (written atomically when its state changes,
touched while it lives) and removes it when it stops cleanly; so a file that is there at
start means the last run of this node ended without a clean stop, and a file older than
``max_age`` seconds is from too long ago to resume. No rclpy here.
"""
import json
import os
import tempfile
import time


def default_path(node_name):
    """``<runtime dir>/teleop-<uid>/domain-<ROS_DOMAIN_ID>/<node>.json``: one per user, DDS
    domain and node, so that graphs on other domains never resume each other's state."""
    base = os.environ.get('XDG_RUNTIME_DIR') or tempfile.gettempdir()
    domain = os.environ.get('ROS_DOMAIN_ID', '0') or '0'
    return os.path.join(base, f'teleop-{os.getuid()}', f'domain-{domain}', node_name + '.json')


class CrashState:
    """The state file of one node."""

    def __init__(self, path, max_age):
        if not path:
            raise ValueError('CrashState: the path is empty')
        if not max_age >= 0:
            raise ValueError(f'CrashState: max_age must be >= 0, got {max_age!r}')
        self.path = path
        self.max_age = max_age
        self._touched = 0.0

    def load(self):
        """(state dict, age in s) left by a run that did not stop cleanly, or None when
        there is none, it is older than ``max_age``, or it cannot be read (``ValueError``
        names the file and the problem)."""
        try:
            age = time.time() - os.path.getmtime(self.path)
            with open(self.path, encoding='utf-8') as handle:
                state = json.load(handle)
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as exc:
            raise ValueError(f'state file {self.path}: {exc}') from None
        if not isinstance(state, dict):
            raise ValueError(f'state file {self.path}: expected a JSON object')
        return (state, age) if age <= self.max_age else None

    def resume(self, warn):
        """The state to resume (``load`` without its age), or None; a state file that cannot
        be read is reported through ``warn(text)`` and not resumed."""
        if self.max_age == 0:
            return None
        try:
            found = self.load()
        except ValueError as exc:
            warn(f'{exc}; not resumed')
            return None
        if found is not None:
            warn(f'restarted after an unclean stop {found[1]:.1f} s ago; resuming '
                 f'{found[0]} from {self.path}')
        return None if found is None else found[0]

    def save(self, state):
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        tmp = f'{self.path}.{os.getpid()}.tmp'
        with open(tmp, 'w', encoding='utf-8') as handle:
            json.dump(state, handle)
        os.replace(tmp, self.path)
        self._touched = time.monotonic()

    def keep(self, state, changed, every=0.25):
        """Write ``state`` when it ``changed``, else again once ``every`` s have passed
        since the last write: a state that also moves on between changes (a timeline's
        last clock reading) is then at most that old when the node is killed."""
        if changed or time.monotonic() - self._touched >= every:
            self.save(state)

    def touch(self, every=1.0):
        """Mark the state as current (at most once every ``every`` s)."""
        now = time.monotonic()
        if now - self._touched >= every and os.path.exists(self.path):
            os.utime(self.path)
            self._touched = now

    def clear(self):
        """A clean stop: nothing to resume."""
        try:
            os.remove(self.path)
        except FileNotFoundError:
            pass
