"""Closed loop over real DDS: simulator, planners, MI controller and mixer as processes,
a test operator publishing /teleop/cmd_vel like a person would."""
import math
import os
import time

from geometry_msgs.msg import PoseStamped, Twist
import pytest
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64, Int8, UInt32

from ros_harness import CLOCK, LATCHED, NodeProcess, Probe, SENSOR, stamp_seconds, steer_toward

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(HERE), 'config', 'scenarios')
RTF = 4.0
# The test operator's steering loop runs at 20 Hz of wall time: where the outcome depends
# on its steering (the conflict for control), the simulator runs slower, so that the loop
# closes at 10 Hz of simulated time.
STEERING_RTF = 2.0


class Graph:
    """The nodes of one closed-loop run and a probe watching them."""

    def __init__(self, scenario, loa, expert, mi=None, intent=False, rtf=RTF):
        sim = {'scenario': scenario, 'camera_enabled': False, 'real_time_factor': rtf}
        sim_time = {'use_sim_time': True}
        self.procs = [NodeProcess('sim_bridge', 'husky_sim', sim),
                      NodeProcess('mi_control', 'expert_planner',
                                  {**sim_time, 'scenario': scenario, **expert}),
                      NodeProcess('mi_control', 'navigator', sim_time),
                      NodeProcess('mi_control', 'control_mixer',
                                  {**sim_time, 'initial_loa': loa})]
        if mi is not None:
            self.procs.append(NodeProcess('mi_control', 'mi_controller',
                                          {**sim_time, 'controller': mi}))
        if intent:
            self.procs.append(NodeProcess('intent_inference', 'intent_filter',
                                          {**sim_time, 'scenario': scenario}))
        self.probe = Probe()
        p = self.probe
        self.clock = p.subscribe('/clock', Clock, CLOCK)
        self.pose = p.subscribe('/pose', PoseStamped, SENSOR)
        self.loa = p.subscribe('/mi/loa', Int8, LATCHED)
        self.collisions = p.subscribe('/sim/collisions', UInt32, LATCHED)
        self.expert = p.subscribe('/expert/cmd_vel', Twist)
        self.ema = p.subscribe('/mi/error_ema', Float64)
        self.teleop = p.publisher('/teleop/cmd_vel', Twist)
        p.wait_for(lambda: len(self.pose) > 0 and len(self.loa) > 0 and len(self.expert) > 5,
                   60, 'the graph to come up')
        p.wait_matched(self.teleop)
        self.loa_log = []       # (sim time, LOA) as observed

    def now(self):
        return stamp_seconds(self.clock.last.clock)

    def position(self):
        p = self.pose.last.pose.position
        return p.x, p.y

    def near(self, goal, distance=0.6):
        x, y = self.position()
        return math.hypot(goal[0] - x, goal[1] - y) <= distance

    def run(self, seconds, operator=None, until=None):
        """Let ``seconds`` of simulated time pass, the operator publishing at 20 Hz."""
        end = self.now() + seconds
        while self.now() < end and not (until and until()):
            if operator is not None:
                self.teleop.publish(operator())
            if not self.loa_log or self.loa_log[-1][1] != self.loa.last.data:
                self.loa_log.append((self.now(), self.loa.last.data))
            time.sleep(0.05)

    def close(self):
        self.probe.close()
        codes = {p.name: p.stop() for p in self.procs}
        assert set(codes.values()) == {0}, codes


@pytest.fixture
def graphs():
    made = []

    def make(*args, **kwargs):
        made.append(Graph(*args, **kwargs))
        return made[-1]
    yield make
    for g in made:
        g.close()


def test_autonomy_reaches_the_goal_without_collision(graphs):
    scenario = os.path.join(CONFIG, 'wall_and_boxes.yaml')
    g = graphs(scenario, loa=2, expert={'target_source': 'fixed', 'fixed_goal': 'A'})
    goal = (3.5, 3.5)
    assert not g.near(goal)
    g.run(90.0, until=lambda: g.near(goal, 0.5))
    assert g.near(goal, 0.5), f'stopped at {g.position()}'
    assert g.collisions.last.data == 0
    assert [loa for _, loa in g.loa_log] == [2]


def test_operator_stops_and_fuzzy_mi_hands_control_to_autonomy(graphs):
    scenario = os.path.join(HERE, 'scenarios', 'mi_long_room.yaml')
    goal = (8.0, 0.0)
    g = graphs(scenario, loa=1, expert={'target_source': 'fixed', 'fixed_goal': 'A'},
               mi='fuzzy')
    g.run(8.0, operator=lambda: steer_toward(g.pose.last.pose, goal))
    assert [loa for _, loa in g.loa_log] == [1], 'switched while the operator drove well'
    driven = g.position()[0] + 8.0
    assert driven > 2.0
    stop = g.now()
    g.run(20.0, operator=Twist, until=lambda: g.loa.last.data == 2)
    switched = g.now()
    assert g.loa.last.data == 2, 'the MI never took control during the 20 s stop'
    assert switched - stop < 20.0
    g.run(80.0, operator=Twist, until=lambda: g.near(goal))
    assert g.near(goal), f'autonomy stopped at {g.position()}'
    assert g.collisions.last.data == 0


def test_autonomy_stops_for_a_box_the_map_does_not_show(graphs):
    scenario = os.path.join(HERE, 'scenarios', 'unmapped_box.yaml')
    g = graphs(scenario, loa=2, expert={'target_source': 'fixed', 'fixed_goal': 'A'})
    g.run(45.0, until=lambda: g.position()[0] > 0.0)
    x, _ = g.position()
    # Stopped short of the box's near face (x = -0.4) with the bumper 0.5 m ahead.
    assert -3.0 < x < -0.4 - 0.495, f'at x = {x:.2f}'
    assert g.collisions.last.data == 0
    assert g.loa.last.data == 2
    # Without the box the same hall is driven to its end (the operator-stops test below).


@pytest.mark.parametrize('mi', ['threshold', 'fuzzy'])
def test_a_blind_laser_slows_autonomy_and_the_mi_hands_control_back(graphs, mi):
    scenario = os.path.join(HERE, 'scenarios', 'blind_area.yaml')
    g = graphs(scenario, loa=2, expert={'target_source': 'fixed', 'fixed_goal': 'A'}, mi=mi)
    g.run(40.0, until=lambda: g.position()[0] >= -1.0)
    entered = g.now()
    assert g.position()[0] >= -1.0, f'never reached the area: {g.position()}'
    g.run(20.0, until=lambda: g.loa.last.data == 1)
    assert g.loa.last.data == 1, 'the MI did not give control back'
    assert g.now() - entered <= 10.0
    # Slowed there: it got no more than a couple of metres into the blind area.
    assert g.position()[0] < 1.0
    assert g.collisions.last.data == 0


@pytest.mark.parametrize('intent_aware', [True, False], ids=['fuzzy_intent', 'fuzzy'])
def test_conflict_for_control(graphs, intent_aware):
    """Both arms serve the operator-assigned goal A, and both run the intent filter; only
    the rule base differs."""
    scenario = os.path.join(HERE, 'scenarios', 'mi_conflict.yaml')
    a, b = (8.0, -4.0), (-4.0, 4.5)
    g = graphs(scenario, loa=1, expert={'target_source': 'fixed', 'fixed_goal': 'A'},
               mi='fuzzy_intent' if intent_aware else 'fuzzy', intent=True, rtf=STEERING_RTF)
    g.run(6.0, operator=lambda: steer_toward(g.pose.last.pose, a))
    assert [loa for _, loa in g.loa_log] == [1]
    turned = g.now()
    g.run(45.0, operator=lambda: steer_toward(g.pose.last.pose, b),
          until=lambda: g.near(b) or g.loa.last.data != 1)
    if intent_aware:
        assert g.near(b), f'the operator did not get to B: {g.position()}'
        assert [loa for _, loa in g.loa_log] == [1], f'the MI took control: {g.loa_log}'
    else:
        # The design's problem, kept as the baseline: serving A, the MI grabs control from
        # an operator who deliberately heads for B.
        assert g.loa.last.data == 2, 'the fixed-goal MI did not switch'
        assert g.loa_log[-1][0] - turned < 20.0
        assert not g.near(b)
