"""Where the workspace's config files are found, with or without a checkout."""
import os

PACKAGE = 'teleop_common'


def installed_config_dir():
    """Return the config/ directory installed in this package's share/, or None."""
    try:
        from ament_index_python.packages import get_package_share_directory
        share = get_package_share_directory(PACKAGE)
    except (ImportError, LookupError, ValueError):
        return None
    path = os.path.join(share, 'config')
    return path if os.path.isdir(path) else None


def resolve_config_path(path):
    """Resolve a config file path given by a user.

    Absolute paths and paths that exist relative to the working directory are used as
    given; otherwise the path is looked up in the installed config directory, with or
    without a leading ``config/`` (so ``config/scenarios/s1b.yaml`` works from anywhere).
    Returns the path unchanged when nothing matches, so that the caller's error names it.
    """
    if not isinstance(path, str) or not path:
        raise ValueError(f'expected a non-empty file path, got {path!r}')
    if os.path.isabs(path) or os.path.exists(path):
        return os.path.abspath(path) if os.path.exists(path) else path
    base = installed_config_dir()
    if base is not None:
        parts = path.split(os.sep)
        candidates = [os.path.join(base, path)]
        if parts[0] == 'config' and len(parts) > 1:
            candidates.append(os.path.join(base, *parts[1:]))
        for candidate in candidates:
            if os.path.exists(candidate):
                return candidate
    return path
