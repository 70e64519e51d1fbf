"""Reading a YAML file with an error that says which file and what went wrong."""
import yaml


def read_yaml(path, what, error=ValueError):
    """The parsed content of ``path``; ``error(message)`` if unreadable or not YAML."""
    try:
        with open(path, encoding='utf-8') as handle:
            return yaml.safe_load(handle)
    except OSError as exc:
        raise error(f'{path}: cannot read {what}: {exc.strerror}') from exc
    except yaml.YAMLError as exc:
        raise error(f'{path}: not valid YAML: {exc}') from exc
