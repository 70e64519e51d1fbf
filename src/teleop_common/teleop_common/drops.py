"""Refused input, counted by reason and said in the node's log. No rclpy here."""
from collections import Counter


class Drops(Counter):
    """Counts of refused inputs by reason; :meth:`drop` counts one and warns through
    ``logger`` (an rclpy logger) at most once every ``every`` seconds."""

    def __init__(self, logger, every=2.0):
        super().__init__()
        self.logger = logger
        self.every = every

    def drop(self, reason, detail):
        self[reason] += 1
        self.logger.warning(f'{detail}; dropped so far: {dict(self)}',
                            throttle_duration_sec=self.every)
