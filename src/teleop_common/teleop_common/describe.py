"""The parameters of an installed node: name, type, allowed values, default, meaning.

What ``ros2 param describe`` tells of a running node, for one that is not running (there
is no ros2 CLI here): read from the node module's ``PARAMS`` table and its
``config/<node>.yaml``. ``python -m teleop_common.describe EXECUTABLE [CONFIG_DIR]`` (the
installed config/ unless CONFIG_DIR); every node's ``scripts/run_<node>.sh --help`` prints
it for the checkout's config/.
"""
import importlib
from importlib.metadata import entry_points
import os
import sys
import textwrap

from .param_spec import file_values
from .paths import installed_config_dir


def node_params(executable):
    """The ``PARAMS`` table of the node an installed console script starts."""
    found = [ep for ep in entry_points(group='console_scripts') if ep.name == executable]
    if not found:
        raise ValueError(f'no installed node {executable!r} (is the workspace built and '
                         'sourced?)')
    module = importlib.import_module(found[0].module)
    params = getattr(module, 'PARAMS', None)
    if params is None:
        raise ValueError(f'{found[0].module} declares no PARAMS table')
    return params


def describe(executable, config_dir=None):
    """A text listing every parameter of ``executable`` with its default."""
    base = config_dir or installed_config_dir() or ''
    path = os.path.join(base, executable + '.yaml')
    defaults = file_values(path, executable) if os.path.isfile(path) else {}
    lines = [f'{executable}: parameters (defaults from {path})', '']
    for p in node_params(executable):
        default = defaults.get(p.name, '-')
        allowed = p.range_text()
        kind = p.type.__name__ if allowed.startswith('any ') else f'{p.type.__name__}, {allowed}'
        lines.append(f'  {p.name} ({kind}; default {default!r})')
        lines += textwrap.wrap(p.description, 88, initial_indent='      ',
                               subsequent_indent='      ')
    return '\n'.join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) not in (1, 2):
        print('usage: python -m teleop_common.describe EXECUTABLE [CONFIG_DIR]',
              file=sys.stderr)
        return 2
    try:
        print(describe(*argv))
    except ValueError as exc:
        print(exc, file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
