"""Refused input, counted by reason and said in the node's log. No rclpy here."""
from collections import Counter
import math
import time


class Throttle:
    """Warns through ``logger`` (an rclpy logger) at most once every ``every`` seconds per
    reason. rclpy's ``throttle_duration_sec`` keeps one throttle per call site, so a node
    that says all its refusals in one place would leave a second kind of fault within those
    seconds unsaid; here each reason has its own."""

    def __init__(self, logger, every=2.0, clock=time.monotonic):
        if not every >= 0:
            raise ValueError(f'every must be a non-negative number of seconds, got {every!r}')
        self.logger = logger
        self.every = every
        self._clock = clock
        self._said = {}

    def warn(self, reason, text):
        """Say ``text`` unless ``reason`` was said less than ``every`` seconds ago."""
        self._say([reason], text)

    def new(self, counts, seen, text):
        """Say ``text`` once if the count of a reason in ``counts`` rose above ``seen``'s (a
        dict the call brings up to date) and that reason was not said within ``every``."""
        risen = [reason for reason, count in counts.items() if count > seen.get(reason, 0)]
        seen.update(counts)
        self._say(risen, text)

    def _say(self, reasons, text):
        now = self._clock()
        due = [r for r in reasons if now - self._said.get(r, -math.inf) >= self.every]
        for reason in due:
            self._said[reason] = now
        if due:
            self.logger.warning(text)


class Drops(Counter):
    """Counts of refused inputs by reason; :meth:`drop` counts one and warns through
    ``logger`` at most once every ``every`` seconds for each reason."""

    def __init__(self, logger, every=2.0, clock=time.monotonic):
        super().__init__()
        self.throttle = Throttle(logger, every, clock)

    def drop(self, reason, detail):
        self[reason] += 1
        self.throttle.warn(reason, f'{detail}; dropped so far: {dict(self)}')
