"""Evaluation metrics on plain timelines (SPEC section 5). No rclpy, no bag reading.

Intent: accuracy, recognition delay per segment, log-loss, how often the estimate changes.
MI: completion time, switches by initiator, false switches, reaction times, time in each
LOA.
"""
from dataclasses import dataclass
import math

import numpy as np

RECOGNITION_HOLD = 1.0    # s the estimate must stay right to count as recognition


@dataclass(frozen=True)
class Segment:
    """A stretch of the trial during which the operator's true goal is ``goal``."""

    start: float
    end: float
    goal: int


def segments(truth, t_end):
    """Segments from a true-goal timeline [(t, goal)] (a change per entry), up to t_end."""
    out = []
    for k, (t, goal) in enumerate(truth):
        if out and out[-1].goal == goal:
            continue
        end = truth[k + 1][0] if k + 1 < len(truth) else t_end
        if out:
            out[-1] = Segment(out[-1].start, t, out[-1].goal)
        out.append(Segment(t, max(end, t), goal))
    if out:
        out[-1] = Segment(out[-1].start, max(t_end, out[-1].start), out[-1].goal)
    return out


def truth_at(segs, times):
    """The true goal at each time (-1 outside every segment)."""
    times = np.asarray(times, dtype=float)
    out = np.full(times.shape, -1, dtype=int)
    for seg in segs:
        out[(times >= seg.start) & (times < seg.end)] = seg.goal
    if segs:
        out[times == segs[-1].end] = segs[-1].goal
    return out


def accuracy(times, estimates, segs):
    """Percentage of updates (within the trial) at which the estimate is the true goal."""
    truth = truth_at(segs, times)
    inside = truth >= 0
    if not inside.any():
        return math.nan
    return 100.0 * float(np.mean(np.asarray(estimates)[inside] == truth[inside]))


def recognition(times, estimates, seg, hold=RECOGNITION_HOLD):
    """Time of the first update in ``seg`` after which the estimate equals the segment's
    goal without interruption for ``hold`` seconds (within the segment), or None."""
    times = np.asarray(times, dtype=float)
    estimates = np.asarray(estimates)
    idx = np.flatnonzero((times >= seg.start) & (times <= seg.end))
    for pos, i in enumerate(idx):
        if estimates[i] != seg.goal:
            continue
        t0 = times[i]
        if t0 + hold > seg.end + 1e-9:
            return None
        broken = any(estimates[j] != seg.goal for j in idx[pos:] if times[j] <= t0 + hold)
        if not broken:
            return float(t0)
    return None


def delays(times, estimates, segs, hold=RECOGNITION_HOLD):
    """Per segment: its start, goal, delay (its full length if never recognised) and
    whether it was recognised."""
    out = []
    for seg in segs:
        at = recognition(times, estimates, seg, hold)
        out.append({'start': seg.start, 'end': seg.end, 'goal': seg.goal,
                    'recognised': at is not None,
                    'delay': (at - seg.start) if at is not None else seg.end - seg.start})
    return out


def click_wait(segs, clicks, lead=1.0):
    """(seconds, changes): from each change of goal (every segment after the first) to
    the first click on its goal (``clicks``: [(t, goal)], from ``lead`` s before the
    change, which then counts 0), summed over the changes that have one in their segment.
    An estimate that needs the click is wrong at least that long; so is any estimate when
    the operator acts on a change when they click, as the simulated operators do."""
    wait, count = 0.0, 0
    for seg in segs[1:]:
        at = [t for t, goal in clicks if goal == seg.goal and seg.start - lead <= t <= seg.end]
        if at:
            wait += max(0.0, min(at) - seg.start)
            count += 1
    return wait, count


def changes_per_minute(times, estimates):
    """How often the estimate changes, per minute of updates (0 for fewer than 2): an
    estimate that jumps between goals is of little use to whatever follows it."""
    times = np.asarray(times, dtype=float)
    if len(times) < 2 or times[-1] <= times[0]:
        return 0.0
    return 60.0 * float(np.count_nonzero(np.diff(estimates))) / (times[-1] - times[0])


def log_loss(times, beliefs, segs):
    """Mean over updates of -log10 P(true goal)."""
    truth = truth_at(segs, times)
    inside = truth >= 0
    if not inside.any():
        return math.nan
    beliefs = np.asarray(beliefs, dtype=float)
    p = beliefs[np.flatnonzero(inside), truth[inside]]
    return float(np.mean(-np.log10(np.maximum(p, 1e-300))))


def time_in_loa(loa_timeline, t_start, t_end):
    """Seconds spent at each LOA between t_start and t_end, from [(t, loa)] changes."""
    out = {}
    for k, (t, loa) in enumerate(loa_timeline):
        nxt = loa_timeline[k + 1][0] if k + 1 < len(loa_timeline) else t_end
        a, b = max(t, t_start), min(nxt, t_end)
        if b > a:
            out[int(loa)] = out.get(int(loa), 0.0) + (b - a)
    return out


def first_after(events, t, window):
    """The first event time in [t, t + window], or None."""
    later = [e for e in events if t <= e <= t + window]
    return min(later) if later else None


def wilcoxon_text(a, b):
    """The paired Wilcoxon signed-rank p of ``a`` against ``b`` as text, '-' with fewer
    than two pairs or none that differ."""
    # Imported here: scipy.stats takes 0.7 s to import, and only the tables need it, not
    # the evaluation a session ends with.
    from scipy.stats import wilcoxon
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if len(a) < 2 or np.allclose(a, b):
        return '-'
    return f'{wilcoxon(a, b).pvalue:.3g}'
