"""Fusion rules the python plugin's tests run."""

import numpy as np

LAST_STATE = {}


def or_rule(grids, cycle):
    """OR: occupied where any logical sensor marks the cell occupied (as `vote`, min_votes 1)."""
    return np.logical_or.reduce([g > 0 for g in grids])


def counting(grids, cycle):
    """Records what it is given (in its state and in LAST_STATE) and reports weights 0, 1, ..."""
    state = cycle.state
    state.setdefault("cycles", []).append(cycle.index)
    state.setdefault("first_rates", cycle.rates)
    state.update(rates=cycle.rates, args=cycle.args, sensors=cycle.sensors,
                 shape=grids[0].shape, dtype=str(grids[0].dtype),
                 writeable=grids[0].flags.writeable)
    LAST_STATE.clear()
    LAST_STATE.update(state)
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
