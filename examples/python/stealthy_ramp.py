"""A stealthy ramp injection, as a resbed attack kind `python` (class form).

While the attack is active (its activation keys: from, intervals, ...), every
data sample of its links gets a bias that grows slowly from the start of its
window and saturates below a detector's threshold:

    y -> y + b(t),   b(t) = min(rate (t - t_start), limit),

so a residual detector that compares |y - C xhat| with a threshold above
`limit` never fires while the estimate is dragged away by up to `limit`.
Acknowledgements pass unchanged.

params: rate [units/s] (> 0), limit (> 0; keep it below the threshold of the
detector you want to evade).
"""

import numpy as np


class StealthyRamp:
    def __init__(self, setup, params):
        self.rate = float(params["rate"])
        self.limit = float(params["limit"])
        if not (self.rate > 0 and self.limit > 0):
            raise ValueError(f"rate and limit must be > 0, got {self.rate}, {self.limit}")
        if not setup.windows:
            raise ValueError(f"attack {setup.name} has no activation window")
        self.start = setup.windows[0][0]  # from: T, or the first of its intervals

    def apply(self, sample):
        if sample.is_ack:
            return None  # unchanged
        bias = min(self.rate * (sample.t - self.start), self.limit)
        return sample.values + bias
