"""reproduce: a further held-out set (seeds from --first-seed) or other scenarios are
recorded without tables of their own, bad seed ranges and scenarios are refused, and the grid
search keeps every worker busy."""
import io
import json

import pytest

from teleop_sessions import reproduce


def test_a_further_held_out_set_writes_no_tables(tmp_path):
    out, results = tmp_path / 'sessions', tmp_path / 'results'
    trial = out / 's1a-expert-s6'
    trial.mkdir(parents=True)
    (trial / 'metadata.yaml').write_text('recorded: already\n')    # nothing to run
    assert reproduce.main(['--root', str(tmp_path), '--out', str(out), '--results',
                           str(results), '--first-seed', '6', '--seeds', '1',
                           '--mi-seeds', '0', '--only', 's1a-expert']) == 0
    assert sorted(p.name for p in results.iterdir()) == ['trials.json']
    assert json.loads((results / 'trials.json').read_text()) == {'trials': 1, 'failed': []}


@pytest.mark.parametrize('args', [['--first-seed', '0'], ['--seeds', '-1'],
                                  ['--mi-seeds', '-2']])
def test_a_bad_seed_range_is_refused(tmp_path, args, capsys):
    with pytest.raises(SystemExit):
        reproduce.main(['--root', str(tmp_path), '--out', str(tmp_path / 's'),
                        '--results', str(tmp_path / 'r')] + args)
    assert '--first-seed must be >= 1' in capsys.readouterr().err


def test_other_scenarios_are_recorded_as_intent_trials_without_tables(tmp_path, monkeypatch):
    asked = []
    monkeypatch.setattr(reproduce, 'run_all',
                        lambda root, out, todo, *rest: asked.extend(todo) or [])
    (tmp_path / 'config' / 'scenarios').mkdir(parents=True)
    (tmp_path / 'config' / 'scenarios' / 's1a.yaml').write_text('name: s1a\n')
    mine = tmp_path / 'my_room2.yaml'
    mine.write_text('name: my_room2\n')
    results = tmp_path / 'results'
    assert reproduce.main(['--root', str(tmp_path), '--out', str(tmp_path / 'sessions'),
                           '--results', str(results), '--first-seed', '3', '--seeds', '2',
                           '--scenarios', str(mine), 's1a', '--workers', '1']) == 0
    assert [t['name'] for t in asked] == [f'{s}-{p}-s{k}' for s in ('my_room2', 's1a')
                                          for p in reproduce.PROFILES for k in (3, 4)]
    assert {t['scenario'] for t in asked} == {
        str(mine), str(tmp_path / 'config' / 'scenarios' / 's1a.yaml')}
    assert {t['mi'] for t in asked} == {'off'}
    assert sorted(p.name for p in results.iterdir()) == ['trials.json']


@pytest.mark.parametrize('name, message', [('nowhere', "no scenario 'nowhere'"),
                                           ('My-Room.yaml', "'My-Room' must be lower case")])
def test_a_scenario_that_cannot_be_recorded_is_refused(tmp_path, name, message, capsys):
    (tmp_path / 'My-Room.yaml').write_text('name: x\n')
    with pytest.raises(SystemExit):
        reproduce.main(['--root', str(tmp_path), '--out', str(tmp_path / 's'), '--results',
                        str(tmp_path / 'r'), '--scenarios', str(tmp_path / name)
                        if name.endswith('.yaml') else name])
    assert message in capsys.readouterr().err


def _fake_accuracies(args):
    path, variants = args
    return [float(len(path) * 10 + v) for v in variants]


@pytest.mark.parametrize('workers', [1, 2, 3, 7])
@pytest.mark.parametrize('trials', [1, 2])
def test_the_grid_scores_the_same_however_its_trials_are_split(monkeypatch, workers, trials):
    # Workers fork, so they see the patched module: a trial scores each configuration by
    # its number and its name, and an uneven split (5 configurations) shows any misfit.
    monkeypatch.setattr(reproduce, 'search_variants', lambda: list(range(5)))
    monkeypatch.setattr(reproduce, '_accuracies', _fake_accuracies)
    paths = ['a' * (k + 1) for k in range(trials)]
    variants, scores = reproduce.grid_scores(paths, workers, stream=io.StringIO())
    expected = [sum(len(p) * 10 + v for p in paths) / trials for v in range(5)]
    assert variants == list(range(5)) and scores.tolist() == expected


def test_the_grid_holds_each_profiles_default_and_a_change_of_each_constant_it_searches():
    from intent_inference.filter import PROFILES
    variants = reproduce.search_variants()
    # Without a proximity weight its radius does nothing (the grid keeps it at 3 m).
    params = [v.params() for v in variants]
    params = [p.with_overrides(near_radius=0.0) if p.near_weight == 0 else p for p in params]
    for profile, grid in reproduce.SEARCH.items():
        mine = [p for v, p in zip(variants, params) if v.profile == profile]
        assert PROFILES[profile] in mine, profile
        for name, values in grid.items():
            if name not in ('l_norm_auto', 'near_radius'):
                assert {getattr(p, name) for p in mine} == set(values), (profile, name)
    # The grid searches more than the defaults: every constant it lists takes two values or
    # more (near_radius matters only with near_weight above 0).
    assert all(len(set(values)) > 1 for grid in reproduce.SEARCH.values()
               for name, values in grid.items() if name != 'near_radius')
    assert any(v.l_norm_auto for v in variants) and not all(v.l_norm_auto for v in variants)


def test_only_records_a_subset_and_never_tables_it_alone(tmp_path, monkeypatch, capsys):
    asked = []
    monkeypatch.setattr(reproduce, 'run_all',
                        lambda root, out, todo, *rest: asked.extend(todo) or [])
    results = tmp_path / 'results'
    argv = ['--root', str(tmp_path), '--out', str(tmp_path / 'sessions'), '--results',
            str(results), '--seeds', '2', '--mi-seeds', '0']
    # The S1B trials are recorded, but the tables would be of S1B alone: none is written.
    assert reproduce.main(argv + ['--only', 's1b-']) == 0
    assert [t['name'] for t in asked] == [f's1b-{p}-s{k}' for p in reproduce.PROFILES
                                          for k in (1, 2)]
    assert not results.exists() or list(results.iterdir()) == []
    assert 'no table written, since it would be of some trials only' in capsys.readouterr().out
    # A text no trial name holds is refused, showing what names look like.
    with pytest.raises(SystemExit):
        reproduce.main(argv + ['--only', 's9'])
    assert "--only 's9': no trial name contains it (names look like 's1a-" in \
        capsys.readouterr().err
