"""Declare a node's parameters from its :class:`Param` table, defaults from YAML."""
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from .param_spec import defaults_for, ParameterError


def _descriptor(spec):
    desc = ParameterDescriptor(description=spec.description, read_only=spec.read_only,
                               additional_constraints=spec.range_text())
    if spec.min is not None and spec.max is not None:
        if spec.type is float:
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(spec.min), to_value=float(spec.max), step=0.0)]
        elif spec.type is int:
            desc.integer_range = [IntegerRange(
                from_value=int(spec.min), to_value=int(spec.max), step=1)]
    return desc


def declare_parameters(node, specs, node_name=None):
    """Declare every parameter of ``specs`` on ``node``; return {name: value}.

    Values given on the command line or in a parameter file override the defaults from
    ``config/<node>.yaml``. Raises :class:`ParameterError` naming the parameter and the
    allowed values when one is refused.
    """
    defaults = defaults_for(node_name or node.get_name(), specs)
    values = {}
    for spec in specs:
        try:
            param = node.declare_parameter(spec.name, defaults[spec.name], _descriptor(spec))
        except InvalidParameterTypeException as exc:
            raise ParameterError(f"parameter '{spec.name}': expected {spec.type.__name__} "
                                 f'({exc})') from None
        except InvalidParameterValueException as exc:
            raise ParameterError(f"parameter '{spec.name}': {exc}; expected "
                                 f'{spec.range_text()}') from None
        values[spec.name] = spec.check(param.value)
    return values
