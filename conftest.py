"""Every test run keeps its distance-field cache to itself (nodes it starts inherit it)."""
import os
import tempfile

os.environ.setdefault('TELEOP_FIELD_CACHE', tempfile.mkdtemp(prefix='teleop-fields-'))
