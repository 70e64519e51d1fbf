"""The fault campaign (fault_campaign.py) in CI, with short waits: malformed input on every
subscribed topic of a running graph, SIGKILL and restart of every node, a clock jump."""
import pytest

from fault_campaign import REFUSALS, run, SUBSCRIBERS

# The campaign runs once, in the module's fixture: about 2 minutes, more on a loaded machine.
pytestmark = pytest.mark.timeout(900)


@pytest.fixture(scope='module')
def results(tmp_path_factory):
    return run(str(tmp_path_factory.mktemp('faults')))


def test_no_node_dies_of_malformed_input_and_every_one_keeps_working(results):
    rows = results['injections']
    assert {r['topic'] for r in rows} == set(SUBSCRIBERS)
    assert len(rows) > 100
    assert [r for r in rows if not r['survived']] == []
    assert [r for r in rows if not r['working']] == []
    # The node names the refused input: non-finite poses are never taken silently, and a
    # huge goal set or path is refused by its count, before it is deserialized.
    for row in rows:
        if row['topic'] == '/pose' and row['fault'] == 'non-finite':
            assert row['log'], row
        said = REFUSALS.get((row['node'], row['topic'], row['fault']))
        if said:
            assert said in row['log'], row
    assert len([r for r in rows if (r['node'], r['topic'], r['fault']) in REFUSALS]) == 3


def test_every_node_comes_back_after_sigkill(results):
    restarts = {r['node']: r for r in results['restarts']}
    assert len(restarts) == 8
    for name, row in restarts.items():
        assert row['survived'] and row['gap'] is not None and row['gap'] < 30, row
        assert row['left_behind'] == 0, row
    # The nodes that build fields had a worker to lose.
    assert restarts['intent_filter']['children'] and restarts['expert_planner']['children']
    assert 'continuing the bag' in restarts['session_recorder']['log']
    assert 'resuming' in restarts['control_mixer']['log']
    assert 'resuming' in restarts['sim_operator']['log']


def test_the_graph_survives_a_clock_jump_and_the_bag_stays_readable(results):
    rows = {r['node']: r for r in results['clock_jump']}
    assert all(r['survived'] and r['working'] for r in rows.values())
    # The MI restarts its sampling, the recorder a split; the mixer's deadman has its own
    # test (test_mixer_dds.py).
    assert 'clock went back' in rows['mi_controller']['log']
    assert 'clock went back' in rows['session_recorder']['log']
    assert results['bag_readable'] and results['bag_messages'] > 1000
    # Named, so that a node that hangs on SIGINT shows in the failure.
    assert {name: code for name, code in results['exit_codes'].items() if code != 0} == {}
