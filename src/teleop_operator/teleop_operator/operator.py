"""A simulated operator that drives like a person, not like the expert planner.

It follows the scenario's task script leg by leg, chooses its own route through random
via points, reacts to its own change of mind with a delay, steers with correlated heading
noise, keeps to its speed limits, pauses and looks around; it clicks on the new goal at an
intent change when the script says so. Everything random comes from generators seeded by
(seed, purpose), so a run is repeatable for a seed and the same observed poses.
No rclpy here.
"""
from dataclasses import dataclass, fields
import math

import numpy as np

from teleop_common.grid_paths import descend, lookahead_point, visible, wrap
from teleop_common.scenario import leg_over, leg_plan
from teleop_common.timeline import Timeline

_ROUTE, _NOISE, _PAUSE, _LOOK, _CLICK = 1, 2, 3, 4, 6
WALL_COMFORT = 0.6    # m of clearance beyond the inflation below which it slows its route
LOOK_LIMIT = 4.0      # s: a look-around never lasts longer
TRUST_WINDOW = 6.0    # s the operator watches autonomy before it takes control back
TRUST_PROGRESS = 0.5  # the robot must have got this much closer (m) in that time
VIA_PASSED = 0.6     # m: a via point this close counts as passed
STUCK_TIME = 4.0     # s of pushing without getting anywhere before it backs off
STUCK_DISTANCE = 0.15  # m: "not getting anywhere"
BACK_OFF = 1.5       # s of reversing (while turning) to get free
GIVE_UP_GAIN = 0.3   # m of its own way to the goal that counts as getting closer
TELEOP, AUTONOMY = 1, 2


@dataclass(frozen=True)
class OperatorProfile:
    """How one kind of operator drives (config/sim_operator.yaml)."""

    speed: float = 0.4                 # cruise speed (m/s)
    max_angular: float = 1.0           # rad/s
    heading_gain: float = 2.0          # rad/s per rad of heading error
    turn_in_place: float = 70.0        # deg: turn on the spot beyond this error
    lookahead: float = 1.2             # m along the route
    reaction_delay: float = 1.0        # s between a change of mind and acting on it
    heading_noise: float = 0.1         # rad, standard deviation of the steering error
    noise_time: float = 2.0            # s, correlation time of the steering error
    via_points: int = 1                # random via points per leg
    via_spread: float = 1.0            # m, lateral spread of via points
    pause_rate: float = 0.0            # random pauses per minute
    pause_min: float = 2.0             # s
    pause_max: float = 5.0             # s
    look_rate: float = 0.0             # look-around turns per minute
    look_angle: float = 45.0           # deg
    click_noise: float = 0.3           # m, how far from the goal a click lands
    # Share of its cruise speed it pushes toward its own goal while autonomy drives (a
    # person who would go elsewhere steers, though the mixer does not forward it): 0
    # hands off.
    watch_steer: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value) or value < 0:
                raise ValueError(f'operator profile: {f.name} must be >= 0, got {value}')
        if self.watch_steer > 1:
            raise ValueError(f'operator profile: watch_steer must be in [0, 1], got '
                             f'{self.watch_steer}')
        if self.speed <= 0 or self.max_angular <= 0 or self.lookahead <= 0:
            raise ValueError('operator profile: speed, max_angular and lookahead must be > 0')
        if self.pause_max < self.pause_min:
            raise ValueError('operator profile: pause_max must be >= pause_min')


@dataclass(frozen=True)
class Action:
    """What the operator does at one step."""

    linear: float
    angular: float
    true_goal: int        # index of the goal it is heading for (-1 before it starts)
    click: tuple = None   # (x, y) clicked this step, or None
    done: bool = False
    status: str = ''      # driving, reacting, pausing, looking, watching, giving up, done
    loa_request: int = None   # an LOA the operator asks for this step, or None
    gave_up: int = None   # the leg (index) it gave up this step, or None


@dataclass
class _Leg:
    goal: int
    until: object
    click: bool
    start: float
    waypoints: list


class SimOperator:
    """Steps an operator through a scenario's task on a planning grid of the known map.

    Like a person who cannot get there, it gives a leg up after ``give_up`` seconds of
    driving without getting GIVE_UP_GAIN closer to its goal (a goal walled in, a gap too
    narrow for the robot) and goes on with the next leg. It keeps its time on a
    :class:`Timeline`: a clock that goes back neither stretches a leg nor replays a pause.
    """

    def __init__(self, scenario, planning, profile, seed, step=0.05, give_up=120.0):
        task = scenario.task
        if task is None:
            raise ValueError(f'scenario {scenario.name!r} has no task for the operator')
        if not give_up > 0:
            raise ValueError(f'give_up must be > 0 s, got {give_up}')
        self.scenario = scenario
        self.planning = planning
        self.profile = profile
        self.seed = int(seed)
        self.step_dt = step
        self.names = [g[0] for g in scenario.goals]
        self.goals = np.array([(g[1], g[2]) for g in scenario.goals])
        self.task = task
        self.legs = leg_plan(scenario, self.seed)
        self.timeline = Timeline()
        self._rng = {k: np.random.default_rng([self.seed, k])
                     for k in (_ROUTE, _NOISE, _PAUSE, _LOOK, _CLICK)}
        self._fields = {}
        self._speed = np.clip(planning.clearance() / WALL_COMFORT, 0.05, 1.0)
        self._leg = None
        self._index = -1
        self._noise = 0.0
        self._last = (0.0, 0.0)
        self._react_until = -math.inf
        self._click_at = None
        self._pause_until = -math.inf
        self._look = None
        self._look_until = -math.inf
        self._watch = []
        self._watched = False
        self._reclaimed_at = -math.inf
        self._pushing = []
        self._backing_until = -math.inf
        self._back_turn = 0.0
        self.give_up = float(give_up)
        self._best = math.inf
        self._stalled = 0.0
        self.given_up = []
        self.done = False

    @property
    def leg_index(self):
        return self._index

    def _field(self, x, y):
        """Travel time to (x, y) at a speed that drops near obstacles: a person keeps to
        the middle of a corridor or a door rather than scraping along the wall."""
        key = (round(float(x), 2), round(float(y), 2))
        if key not in self._fields:
            self._fields[key] = self.planning.geodesic(*key, speed=self._speed)
        return self._fields[key]

    def _map_way(self, a, b):
        """Its way on the map from point a to point b (inf where the map has none)."""
        return float(self._field(*b)[self.planning.snapped_cell(*a)])

    def _way(self, a, b):
        """Its way from point a to point b: the map's, or the straight line where the map
        has none."""
        way = self._map_way(a, b)
        return way if math.isfinite(way) else math.hypot(b[0] - a[0], b[1] - a[1])

    def unreachable_legs(self, x, y):
        """Indices of the legs whose goal the map gives no way to from (x, y)."""
        return [k for k, (goal, _, _) in enumerate(self.legs)
                if not math.isfinite(self._map_way((x, y), self.goals[goal]))]

    def _route(self, x, y, goal):
        """Random via points between the robot and the goal, then the goal itself."""
        p = self.profile
        gx, gy = self.goals[goal]
        direct = self._field(gx, gy)[self.planning.snapped_cell(x, y)]
        points = []
        dx, dy = gx - x, gy - y
        length = math.hypot(dx, dy) or 1.0
        for k in range(int(p.via_points)):
            u = (k + 1) / (p.via_points + 1)
            offset = self._rng[_ROUTE].normal(0.0, p.via_spread)
            vx = x + u * dx - offset * dy / length
            vy = y + u * dy + offset * dx / length
            row, col = self.planning.snapped_cell(vx, vy)
            vx, vy = self.planning.cell_center(row, col)
            via = self._field(vx, vy)
            detour = via[self.planning.snapped_cell(x, y)] + \
                via[self.planning.snapped_cell(gx, gy)]
            # A person picks a way round, not a wild detour or a dead end.
            if math.isfinite(detour) and detour <= 1.5 * direct + 2.0:
                points.append((vx, vy))
        return points + [(float(gx), float(gy))]

    def _leg_over(self, t, x, y):
        leg = self._leg
        return leg_over(self.scenario, leg.goal, leg.until, leg.start, t, x, y)

    def progress(self):
        """(leg index, the leg's start time on the timeline, whether its click is still to
        come), what a restarted operator needs to :meth:`resume` with the timeline's state;
        None before the first leg."""
        if self._leg is None:
            return None
        return self._index, self._leg.start, self._click_at is not None

    def resume(self, t, x, y, index, started, click_pending, timeline=None):
        """Carry on with leg ``index``, begun at ``started``, from (x, y) at time t (a
        restarted operator; ``timeline``: the state of the one it kept): no second
        reaction delay, the click only if it was still to come."""
        if not 0 <= index < len(self.legs):
            raise ValueError(f'no leg {index} (the task has {len(self.legs)})')
        if timeline is not None:
            self.timeline = Timeline.from_state(timeline)
        t = self.timeline(t)
        goal, until, click = self.legs[index]
        self._index = index
        self._leg = _Leg(goal, until, click, started, self._route(x, y, goal))
        self._click_at = t if click and click_pending else None
        self._best, self._stalled = math.inf, 0.0

    def _start_leg(self, t, x, y, index):
        goal, until, click = self.legs[index]
        self._index = index
        self._leg = _Leg(goal, until, click, t, self._route(x, y, goal))
        self._best, self._stalled = math.inf, 0.0
        # A new goal: how autonomy did for the old one says nothing about it.
        self._watch = []
        if index > 0:
            self._react_until = t + self.profile.reaction_delay
        if click:
            self._click_at = t + (self.profile.reaction_delay if index > 0 else 0.0)

    def _scripted_pause(self, t):
        for pause in self.task.pauses:
            if pause.window[0] <= t < pause.window[1]:
                return 0.0 if pause.kind == 'stop' else pause.speed_factor
        return None

    def _random_events(self, t, yaw):
        """Start a random pause or look-around (Poisson arrivals at the profile's rates)."""
        p, dt = self.profile, self.step_dt
        if t >= self._pause_until and self._look is None:
            if self._rng[_PAUSE].random() < p.pause_rate / 60.0 * dt:
                self._pause_until = t + self._rng[_PAUSE].uniform(p.pause_min, p.pause_max)
            elif self._rng[_LOOK].random() < p.look_rate / 60.0 * dt:
                side = 1.0 if self._rng[_LOOK].random() < 0.5 else -1.0
                self._look = [wrap(yaw + side * math.radians(p.look_angle)), yaw]
                self._look_until = t + LOOK_LIMIT

    def _watching(self, t, x, y):
        """While autonomy drives: None if it heads for the operator's goal, else a request
        to take control back (the robot has not got closer for a while)."""
        gx, gy = self.goals[self._leg.goal]
        remaining = self._field(gx, gy)[self.planning.snapped_cell(x, y)]
        self._watch = [(w, r) for w, r in self._watch if t - w <= TRUST_WINDOW] + \
            [(t, remaining)]
        watched = self._watch[-1][0] - self._watch[0][0]
        stuck = not math.isfinite(remaining) or \
            self._watch[0][1] - remaining < TRUST_PROGRESS
        if watched >= TRUST_WINDOW - self.step_dt and stuck and \
                t - self._reclaimed_at > TRUST_WINDOW:
            self._reclaimed_at = t
            self._watch = []
            return TELEOP
        return None

    def _steer_watching(self, x, y, yaw):
        """While autonomy drives: ``watch_steer`` of its speed forward, turning toward
        the way to its own goal from here (no via points, no noise: a person showing
        where they want to go)."""
        p = self.profile
        if p.watch_steer <= 0:
            return 0.0, 0.0
        gx, gy = self.goals[self._leg.goal]
        field = self._field(gx, gy)
        target = (gx, gy)
        if math.isfinite(field[self.planning.snapped_cell(x, y)]):
            path = descend(field, self.planning, x, y, 40) + [(gx, gy)]
            target = lookahead_point([(x, y)] + path, p.lookahead,
                                     lambda a, b: visible(self.planning, a, b))
        alpha = wrap(math.atan2(target[1] - y, target[0] - x) - yaw)
        return p.watch_steer * p.speed, max(-p.max_angular,
                                            min(p.max_angular, p.heading_gain * alpha))

    def step(self, t, x, y, yaw, loa=TELEOP):
        """The operator's action at time t for the robot at (x, y, yaw) with the level of
        autonomy ``loa``: in teleoperation it drives, under autonomy it watches."""
        t = self.timeline(t)
        if self.done:
            return Action(0.0, 0.0, self._leg.goal if self._leg else -1, done=True,
                          status='done')
        if self._leg is None:
            self._start_leg(t, x, y, 0)
        elif self._leg_over(t, x, y):
            if self._index + 1 >= len(self.legs):
                self.done = True
                return Action(0.0, 0.0, self._leg.goal, done=True, status='done')
            self._start_leg(t, x, y, self._index + 1)
        click = None
        if self._click_at is not None and t >= self._click_at:
            self._click_at = None
            gx, gy = self.goals[self._leg.goal]
            noise = self._rng[_CLICK].normal(0.0, self.profile.click_noise, 2)
            click = (float(gx + noise[0]), float(gy + noise[1]))
        goal = self._leg.goal
        if loa == AUTONOMY:
            self._last = (0.0, 0.0)
            self._look = None
            self._watched = True
            v, w = self._steer_watching(x, y, yaw)
            return Action(v, w, goal, click, status='watching',
                          loa_request=self._watching(t, x, y))
        self._watch = []
        if self._watched:
            # Autonomy has moved the robot: a person picks a way on from where it is now,
            # not back to a point of the way they had in mind before.
            self._watched = False
            self._leg.waypoints = self._route(x, y, goal)
        if t < self._react_until:
            # Still going the old way while deciding: a person does not turn at once.
            return Action(*self._last, goal, click, status='reacting')
        self._random_events(t, yaw)
        scripted = self._scripted_pause(t)
        if t < self._pause_until or scripted == 0.0:
            self._last = (0.0, 0.0)
            return Action(0.0, 0.0, goal, click, status='pausing')
        if self._look is not None:
            target_yaw = self._look[0]
            error = wrap(target_yaw - yaw)
            if abs(error) < 0.1 or t > self._look_until:
                self._look.pop(0)
                self._look_until = t + LOOK_LIMIT
                if not self._look:
                    self._look = None
            w = math.copysign(min(self.profile.max_angular, 1.5 * abs(error)), error)
            self._last = (0.0, w)
            return Action(0.0, w, goal, click, status='looking')
        if self._no_closer(x, y):
            index = self._index
            self.given_up.append(index)
            self._last = (0.0, 0.0)
            if index + 1 >= len(self.legs):
                self.done = True
                return Action(0.0, 0.0, goal, click, done=True, status='done', gave_up=index)
            self._start_leg(t, x, y, index + 1)
            return Action(0.0, 0.0, self._leg.goal, click, status='giving up', gave_up=index)
        if t < self._backing_until:
            self._last = (-0.2, self._back_turn)
            return Action(-0.2, self._back_turn, goal, click, status='backing off')
        v, w = self._drive(x, y, yaw)
        if scripted is not None:
            v *= scripted
        if self._stuck(t, x, y, v):
            # Pushing against something: back off turning, then find a way again.
            self._backing_until = t + BACK_OFF
            self._back_turn = 0.6 if self._rng[_ROUTE].random() < 0.5 else -0.6
            self._leg.waypoints = self._route(x, y, goal)
            self._pushing = []
        self._last = (v, w)
        return Action(v, w, goal, click, status='driving')

    def _no_closer(self, x, y):
        """True once it has driven ``give_up`` s without getting closer to the goal along
        its own way, via points and all (never while there: a leg may end by time)."""
        gx, gy = self.goals[self._leg.goal]
        points = [(x, y)] + self._leg.waypoints
        left = sum(self._way(a, b) for a, b in zip(points, points[1:]))
        if left < self._best - GIVE_UP_GAIN or \
                math.hypot(gx - x, gy - y) <= self.task.reach_distance:
            self._best, self._stalled = left, 0.0
        else:
            self._stalled += self.step_dt
        return self._stalled >= self.give_up - 1e-9

    def _stuck(self, t, x, y, v):
        """True when it has been commanding forward motion for STUCK_TIME without moving."""
        if v < 0.1:
            self._pushing = []
            return False
        self._pushing = [p for p in self._pushing if t - p[0] <= STUCK_TIME] + [(t, x, y)]
        t0, x0, y0 = self._pushing[0]
        return t - t0 >= STUCK_TIME - self.step_dt and math.hypot(x - x0, y - y0) < \
            STUCK_DISTANCE

    def _drive(self, x, y, yaw):
        p = self.profile
        waypoints = self._leg.waypoints
        while len(waypoints) > 1 and math.hypot(waypoints[0][0] - x,
                                                waypoints[0][1] - y) < VIA_PASSED:
            waypoints.pop(0)
        wx, wy = waypoints[0]
        field = self._field(wx, wy)
        if math.isfinite(field[self.planning.snapped_cell(x, y)]):
            path = descend(field, self.planning, x, y, 40) + [(wx, wy)]
            target = lookahead_point([(x, y)] + path, p.lookahead,
                                     lambda a, b: visible(self.planning, a, b))
        else:
            target = (wx, wy)      # no way round on the map: head straight for it
        decay = math.exp(-self.step_dt / max(p.noise_time, 1e-6))
        self._noise = decay * self._noise + math.sqrt(1 - decay ** 2) * \
            self._rng[_NOISE].normal(0.0, p.heading_noise)
        alpha = wrap(math.atan2(target[1] - y, target[0] - x) - yaw + self._noise)
        w = max(-p.max_angular, min(p.max_angular, p.heading_gain * alpha))
        if abs(alpha) > math.radians(p.turn_in_place):
            return 0.0, w
        gx, gy = self.goals[self._leg.goal]
        near = min(1.0, math.hypot(gx - x, gy - y) / 1.0) if len(waypoints) == 1 else 1.0
        return p.speed * max(0.0, math.cos(alpha)) * max(near, 0.3), w
