"""The numpy Mamdani engine: memberships at breakpoints, hand-worked decisions, and the
same output as pyfuzzylite (the reference) on a grid through every breakpoint."""
import math
import os

import fuzzylite as fl
import numpy as np
import pytest

from mi_control.fuzzy import FuzzyEngine, membership, RuleBaseError

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'fuzzy')
PLAIN = os.path.join(CONFIG, 'mi_fuzzy.fll')
INTENT = os.path.join(CONFIG, 'mi_fuzzy_intent.fll')


@pytest.fixture(scope='module')
def plain():
    return FuzzyEngine.from_fll(PLAIN)


@pytest.fixture(scope='module')
def intent():
    return FuzzyEngine.from_fll(INTENT)


@pytest.mark.parametrize('var, term, points', [
    ('error', 'small', {0.0: 1, 0.035: 1, 0.0475: 0.5, 0.06: 0, 0.07: 0}),
    ('error', 'medium', {0.045: 0, 0.05: 0.5, 0.055: 1, 0.065: 1, 0.0725: 0.5, 0.08: 0}),
    ('error', 'large', {0.065: 0, 0.075: 0.5, 0.085: 1, 0.1: 1}),
    ('speed', 'reverse', {-0.4: 1, -0.03: 1, -0.025: 0.5, -0.02: 0, 0.0: 0}),
    ('speed', 'zero', {-0.03: 0, -0.015: 0.5, 0.0: 1, 0.015: 0.5, 0.03: 0}),
    ('speed', 'forward', {0.02: 0, 0.025: 0.5, 0.03: 1, 0.4: 1}),
])
def test_membership_at_every_breakpoint(plain, var, term, points):
    kind, params = plain.inputs[var].terms[term]
    for x, expected in points.items():
        assert membership(kind, params, x) == pytest.approx(expected, abs=1e-9), (term, x)


def test_output_terms_and_rectangles(intent):
    change = intent.output.terms['change']
    no_change = intent.output.terms['no_change']
    assert membership(*change, np.array([0.0, 0.5, 1.0])).tolist() == [0.0, 0.5, 1.0]
    assert membership(*no_change, np.array([-1.0, -0.5, 0.0])).tolist() == [1.0, 0.5, 0.0]
    teleop = intent.inputs['current_loa'].terms['teleop']
    assert membership(*teleop, np.array([1.0, 2.0])).tolist() == [1.0, 0.0]


def test_hand_worked_decisions(plain):
    # Error 0.09 is fully large, speed 0.2 fully forward: rule 2 fires at 1 -> change; the
    # largest of maxima of the triangle (0, 1, 1) sampled at 200 midpoints is 0.995.
    assert plain.evaluate(error=0.09, speed=0.2) == pytest.approx(0.995)
    # Error 0.02 is fully small: only no_change, whose maximum is at -1 (first midpoint).
    assert plain.evaluate(error=0.02, speed=0.2) == pytest.approx(-0.995)
    # Large error while reversing: rule 3 wins, no change.
    assert plain.evaluate(error=0.09, speed=-0.2) == pytest.approx(-0.995)
    # Error 0.075: medium 0.5, large 0.5 -> change and no_change both at 0.5; the
    # largest x at the maximum lies on change's plateau: 0.995.
    assert plain.evaluate(error=0.075, speed=0.2) == pytest.approx(0.995)
    # Error 0.07: medium 1, large 0.25 -> no_change at 1 dominates.
    assert plain.evaluate(error=0.07, speed=0.2) < 0
    # Out of range inputs are clamped to the range (lock-range), NaN stays NaN.
    assert plain.evaluate(error=0.5, speed=0.9) == pytest.approx(0.995)
    assert np.isnan(plain.evaluate(error=np.nan, speed=0.2))


def test_intent_rule_zero_overrides(intent):
    # Large error, moving forward, in teleoperation: switch when navigating ...
    assert intent.evaluate(error=0.095, speed=0.3, current_loa=1, task=0) > 0
    # ... but not while the operator explores, however large the error.
    assert intent.evaluate(error=0.095, speed=0.3, current_loa=1, task=1) < 0
    # In autonomy the task does not matter.
    assert intent.evaluate(error=0.095, speed=0.3, current_loa=2, task=1) > 0


def reference(path, inputs):
    engine = fl.FllImporter().from_file(path)
    names = list(inputs)
    out = np.empty(np.shape(inputs[names[0]]))
    for idx in np.ndindex(out.shape):
        for name in names:
            engine.input_variable(name).value = float(inputs[name][idx])
        engine.process()
        out[idx] = engine.output_variable('change_LOA').value
    return out


def breakpoints(path, name, low, high, count):
    """An even grid over [low, high] with each of the variable's term breakpoints and a point
    just past it: where a membership function's edge is off by one, the outputs differ."""
    engine = fl.FllImporter().from_file(path)
    edges = {float(v) for term in engine.input_variable(name).terms
             for v in term.parameters().split()}
    values = set(np.linspace(low, high, count)) | edges | {v + 1e-4 for v in edges}
    return np.array(sorted(v for v in values if low <= v <= high))


def test_dense_grid_equals_pyfuzzylite(plain):
    error, speed = np.meshgrid(breakpoints(PLAIN, 'error', 0.0, 0.1, 26),
                               breakpoints(PLAIN, 'speed', -0.4, 0.4, 21))
    ours = plain.evaluate(error=error, speed=speed)
    ref = reference(PLAIN, {'error': error, 'speed': speed})
    both = ~np.isnan(ours) & ~np.isnan(ref)
    assert both.mean() > 0.99
    np.testing.assert_allclose(ours[both], ref[both], atol=1e-9)
    assert np.array_equal(np.isnan(ours), np.isnan(ref))


def test_intent_grid_equals_pyfuzzylite(intent):
    error, speed, loa, task = np.meshgrid(np.linspace(0.0, 0.1, 21), np.linspace(-0.4, 0.4, 17),
                                          [1.0, 2.0], [0.0, 1.0], indexing='ij')
    inputs = {'error': error, 'speed': speed, 'current_loa': loa, 'task': task}
    ours = intent.evaluate(**inputs)
    ref = reference(INTENT, inputs)
    both = ~np.isnan(ours) & ~np.isnan(ref)
    np.testing.assert_allclose(ours[both], ref[both], atol=1e-9)
    assert np.array_equal(np.isnan(ours), np.isnan(ref))


def test_unsupported_rule_base_is_refused(tmp_path):
    text = open(PLAIN).read().replace('LargestOfMaximum 200', 'Centroid 200')
    path = tmp_path / 'centroid.fll'
    path.write_text(text)
    with pytest.raises(RuleBaseError, match='defuzzifier must be LargestOfMaximum'):
        FuzzyEngine.from_fll(str(path))
    with pytest.raises(ValueError, match='expected inputs'):
        FuzzyEngine.from_fll(PLAIN).evaluate(error=0.1)


def test_the_one_sample_path_gives_the_array_paths_outputs():
    for path in (PLAIN, INTENT):
        engine = FuzzyEngine.from_fll(path)
        names = sorted(engine.inputs)
        rng = np.random.default_rng(3)
        for _ in range(2000):
            values = {n: rng.uniform(engine.inputs[n].minimum - 0.05,
                                     engine.inputs[n].maximum + 0.05) for n in names}
            array, one = engine.evaluate(**values), engine.decide(**values)
            assert (math.isnan(array) and math.isnan(one)) or array == one, values
        assert math.isnan(engine.decide(**{n: math.nan for n in names}))
