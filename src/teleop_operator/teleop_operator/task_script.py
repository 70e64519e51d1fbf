"""A scenario's task script, leg by leg, for a person at the keyboard or the console.

The experimenter's part of a human trial: it tells the operator which goal to drive to,
moves on to the next leg when the scenario says the leg is over (the goal reached, near a
point or a goal, a time), and names the true goal from the moment the operator is told it,
as the simulated operator does, so that a person's session is scored like a simulated
one. The legs are the simulated operator's (``leg_plan``: random legs come from the same
seed). No rclpy here.
"""
from dataclasses import dataclass

from teleop_common.param_spec import ParameterError
from teleop_common.paths import resolve_config_path
from teleop_common.scenario import leg_over, leg_plan, load_scenario
from teleop_common.timeline import Timeline


def task_scenario(path, who):
    """The scenario of a node's ``scenario`` parameter, refused when it has no task."""
    if not path:
        raise ParameterError(f"parameter 'scenario': {who} needs a scenario file")
    scenario = load_scenario(resolve_config_path(path))
    if scenario.task is None:
        raise ParameterError(f"parameter 'scenario': {scenario.path} has no task")
    return scenario


def resumable(state, warn, scenario, seed):
    """The place in the task a killed node left in ``state`` (a CrashState), or None when
    there is none or it is another scenario's or seed's."""
    found = state.resume(warn)
    if found is None or (found.get('scenario'), found.get('seed')) != (scenario.path, seed):
        return None
    return found


# How the instruction of a finished task begins (the keyboard ends its session on it).
COMPLETE = 'Task complete'


def is_complete(text):
    """True for the instruction of a finished task."""
    return text.startswith(COMPLETE)


@dataclass(frozen=True)
class TaskStep:
    """Where the task is after one pose: the leg and its goal (index), whether this pose
    began a leg or ended the task, and the instruction for the operator."""

    leg: int
    goal: int
    changed: bool
    done: bool
    text: str


class TaskScript:
    """Steps a scenario's task on the robot's poses, on a :class:`Timeline` (a clock that
    goes back neither stretches a timed leg nor replays a pause)."""

    def __init__(self, scenario, seed):
        if scenario.task is None:
            raise ValueError(f'scenario {scenario.name!r} has no task')
        self.scenario = scenario
        self.names = [g[0] for g in scenario.goals]
        self.legs = leg_plan(scenario, seed)
        self.leg = -1
        self.started = None
        self.done = False
        self.done_at = None
        self.timeline = Timeline()

    def instruction(self, t=None):
        """What the operator is asked to do now (at time t: a scripted pause)."""
        if self.done:
            return f'{COMPLETE} ({len(self.legs)} legs): stop the robot'
        if self.leg < 0:
            return 'Waiting for the task to start'
        goal, _, click = self.legs[self.leg]
        text = f'Leg {self.leg + 1}/{len(self.legs)}: drive to {self.names[goal]}'
        text += f' (click {self.names[goal]} first)' if click else ''
        return text + ('' if t is None else self._pause(t))

    def _pause(self, t):
        """The scripted pause at time t, as the simulated operator keeps it (the operator's
        degradation of an MI scenario), or ''."""
        for pause in self.scenario.task.pauses:
            start, end = pause.window
            if start <= t < end:
                if pause.kind == 'stop':
                    return f'; now stop and wait until t={end:g} s (as if distracted)'
                return (f'; now drive at {100 * pause.speed_factor:.0f} % of your speed until '
                        f't={end:g} s')
        return ''

    def resume(self, leg, started, timeline=None):
        """Carry on with ``leg``, begun at ``started`` on the timeline whose state is
        ``timeline`` (a restarted node)."""
        if not 0 <= leg < len(self.legs):
            raise ValueError(f'no leg {leg} (the task has {len(self.legs)})')
        if timeline is not None:
            self.timeline = Timeline.from_state(timeline)
        self.leg, self.started, self.done = leg, float(started), False

    def step(self, t, x, y):
        """The task at clock time t with the robot at (x, y)."""
        t = self.timeline(t)
        changed = False
        if not self.done:
            if self.leg < 0:
                self.leg, self.started, changed = 0, t, True
            else:
                goal, until, _ = self.legs[self.leg]
                if leg_over(self.scenario, goal, until, self.started, t, x, y):
                    if self.leg + 1 < len(self.legs):
                        self.leg, self.started, changed = self.leg + 1, t, True
                    else:
                        self.done, self.done_at, changed = True, t, True
        return TaskStep(self.leg, self.legs[self.leg][0], changed, self.done,
                        self.instruction(t))
