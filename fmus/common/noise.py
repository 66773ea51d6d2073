"""Zero-mean Gaussian measurement noise (the paper's Table 1), reproducible by seed."""
import random


class GaussianNoise:
    """Adds N(0, sigma_i^2) to each channel, one draw per channel per sample.

    Every channel draws on every sample, even with sigma 0, so that changing one sigma
    does not shift the noise of the others. Python's Mersenne Twister and its gauss()
    give the same numbers for the same seed on every platform."""

    def __init__(self, sigmas, seed):
        self.sigmas = list(sigmas)
        self.rng = random.Random(seed)
        self.silent = not any(self.sigmas)

    def sample(self, truth):
        """truth + noise, channel by channel, in the truth's units (sigma in the same)."""
        if self.silent:  # no noise at all: nothing to draw, no stream to keep aligned
            return list(truth)
        g = self.rng.gauss
        return [x + s * g(0.0, 1.0) for x, s in zip(truth, self.sigmas)]
