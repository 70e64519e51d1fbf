"""Mamdani fuzzy inference on numpy arrays, for rule bases written in fuzzylite's FLL.

pyfuzzylite parses the FLL file (it is the reference implementation and the tests' oracle);
this module turns the parsed engine into arrays and evaluates it vectorised. Written here
because pyfuzzylite's ``process()`` costs 1-3 ms a call against about 10 us for this, which
alone would cap offline replay near 70x real time (SPEC 4.3). Supported: Triangle,
Trapezoid and Rectangle terms, the ``not`` hedge, and/or, rule weights, Minimum
conjunction and implication, Maximum disjunction and aggregation, LargestOfMaximum.
No rclpy here.
"""
from dataclasses import dataclass
import math

import numpy as np

# fuzzylite compares memberships with this absolute tolerance when looking for maxima.
_TOLERANCE = 1e-6


def as_trapezoid(kind, params):
    """(a, b, c, d) of a term: a triangle is (a, b, b, c), a rectangle (s, s, e, e)."""
    if kind == 'trapezoid':
        return tuple(params)
    if kind == 'triangle':
        a, b, c = params
        return a, b, b, c
    if kind == 'rectangle':
        start, end = params
        return start, start, end, end
    raise ValueError(f'unsupported term kind {kind!r}')


def trapezoids(x, a, b, c, d):
    """Memberships of ``x`` in trapezoids with vertices a <= b <= c <= d (arrays that
    broadcast against x), with fuzzylite's conventions: 0 outside [a, d], 1 on [b, c],
    linear on the flanks; an infinite a or d is a shoulder."""
    x = np.asarray(x, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        rising = np.where(np.isneginf(a), 1.0, (x - a) / (b - a))
        falling = np.where(np.isposinf(d), 1.0, (d - x) / (d - c))
    out = np.where(x < b, rising, np.where(x <= c, 1.0, falling))
    out = np.where((x < a) | (x > d), 0.0, out)
    return np.where(np.isnan(x), np.nan, out)


def trapezoid(x, a, b, c, d):
    """:func:`trapezoids` for one finite number and one trapezoid, in plain floats (the
    MI samples one decision at a time, where numpy's per-call cost would dominate)."""
    if x < a or x > d:
        return 0.0
    if x < b:
        return 1.0 if a == -math.inf else (x - a) / (b - a)
    if x <= c:
        return 1.0
    return 1.0 if d == math.inf else (d - x) / (d - c)


def membership(kind, params, x):
    """Membership degrees of ``x`` (array) in one term."""
    return trapezoids(x, *as_trapezoid(kind, params))


@dataclass(frozen=True)
class Variable:
    name: str
    minimum: float
    maximum: float
    lock_range: bool
    terms: dict        # name -> (kind, params)


class RuleBaseError(ValueError):
    """An FLL rule base this engine cannot run."""


def _term(term, where):
    kind = type(term).__name__.lower()
    if kind == 'triangle':
        return kind, (term.left, term.top, term.right)
    if kind == 'trapezoid':
        return kind, (term.bottom_left, term.top_left, term.top_right, term.bottom_right)
    if kind == 'rectangle':
        return kind, (term.start, term.end)
    raise RuleBaseError(f'{where}: term {term.name!r} is a {type(term).__name__}; supported: '
                        'Triangle, Trapezoid, Rectangle')


def _variable(var, where):
    return Variable(var.name, float(var.minimum), float(var.maximum),
                    bool(getattr(var, 'lock_range', False)),
                    {t.name: _term(t, f'{where}: {var.name}') for t in var.terms})


def _expression(node, where):
    """An antecedent tree as nested tuples: ('is', var, term, negated) / ('and'|'or', l, r)."""
    if hasattr(node, 'left'):
        name = node.name.lower()
        if name not in ('and', 'or'):
            raise RuleBaseError(f'{where}: unsupported operator {node.name!r}')
        return (name, _expression(node.left, where), _expression(node.right, where))
    hedges = [h.name for h in node.hedges]
    if hedges not in ([], ['not']):
        raise RuleBaseError(f'{where}: unsupported hedges {hedges}; only "not"')
    return ('is', node.variable.name, node.term.name, hedges == ['not'])


class FuzzyEngine:
    """A Mamdani engine: ``evaluate(error=..., speed=...)`` returns the crisp output."""

    def __init__(self, inputs, output, rules, resolution, name='engine'):
        self.name = name
        self.inputs = {v.name: v for v in inputs}
        self.output = output
        self.rules = rules            # [(antecedent, output term name, weight)]
        dx = (output.maximum - output.minimum) / resolution
        # Midpoints of the output range, as fuzzylite's integral defuzzifiers sample it.
        self.samples = output.minimum + (np.arange(resolution) + 0.5) * dx
        self._consequents = np.array([membership(*output.terms[term], self.samples)
                                      for _, term, _ in rules])
        self._weights = np.array([w for _, _, w in rules])
        # Per input variable: its terms' vertices as arrays, and each term's column, so
        # that one vectorised call gives every membership of a variable.
        self._vertices, self._column = {}, {}
        for var in inputs:
            names = list(var.terms)
            self._vertices[var.name] = np.array(
                [as_trapezoid(*var.terms[n]) for n in names]).T
            self._column.update({(var.name, n): k for k, n in enumerate(names)})
        self._scalar_vertices = {name: [tuple(map(float, col)) for col in vertices.T]
                                 for name, vertices in self._vertices.items()}

    @classmethod
    def from_fll(cls, path):
        """Load an FLL file (parsed by pyfuzzylite) into a numpy engine."""
        import fuzzylite as fl
        try:
            engine = fl.FllImporter().from_file(path)
        except (OSError, SyntaxError, ValueError, KeyError) as exc:
            raise RuleBaseError(f'{path}: cannot read the rule base: {exc}') from exc
        return cls.from_engine(engine, path)

    @classmethod
    def from_engine(cls, engine, where='engine'):
        """Convert a pyfuzzylite Engine; checks it uses what this engine implements."""
        if len(engine.output_variables) != 1 or len(engine.rule_blocks) != 1:
            raise RuleBaseError(f'{where}: expected one output variable and one rule block')
        block = engine.rule_blocks[0]
        out_var = engine.output_variables[0]
        expected = {'conjunction': 'Minimum', 'disjunction': 'Maximum',
                    'implication': 'Minimum'}
        for attr, want in expected.items():
            got = type(getattr(block, attr)).__name__
            if got != want:
                raise RuleBaseError(f'{where}: {attr} must be {want}, got {got}')
        if type(out_var.aggregation).__name__ != 'Maximum':
            raise RuleBaseError(f'{where}: aggregation must be Maximum')
        defuzzifier = out_var.defuzzifier
        if type(defuzzifier).__name__ != 'LargestOfMaximum':
            raise RuleBaseError(f'{where}: defuzzifier must be LargestOfMaximum')
        inputs = [_variable(v, where) for v in engine.input_variables]
        output = _variable(out_var, where)
        rules = []
        for rule in block.rules:
            conclusions = rule.consequent.conclusions
            if len(conclusions) != 1 or conclusions[0].hedges:
                raise RuleBaseError(f'{where}: rule {rule.text!r}: expected one plain '
                                    'conclusion')
            rules.append((_expression(rule.antecedent.expression, f'{where}: {rule.text}'),
                          conclusions[0].term.name, float(rule.weight)))
        return cls(inputs, output, rules, int(defuzzifier.resolution), engine.name)

    def _degree_scalar(self, node, mu):
        if node[0] == 'is':
            _, var, term, negated = node
            degree = mu[var][self._column[(var, term)]]
            return 1.0 - degree if negated else degree
        left, right = self._degree_scalar(node[1], mu), self._degree_scalar(node[2], mu)
        return min(left, right) if node[0] == 'and' else max(left, right)

    def decide(self, **inputs):
        """:meth:`evaluate` for one finite value per input: the same output, computed in
        plain floats up to the aggregation (one numpy call over the sampled output)."""
        if set(inputs) != set(self.inputs):
            raise ValueError(f'{self.name}: expected inputs {sorted(self.inputs)}, got '
                             f'{sorted(inputs)}')
        mu = {}
        for name, var in self.inputs.items():
            x = float(inputs[name])
            if not math.isfinite(x):
                return math.nan
            if var.lock_range:
                x = min(max(x, var.minimum), var.maximum)
            mu[name] = [trapezoid(x, *v) for v in self._scalar_vertices[name]]
        degrees = [self._degree_scalar(rule[0], mu) * w
                   for rule, w in zip(self.rules, self._weights.tolist())]
        fired = [k for k, d in enumerate(degrees) if d > 0]
        if not fired:
            return math.nan
        fuzzy = np.minimum(self._consequents[fired[0]], degrees[fired[0]])
        for k in fired[1:]:
            np.maximum(fuzzy, np.minimum(self._consequents[k], degrees[k]), out=fuzzy)
        at_peak = np.flatnonzero(fuzzy >= fuzzy.max() - _TOLERANCE)
        return float(self.samples[at_peak[-1]])

    def _degree(self, node, mu):
        if node[0] == 'is':
            _, var, term, negated = node
            degree = mu[var][..., self._column[(var, term)]]
            return 1.0 - degree if negated else degree
        left, right = self._degree(node[1], mu), self._degree(node[2], mu)
        return np.minimum(left, right) if node[0] == 'and' else np.maximum(left, right)

    def evaluate(self, **inputs):
        """Crisp output for inputs given as scalars or equal-shaped arrays (NaN: no rule
        fired, or an input was NaN)."""
        missing = set(self.inputs) - set(inputs)
        if missing or set(inputs) - set(self.inputs):
            raise ValueError(f'{self.name}: expected inputs {sorted(self.inputs)}, got '
                             f'{sorted(inputs)}')
        values = {}
        for name, var in self.inputs.items():
            value = np.asarray(inputs[name], dtype=float)
            values[name] = np.clip(value, var.minimum, var.maximum) if var.lock_range else value
        shape = np.broadcast(*values.values()).shape
        mu = {name: trapezoids(np.broadcast_to(value, shape)[..., None],
                               *self._vertices[name]) for name, value in values.items()}
        degrees = np.stack([self._degree(rule[0], mu) for rule in self.rules]) * \
            self._weights.reshape((-1,) + (1,) * len(shape))
        # Implication (min) then aggregation (max) over the sampled output range.
        fuzzy = np.minimum(degrees[..., None], self._consequents.reshape(
            (len(self.rules),) + (1,) * len(shape) + (-1,))).max(axis=0)
        peak = fuzzy.max(axis=-1, keepdims=True)
        at_peak = fuzzy >= peak - _TOLERANCE
        last = fuzzy.shape[-1] - 1 - np.argmax(at_peak[..., ::-1], axis=-1)
        crisp = self.samples[last]
        fired = (degrees > 0).any(axis=0)
        invalid = np.isnan(degrees).any(axis=0)
        out = np.where(fired & ~invalid, crisp, np.nan)
        return float(out) if out.ndim == 0 else out
