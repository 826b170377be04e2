#!/usr/bin/env python3
"""The η_r error of a run against its reference over a window, as stiffness_compare.sh reads it
(its search and its report, one definition): the relative error of the window mean of η_r, and
the largest relative deviation of a row, over the rows after the first (the shared start).

Usage: window_error.py RUN.h5 REFERENCE.h5  prints the window-mean error ("nan" when the two
series differ in length or have fewer than two rows).
"""
import math
import sys

import h5py
import numpy as np


def window_errors(eta, ref):
    """(window-mean error, largest row error) of the series eta against ref; NaN, NaN unless
    both have the same number of rows, at least two."""
    eta, ref = np.asarray(eta, dtype=float), np.asarray(ref, dtype=float)
    if len(eta) != len(ref) or len(eta) < 2:
        return math.nan, math.nan
    a, b = eta[1:], ref[1:]
    return abs(a.mean() - b.mean()) / abs(b.mean()), float(np.max(np.abs(a - b) / np.abs(b)))


def viscosity(path):
    with h5py.File(path, "r") as f:
        return np.array(f["timeseries/viscosity"])


if __name__ == "__main__":
    print(window_errors(viscosity(sys.argv[1]), viscosity(sys.argv[2]))[0])
