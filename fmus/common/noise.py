"""Zero-mean Gaussian measurement noise (the paper's Table 1), reproducible by seed.

One generator, written the same way here and in fmus/native/noise.c, so that the
pythonfmu and the native sensors give the same numbers for the same seed: MT19937 seeded
as Python's random.seed(int) (whose random() CPython keeps the same across versions), and
Gaussian pairs by Box-Muller as CPython's random.gauss draws them:
u1, u2 uniform on [0, 1): z1 = cos(2 pi u1) sqrt(-2 ln(1 - u2)), z2 = sin(2 pi u1) sqrt(...).
"""
import math
import random

TWOPI = 2.0 * math.pi


class GaussianNoise:
    """Adds N(0, sigma_i^2) to each channel, one draw per channel per sample.

    Every channel draws on every sample, even with sigma 0, so that changing one sigma
    does not shift the noise of the others."""

    def __init__(self, sigmas, seed):
        self.sigmas = list(sigmas)
        self.rng = random.Random(seed)
        self.silent = not any(self.sigmas)
        self._next = None

    def gauss(self):
        """One N(0, 1) draw: the first of a Box-Muller pair, then the second."""
        if self._next is not None:
            z, self._next = self._next, None
            return z
        x2pi = self.rng.random() * TWOPI
        g2rad = math.sqrt(-2.0 * math.log(1.0 - self.rng.random()))
        self._next = math.sin(x2pi) * g2rad
        return math.cos(x2pi) * g2rad

    def sample(self, truth):
        """truth + noise, channel by channel, in the truth's units (sigma in the same)."""
        if self.silent:  # no noise at all: nothing to draw, no stream to keep aligned
            return list(truth)
        return [x + s * self.gauss() for x, s in zip(truth, self.sigmas)]
