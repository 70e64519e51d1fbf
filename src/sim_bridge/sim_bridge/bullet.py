"""PyBullet, imported and connected without its C-level chatter on the terminal.

The Bullet C++ core prints build banners, 'argv[0]=' and URDF inertia warnings straight to
file descriptors 1 and 2, bypassing Python; :func:`quiet` silences those descriptors while
it runs so that the node's own log stays readable.
"""
import contextlib
import os
import sys


@contextlib.contextmanager
def quiet():
    """Redirect the process's stdout and stderr descriptors to /dev/null."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved + [devnull]:
            os.close(fd)


with quiet():
    import pybullet
    from pybullet_utils import bullet_client
    import pybullet_data


def connect(gui=False):
    """A new, independent PyBullet client (DIRECT unless ``gui``)."""
    with quiet():
        return bullet_client.BulletClient(
            connection_mode=pybullet.GUI if gui else pybullet.DIRECT)


def load_urdf(client, *args, **kwargs):
    with quiet():
        return client.loadURDF(*args, **kwargs)


__all__ = ['connect', 'load_urdf', 'pybullet', 'pybullet_data', 'quiet']
