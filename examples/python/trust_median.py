"""A trust-weighted median fusion rule, written in Python and run by GridFuse's `python` plugin.

Each logical sensor votes on the cells it observed (occupied or free); a cell is occupied when the
sensors voting "occupied" hold more than half of the trust of all sensors that observed it. A
sensor's trust starts at ``args.initial_trust`` and follows how well its grids agreed with the
rule's own fused grid in the previous cycle: the united measure UM = (TT + FF - TF - FT) / 2 of its
Type I rates, mapped from [-1, 1] to [0, 1] and smoothed exponentially.
"""

import numpy as np


def fuse(grids, cycle):
    names = cycle.sensors
    trust = cycle.state.setdefault(
        "trust", np.array([float(cycle.args["initial_trust"][n]) for n in names]))
    alpha = float(cycle.args.get("smoothing", 0.5))
    for k, rates in enumerate(cycle.rates):  # None in the first cycle
        if rates is not None:
            trust[k] = (1 - alpha) * trust[k] + alpha * (rates["UM"] + 1) / 2

    stack = np.stack(grids)                   # (sensors, rows, cols) evidence grids
    w = trust[:, None, None]
    occupied = (w * (stack > 0)).sum(axis=0)  # trust voting "occupied"
    observed = (w * (stack != 0)).sum(axis=0)  # trust of every sensor that saw the cell
    fused = (occupied > 0) & (occupied > 0.5 * observed)
    return {"fused": fused, "weights": trust.tolist()}
