"""The intent ablation: its file is checked entry by entry, its table splits tuning from
held-out trials and tests every row against the first."""
import os

import pytest

from teleop_sessions.ablation import load_entries, table, trial_paths

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config',
                      'intent_ablation.yaml')


def write(tmp_path, text):
    path = tmp_path / 'ablation.yaml'
    path.write_text(text)
    return str(path)


def test_the_shipped_file_loads_and_starts_with_the_default():
    entries = load_entries(CONFIG)
    assert entries[0].variant.profile == 'progress' and entries[0].variant.overrides == ()
    assert len({e.label for e in entries}) == len(entries) > 10
    boir = next(e for e in entries if e.variant.profile == 'boir')
    assert boir.variant.params().w_phi == 0.6


@pytest.mark.parametrize('name', ['click_update_comparison.yaml', 'pose_rate_comparison.yaml'])
def test_the_shipped_comparisons_load_and_start_with_the_default(name):
    entries = load_entries(os.path.join(os.path.dirname(CONFIG), name))
    first = entries[0].variant
    assert (first.profile, first.overrides, first.click_update, first.pose_rate) == \
        ('progress', (), True, None)
    assert len(entries) > 2


@pytest.mark.parametrize('text, message', [
    ('variants: []', 'non-empty list'),
    ('variants:\n  - {label: a, variant: "profile=progress", extra: 1}',
     r'variants\[0\]: expected exactly'),
    ('variants:\n  - {label: a, variant: "profile=progress"}\n'
     '  - {label: a, variant: "profile=boir"}', 'new non-empty text'),
    ('variants:\n  - {label: a, variant: "profile=progres"}', 'unknown profile'),
    ('variants:\n  - {label: a, variant: "profile=progress,bogus=1"}', 'bogus'),
    ('variants:\n  - {label: a, variant: "profile=progress,delta=1.5"}', 'delta'),
    ('variants:\n  - {label: a, variant: "profile=progress,path_model=straight"}',
     'path_model'),
    ('variants:\n  - {label: a, variant: "profile=progress,rate=0"}', 'rate'),
])
def test_a_bad_entry_is_refused_naming_it(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        load_entries(write(tmp_path, text))


def test_a_good_file_is_not_refused(tmp_path):
    entries = load_entries(write(tmp_path, 'variants:\n  - {label: a, variant: '
                                           '"profile=progress,delta=0.1,rate=20"}'))
    assert entries[0].variant.rate == 20.0
    assert entries[0].variant.params().delta == 0.1


def two_entries(tmp_path):
    return load_entries(write(tmp_path, 'variants:\n'
                                        '  - {label: default, variant: "profile=progress"}\n'
                                        '  - {label: original, variant: "profile=boir"}'))


def test_table_splits_tuning_from_held_out_and_averages_per_scenario(tmp_path):
    entries = two_entries(tmp_path)
    nan = float('nan')
    scores = {
        # Tuning trials: only the tuning column reads them.
        's1a-expert-s1': [(50.0, 0.5, 1.0), (10.0, 0.9, 9.0)],
        's1a-novice-s2': [(70.0, 0.5, 1.0), (30.0, 0.9, 9.0)],
        # Held-out trials: two rows of two and one trial.
        's1a-expert-s3': [(90.0, 0.2, 1.0), (80.0, 0.4, 2.0)],
        's1a-novice-s4': [(100.0, 0.1, nan), (90.0, 0.3, 4.0)],
        's2-expert-s3': [(60.0, 0.3, 5.0), (40.0, 0.6, 8.0)],
    }
    lines = table(scores, entries)
    header = next(line for line in lines if line.startswith('| change'))
    assert '| S1A | S2 |' in header
    rows = [line.split(' | ') for line in lines if line.startswith('| **default') or
            line.startswith('| original')]
    default, original = rows
    # tuning, held-out, S1A, S2, delay (NaN left out), log-loss, p
    assert default[1:7] == ['60.0', '83.3', '95.0', '60.0', '3.00', '0.200']
    assert original[1:7] == ['20.0', '70.0', '85.0', '40.0', '4.67', '0.433']
    assert default[7] == 'reference |' and original[7] != '- |'
    assert any('2 tuning trials' in line and '3 held-out trials (seeds 3, 4)' in line
               for line in lines)


def test_table_of_tuning_trials_only_has_as_many_cells_in_every_row(tmp_path):
    lines = table({'s1a-expert-s1': [(50.0, 0.5, 1.0), (10.0, 0.9, 9.0)]}, two_entries(tmp_path))
    rows = [line for line in lines if line.startswith('|')]
    assert len(rows) == 4
    assert len({row.count('|') for row in rows}) == 1, rows
    assert rows[2].split(' | ')[1:3] == ['50.0', '-']


def test_table_refuses_a_name_that_is_not_an_intent_trial(tmp_path):
    with pytest.raises(ValueError, match='not an intent trial'):
        table({'m1_operator_distraction-fuzzy-fixed-expert-s3': [(1.0, 0.1, 1.0)] * 2},
              two_entries(tmp_path))
    with pytest.raises(ValueError, match='no intent trials'):
        table({}, two_entries(tmp_path))


def test_trial_paths_keep_recorded_intent_trials_only(tmp_path):
    for name in ('s1b-expert-s3', 'm1_operator_distraction-fuzzy-fixed-expert-s3',
                 'office201-clicks-expert-s201', 's2-novice-s1', 'my_room-brisk2-s4'):
        (tmp_path / name).mkdir()
        (tmp_path / name / 'metadata.yaml').write_text('{}')
    (tmp_path / 's3a-expert-s1').mkdir()          # not recorded (no metadata)
    (tmp_path / 's1b-expert-s3.run.log').write_text('')
    assert [os.path.basename(p) for p in trial_paths(str(tmp_path))] == \
        ['my_room-brisk2-s4', 's1b-expert-s3', 's2-novice-s1']


def test_a_sessions_folder_that_is_missing_or_holds_no_trial_is_refused(tmp_path, capsys):
    from teleop_sessions.ablation import main
    assert main(['--config', CONFIG, '--sessions', str(tmp_path / 'none')]) == 2
    assert f"no folder {tmp_path / 'none'}" in capsys.readouterr().err
    assert main(['--config', CONFIG, '--sessions', str(tmp_path)]) == 2
    assert f'no intent trials in {tmp_path}' in capsys.readouterr().err
