"""reproduce's command line: a further held-out set (seeds from --first-seed) is recorded
without tables of its own, and bad seed ranges are refused."""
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
