"""Distance fields built once per map, goal set and robot geometry, shared between nodes.

The intent filter and the expert planner need the same geodesic fields; building them
takes seconds on a large map. :func:`cached_fields` keys them by the map's cells and
placement, the goals and the :class:`FieldConfig`, stores them under the cache folder
(``TELEOP_FIELD_CACHE``, else ``$XDG_CACHE_HOME/teleop_common/fields``, else
``~/.cache/teleop_common/fields``) and takes a file lock while building, so that two
processes asking for the same fields at once build them once: the second waits and
loads. A cache that cannot be written (read-only home) only costs the build.
:func:`builder_pool` is the one-worker process pool the nodes build fields in, off their
executor. No rclpy.
"""
from concurrent.futures import ProcessPoolExecutor
import fcntl
import hashlib
import multiprocessing
import multiprocessing.connection
import os
import signal
import threading

import numpy as np

from .distance_field import DistanceFields, FieldConfig, PlanningGrid

_VERSION = b'fields-v1'


def cache_dir():
    """The folder fields are stored in."""
    explicit = os.environ.get('TELEOP_FIELD_CACHE')
    if explicit:
        return explicit
    base = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    return os.path.join(base, 'teleop_common', 'fields')


def builder_pool():
    """A pool of one spawned worker process for building fields while the node goes on.

    The worker ignores Ctrl-C (the node handles it and shuts the pool down) and exits as
    soon as the node's process is gone, however it went: a node killed with SIGKILL would
    otherwise leave its worker running, orphaned, with the memory of the fields it built.
    """
    return ProcessPoolExecutor(1, mp_context=multiprocessing.get_context('spawn'),
                               initializer=_worker_start)


def _worker_start():
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = multiprocessing.parent_process()
    if parent is not None:
        threading.Thread(target=_exit_with, args=(parent.sentinel,), daemon=True).start()


def _exit_with(sentinel):
    multiprocessing.connection.wait([sentinel])
    os._exit(1)


def field_key(grid, goals, cfg):
    """A digest of everything the fields depend on."""
    digest = hashlib.sha256(_VERSION)
    data = np.ascontiguousarray(grid.data, dtype=np.int8)
    digest.update(repr((data.shape, float(grid.resolution), float(grid.origin_x),
                        float(grid.origin_y), cfg)).encode())
    digest.update(data.tobytes())
    digest.update(np.ascontiguousarray(goals, dtype=np.float64).tobytes())
    return digest.hexdigest()


def cached_fields(grid, goals, cfg=None, planning=None, progress=None):
    """The :class:`DistanceFields` of ``goals`` on ``grid``: loaded when some process has
    built them before, built (and stored) otherwise."""
    cfg = cfg or FieldConfig()
    goals = np.asarray(goals, dtype=float).reshape(-1, 2)
    folder = cache_dir()
    path = os.path.join(folder, field_key(grid, goals, cfg) + '.npz')
    try:
        os.makedirs(folder, exist_ok=True)
        lock = open(path + '.lock', 'a+b')
    except OSError:
        return DistanceFields.build(grid, goals, cfg, planning, progress)
    with lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        planning = planning or PlanningGrid(grid, cfg)
        loaded = _load(path, planning, goals, cfg)
        if loaded is not None:
            return loaded
        fields = DistanceFields.build(grid, goals, cfg, planning, progress)
        _store(path, fields)
        return fields


def _load(path, planning, goals, cfg):
    try:
        with np.load(path) as stored:
            values, offsets = stored['values'], stored['snap_offsets']
    except (OSError, KeyError, ValueError):
        return None
    if values.shape != (planning.free_count, len(goals)):
        return None
    return DistanceFields(planning, goals, cfg, values, offsets)


def _store(path, fields):
    partial = f'{path}.{os.getpid()}.tmp.npz'
    try:
        np.savez(partial, values=fields.values, snap_offsets=fields.snap_offsets)
        os.replace(partial, path)
    except OSError:
        if os.path.exists(partial):
            os.remove(partial)
