"""Outputs that are angles: each RF learns on its own branch.

An output such as the egocentric horizontal angle phi lives on a circle; the task space reports
it in [-pi, pi), so it jumps by a full turn across the branch cut. A zeroth-order LWPR model
regresses the output itself, and an RF whose samples lie on both sides of the cut would fit
that jump (a slope of 2 pi over a few centimetres, and a distance metric driven by it). So a
target is moved by whole periods to within half a period of the RF's intercept before the RF
learns it, and a prediction blends the RFs' predictions on one branch, the first trustworthy
RF's. The derivative is the same on every branch, so the Jacobian needs nothing else.

The reference is the RF's intercept (its weighted output mean), not its prediction at the
sample: in the tail of an RF over a steep angle a target can land on the other branch. That is
rare and carries little weight (a review counted 25 of 9,245 RF-sample pairs on the egocentric
arm, all with small activations).

With period 0 (the output is not periodic) every function returns its input unchanged, bit
for bit.
"""

from __future__ import annotations

import math

from kinlearn_lwpr.compiled import helper


@helper
def on_branch(y: float, ref: float, period: float) -> float:
    """``y`` moved by whole periods to within half a period of ``ref`` (period 0: ``y``)."""
    if period <= 0.0:
        return y
    turns = math.floor((ref - y) / period + 0.5)
    if turns == 0.0:
        return y
    return y + turns * period


@helper
def canonical(y: float, period: float) -> float:
    """``y`` in [-period / 2, period / 2) (period 0: ``y``)."""
    if period <= 0.0:
        return y
    half = 0.5 * period
    if -half <= y < half:
        return y
    r = (y + half) % period - half
    if r >= half:   # rounding: y just below -half can land on +half
        r -= period
    return r
