"""Every test run keeps its distance-field cache to itself (nodes it starts inherit it)
and removes it at its end."""
import os
import shutil
import tempfile

_OWN_CACHE = None
if not os.environ.get('TELEOP_FIELD_CACHE'):
    _OWN_CACHE = tempfile.mkdtemp(prefix='teleop-fields-')
    os.environ['TELEOP_FIELD_CACHE'] = _OWN_CACHE


def pytest_unconfigure(config):
    if _OWN_CACHE is not None:
        shutil.rmtree(_OWN_CACHE, ignore_errors=True)
