"""MI metrics on a synthetic session: who switched, false switches, reaction times."""
import os

import numpy as np
import pytest

from mi_control.evaluation import mi_metrics, Variant
from mi_control.session_data import Session
from sim_bridge.scenario import load_scenario

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def synthetic():
    scenario = load_scenario(os.path.join(CONFIG, 'scenarios', 'm1_operator_distraction.yaml'))
    t = np.arange(0.0, 60.0, 0.05)
    # Drives toward A (6, -3) along y = -3 at 0.3 m/s, except during the scripted stop
    # 12-15 s (autonomy carries on from 15 s); within 0.7 m of A at x = 5.3 m: t = 40.67 s.
    speed = np.where((t >= 12) & (t < 15), 0.0, 0.3)
    x = np.minimum(-6.0 + np.cumsum(speed) * 0.05, 6.0)
    poses = np.column_stack([t, x, np.full_like(t, -3.0), np.zeros_like(t)])
    teleop = np.column_stack([t, np.where((t >= 12) & (t < 32), 0.0, 0.3)])
    s = Session('synthetic', {'mi': 'fuzzy'}, scenario, poses=poses)
    s.grid = scenario.world.rasterise(0.05)
    s.truth = [(0.0, 0)]
    s.loa = [(0.0, 1), (15.2, 2), (38.0, 1), (40.5, 2)]
    s.loa_changes = [15.1, 40.4]          # robot-initiated
    s.loa_requests = [(37.9, 1)]          # the operator took control back
    s.teleop_speed = teleop
    s.start, s.end = 0.0, 60.0
    s.collisions = 1
    return s


def test_switches_by_initiator_false_switches_and_reaction():
    m = mi_metrics(synthetic())
    assert [(sw['t'], sw['by']) for sw in m['switches']] == [
        (15.2, 'robot'), (38.0, 'operator'), (40.5, 'robot')]
    assert m['robot_switches'] == 2 and m['operator_switches'] == 1
    # The takeover during the scripted stop answers it; the one at 40.5 s took control
    # from an operator driving toward its goal: false.
    assert m['false_switches'] == 1
    assert m['reactions'] == [{'degradation': 'operator_pause', 'start': 12.0,
                               'reaction': pytest.approx(3.2)}]
    assert m['time_in_loa'] == {'teleop': pytest.approx(15.2 + 2.5),
                                'autonomy': pytest.approx(60.0 - 17.7)}
    assert m['collisions'] == 1
    assert m['completion_time'] == pytest.approx(40.65, abs=0.06)


def test_variant_parsing():
    v = Variant.parse('fast:profile=thesis,delta=0.1,path_model=euclidean,l_norm_auto=true')
    assert (v.name, v.profile, v.path_model) == ('fast', 'thesis', 'euclidean')
    assert v.l_norm_auto
    assert v.overrides == (('delta', 0.1),)
    with pytest.raises(ValueError):
        Variant.parse(':delta=0.1')
