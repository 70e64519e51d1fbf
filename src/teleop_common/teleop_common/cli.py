"""Command-line helpers shared by the project's tools. No rclpy."""
import argparse
import math


def positive(kind):
    """An argparse ``type``: a finite ``kind`` (int or float) above 0, so that a count or a
    duration of 0 is refused naming its option instead of failing later in the run."""
    what = 'a whole number' if kind is int else 'a number'

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'expected {what}, got {text!r}') from None
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f'expected {what} above 0, got {text!r}')
        return value
    parse.__name__ = f'positive {kind.__name__}'
    return parse
