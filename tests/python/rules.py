"""Fusion rules the Python tests run through the `python` plugin."""

import numpy as np


def or_rule(grids, cycle):
    """OR: occupied where any logical sensor marks the cell occupied (as `vote`, min_votes 1)."""
    return np.logical_or.reduce([g > 0 for g in grids])


def counting(grids, cycle):
    """Records what it was given in cycle.state and returns OR with per-sensor weights."""
    cycle.state.setdefault("cycles", []).append(cycle.index)
    cycle.state["rates"] = cycle.rates
    cycle.state["args"] = cycle.args
    return {"fused": or_rule(grids, cycle), "weights": [float(i) for i in range(len(grids))]}


def wrong_shape(grids, cycle):
    return np.zeros((3, 4), dtype=np.int32)


def wrong_dtype(grids, cycle):
    return np.zeros(grids[0].shape, dtype=np.float64)


def raises(grids, cycle):
    return helper(cycle.index)


def helper(index):
    raise ValueError(f"rule failed at cycle {index}")


not_callable = 42
