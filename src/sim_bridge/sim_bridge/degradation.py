"""Sensor degradation from scenario events: laser noise and dropouts, camera noise, latency.

Each event applies inside its time window and/or area (both when both are given). The
random draws come from generators the caller seeds, so a run is repeatable.
"""
import numpy as np


class Degradation:
    """The scenario's degradation events, queried by time and robot position."""

    def __init__(self, events):
        self.events = list(events)

    def _active(self, kind, t, x, y):
        return [e for e in self.events if e.type == kind and e.active(t, x, y)]

    def laser(self, ranges, t, x, y, rng, range_min, range_max):
        """Return the ranges with active noise and dropouts applied (a new array).

        Noise is Gaussian on every finite reading, clipped to the sensor's range, and a
        beam with no return reads a phantom one (uniform over the range) with the event's
        ``phantom`` probability; a dropped beam reads NaN (REP 117: an invalid
        measurement).
        """
        out = np.array(ranges, dtype=np.float32)
        noise = self._active('laser_noise', t, x, y)
        dropout = self._active('laser_dropout', t, x, y)
        if not (noise or dropout):
            return out
        finite = np.isfinite(out)
        if noise:
            sigma = float(np.sqrt(sum(e.sigma ** 2 for e in noise)))
            noisy = out + rng.normal(0.0, sigma, out.shape).astype(np.float32)
            out[finite] = np.clip(noisy[finite], range_min, range_max)
            quiet = 1.0
            for event in noise:
                quiet *= 1.0 - event.phantom
            phantom = np.isposinf(out) & (rng.random(out.shape) >= quiet)
            out[phantom] = rng.uniform(range_min, range_max, int(phantom.sum()))
        if dropout:
            keep = 1.0
            for event in dropout:
                keep *= 1.0 - event.probability
            out[rng.random(out.shape) >= keep] = np.nan
        return out

    def camera_noise(self, image, t, x, y, rng):
        """Return the image with active Gaussian pixel noise (sigma in 0-255 units)."""
        noise = self._active('camera_noise', t, x, y)
        if not noise:
            return image
        sigma = float(np.sqrt(sum(e.sigma ** 2 for e in noise)))
        noisy = image.astype(np.float32) + rng.normal(0.0, sigma, image.shape)
        return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)

    def camera_delay(self, t, x, y):
        """Extra latency (s) before a frame captured now is published."""
        return sum(e.delay for e in self._active('camera_latency', t, x, y))
