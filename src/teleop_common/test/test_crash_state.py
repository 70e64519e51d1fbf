"""The state file a killed node finds again: written on a change and once a period."""
import json

from teleop_common.crash_state import CrashState


def read(path):
    with open(path, encoding='utf-8') as handle:
        return json.load(handle)


def test_keep_writes_a_change_at_once_and_an_unchanged_state_once_a_period(tmp_path):
    path = tmp_path / 'node.json'
    state = CrashState(str(path), 60.0)
    state.keep({'leg': 0, 'last': 1.0}, changed=True)
    assert read(path) == {'leg': 0, 'last': 1.0}
    state.keep({'leg': 0, 'last': 2.0}, changed=False, every=60.0)
    assert read(path)['last'] == 1.0                 # within the period: not written
    state.keep({'leg': 1, 'last': 2.5}, changed=True, every=60.0)
    assert read(path) == {'leg': 1, 'last': 2.5}     # a change is written at once
    state.keep({'leg': 1, 'last': 3.0}, changed=False, every=0.0)
    assert read(path)['last'] == 3.0                 # the period has passed: written


def test_a_state_is_resumed_until_a_clean_stop_and_a_corrupt_one_is_reported(tmp_path):
    path = tmp_path / 'node.json'
    state = CrashState(str(path), 60.0)
    warnings = []
    assert state.resume(warnings.append) is None     # nothing left by an earlier run
    state.keep({'leg': 2}, changed=True)
    assert CrashState(str(path), 60.0).resume(warnings.append) == {'leg': 2}
    assert CrashState(str(path), 0.0).resume(warnings.append) is None   # resuming off
    state.clear()
    assert CrashState(str(path), 60.0).resume(warnings.append) is None
    path.write_text('{"leg": ', encoding='utf-8')
    assert CrashState(str(path), 60.0).resume(warnings.append) is None
    assert 'not resumed' in warnings[-1] and str(path) in warnings[-1]
