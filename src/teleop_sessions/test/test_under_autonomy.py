"""The commands-under-autonomy page: its trials, and its tables from session reports."""
import os

import pytest
import yaml

from teleop_sessions import under_autonomy as ua

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
CONFIG = os.path.join(ROOT, 'config', 'commands_under_autonomy')


def report(completion, switches, accuracy, delay, false_at=()):
    agreement = {'equal_estimates': 190, 'matched_updates': 200, 'live_updates': 201,
                 'max_abs_difference': 0.002}
    return {'bag': 'x', 'live_vs_offline': agreement,
            'mi': {'completion_time': completion, 'operator_switches': switches,
                   'collisions': 0, 'false_switches': len(false_at),
                   'false_switch_times': list(false_at)},
            'intent': {'live': {'accuracy': accuracy, 'mean_delay': delay}}}


def rows(seeds):
    """Read saves 6 s and the take-over, names B sooner, on every operator and seed."""
    out = {}
    for k, (profile, seed) in enumerate((p, s) for p in ua.PROFILES for s in seeds):
        out[(profile, seed, 'hands_off')] = ua.session_row(report(50.0 + k, 1, 74.0 + k, 7.5))
        out[(profile, seed, 'read')] = ua.session_row(
            report(44.0 + 1.1 * k, 0, 86.0 + k, 3.5, false_at=(26.7,) if k == 0 else ()))
    return out


def test_trials_pair_both_arms_with_parameter_files_that_exist():
    made = ua.trials((1, 2), CONFIG)
    assert len(made) == 2 * 3 * len(ua.ARMS)
    assert {t['arm'] for t in made} == set(ua.ARMS)
    for t in made:
        assert os.path.exists(t['params']), t['params']
        assert t['mi'] == 'fuzzy_intent' and t['target'] == 'intent'
    with open(os.path.join(CONFIG, 'hands_off.yaml'), encoding='utf-8') as handle:
        hands_off = yaml.safe_load(handle)
    with open(os.path.join(CONFIG, 'read.yaml'), encoding='utf-8') as handle:
        read = yaml.safe_load(handle)
    # The arms differ only in the filter's command_beta; the operators steer in both.
    assert hands_off['intent_filter']['ros__parameters'] == {'command_beta': 0.0}
    assert 'intent_filter' not in read
    assert hands_off['sim_operator'] == read['sim_operator']
    assert all(p['watch_steer'] > 0 for p in read['sim_operator']['ros__parameters'].values())


def test_a_report_without_mi_or_live_belief_is_refused_by_name():
    with pytest.raises(ValueError, match='no MI timeline'):
        ua.session_row({'bag': 'sessions/x', 'mi': {}, 'intent': {'live': {}}})
    with pytest.raises(ValueError, match='sessions/y'):
        ua.session_row({'bag': 'sessions/y', 'mi': {'completion_time': 1.0}, 'intent': {}})


def test_table_rows_means_and_paired_tests():
    lines = ua.seed_table(rows((3, 4, 5)), (3, 4, 5), 'Held out')
    table = [line for line in lines if line.startswith('| ')]
    assert [line.split(' | ')[0] for line in table[1:]] == [
        '| expert', '| novice', '| distracted', '| all']
    every = table[-1].split(' | ')
    assert every[1] == '9'
    # hands off then read, per metric: completion 54 and 48 s on average over the 9.
    assert every[2].startswith('54.0 ±') and every[3].startswith('48.4 ±')
    assert every[4] == '1.00 ± 0.00' and every[5] == '0.00 ± 0.00'
    text = '\n'.join(lines)
    assert 'Paired Wilcoxon p over the 9 pairs: completion 0.00391' in text
    assert 'false switches: 0 and 1' in text
    assert 'expert seed 3 read at 26.7 s' in text


def test_unpaired_sessions_are_left_out_and_the_other_seed_set_too():
    some = rows((1, 2, 3))
    del some[('novice', 3, 'read')]
    lines = ua.seed_table(some, (3,), 'Held out')
    assert '| novice |' not in '\n'.join(lines)
    assert 'over the 2 pairs' in '\n'.join(lines)


def test_page_has_both_seed_sets_and_the_sweep():
    seeds = (1, 2, 3, 4, 5)
    sweeps = {(p, s): [(40.0 + 10 * i, 10.0 - i) for i in range(len(ua.SWEEP))]
              for p in ua.PROFILES for s in seeds}
    text = ua.page(rows(seeds), sweeps, seeds, 6.0)
    assert '**Tuning seeds 1, 2**' in text and '**Held-out seeds 3, 4, 5**' in text
    assert '| 2 | 70.0 | 70.0 | 7.00 |' in text
    assert text.count('| command_beta (offline)') == 1
    assert 'Held out (seeds 3, 4, 5), read against hands off: completion' in text
    # 15 read sessions of 190 equal estimates in 200 shared updates each.
    assert 'the same goal at 2850 of the 3000 updates both made (3015 live)' in text
    assert 'at most 0.002 apart' in text


def test_a_task_not_completed_leaves_only_its_completion_out():
    some = rows((3, 4, 5))
    some[('expert', 3, 'read')]['completion'] = None
    lines = ua.seed_table(some, (3, 4, 5), 'Held out')
    every = [line for line in lines if line.startswith('| all')][0].split(' | ')
    assert every[1] == '9'
    text = '\n'.join(lines)
    assert 'completion 0.00781' in text and 'accuracy 0.00391' in text
