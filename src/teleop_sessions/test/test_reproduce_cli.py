"""reproduce: a further held-out set (seeds from --first-seed) is recorded without tables
of its own, bad seed ranges are refused, and the grid search keeps every worker busy."""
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
