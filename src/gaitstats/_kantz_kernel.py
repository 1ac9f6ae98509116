"""Compiled inner loop of :func:`gaitstats.nonlinear.kantz_stretching` (numba).

The neighbour search is TISEAN's box-assisted one (Hegger, Kantz & Schreiber 1999): the
reference points are sorted into square boxes of side ≥ the largest radius on their first
one or two delay coordinates, so every neighbour of a point lies in its own box or one of
the eight around it.  Two things make it faster than ``lyap_k`` itself:

* each unordered pair is evaluated once and added to both of its points (``lyap_k`` visits
  it from either side);
* the delay windows are stored in box order, so the points of neighbouring boxes, and
  their sums, are next to each other in memory (the search reads cache, not RAM).

The arithmetic per pair is ``lyap_k``'s: squared differences summed over the coordinates
in order, the pair belongs to the smallest radius it falls inside (radii nest, summed
later), a zero future distance is not counted.  Imported only when the kernel runs, so
that importing :mod:`gaitstats.nonlinear` stays cheap.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["box_order", "pair_sums", "reduce_sums"]

#: Most boxes per axis: beyond this the boxes are larger than the radius (still correct).
MAX_BOXES_PER_AXIS = 1024


def box_order(points: np.ndarray, radius: float):
    """Sort points (rows, one or two coordinates in [0, 1]) into boxes of side ≥ ``radius``.

    Returns
    -------
    order : ndarray of int64, shape (n,)
        Point indices in box order (by box, then by index).
    box_start : ndarray of int64, shape (n_boxes + 1,)
        Position in ``order`` where each box starts (CSR layout).
    n_per_axis : int
        Boxes per axis.
    """
    n_per_axis = int(min(MAX_BOXES_PER_AXIS, max(1, np.floor(1.0 / radius))))
    side = 1.0 / n_per_axis  # ≥ radius
    cells = np.minimum((points / side).astype(np.int64), n_per_axis - 1)
    box = cells[:, 0] * n_per_axis + cells[:, 1] if points.shape[1] > 1 else cells[:, 0]
    order = np.argsort(box, kind="stable")
    n_boxes = n_per_axis * (n_per_axis if points.shape[1] > 1 else 1)
    box_start = np.zeros(n_boxes + 1, dtype=np.int64)
    np.cumsum(np.bincount(box, minlength=n_boxes), out=box_start[1:])
    return order, box_start, n_per_axis


@njit(cache=True, nogil=True)
def pair_sums(windows, index, box_start, n_per_axis, two_d, eps2, dim_low, n_dims, delay, width, window,
              factor, counts, zeros):  # pragma: no cover - compiled; tested through kantz_stretching
    """Add every neighbour pair's squared future distances to both points' sums, in place.

    ``windows[p]`` is the delay window of the point at box position ``p`` (original index
    ``index[p]``); ``factor[p, m, level, dn]``, ``counts[p, m, level]`` and
    ``zeros[p, m, level, dn]`` are indexed the same way.  ``m`` counts dimensions from
    ``dim_low``.
    """
    span = windows.shape[1]
    n_lev = eps2.shape[0]
    eps2_max = eps2[n_lev - 1]
    n_y = n_per_axis if two_d else 1
    squared = np.empty(span)
    future = np.empty(width)
    for box in range(box_start.shape[0] - 1):
        bx, by = box // n_y, box % n_y
        for p in range(box_start[box], box_start[box + 1]):
            for dx in range(-1, 2):
                cx = bx + dx
                if cx < 0 or cx >= n_per_axis:
                    continue
                for dy in range(-1, 2):
                    cy = by + dy
                    if cy < 0 or cy >= n_y or (not two_d and dy != 0):
                        continue
                    other = cx * n_y + cy
                    if other < box:
                        continue  # that pair was found from the other box
                    first = p + 1 if other == box else box_start[other]
                    for q in range(first, box_start[other + 1]):
                        gap = index[p] - index[q]
                        if gap <= window and -gap <= window:
                            continue
                        d2 = 0.0
                        for k in range(dim_low):
                            diff = windows[p, k * delay] - windows[q, k * delay]
                            d2 += diff * diff
                        if d2 > eps2_max:
                            continue
                        some_zero = False
                        for t in range(span):
                            diff = windows[p, t] - windows[q, t]
                            squared[t] = diff * diff
                            some_zero |= diff == 0.0
                        for dn in range(width):
                            total = 0.0
                            for k in range(dim_low):
                                total += squared[dn + k * delay]
                            future[dn] = total
                        for m in range(n_dims):
                            if m > 0:
                                shift = (dim_low + m - 1) * delay
                                for dn in range(width):
                                    future[dn] += squared[dn + shift]
                            level = 0
                            while level < n_lev and future[0] > eps2[level]:
                                level += 1
                            if level == n_lev:
                                break  # distances only grow with the dimension
                            counts[p, m, level] += 1
                            counts[q, m, level] += 1
                            for dn in range(width):
                                factor[p, m, level, dn] += future[dn]
                                factor[q, m, level, dn] += future[dn]
                            if some_zero:  # rare: a future distance can only be 0 if a term is
                                for dn in range(width):
                                    if future[dn] == 0.0:
                                        zeros[p, m, level, dn] += 1
                                        zeros[q, m, level, dn] += 1


@njit(cache=True, nogil=True)
def reduce_sums(factor, counts, zeros, log_sums, n_used):  # pragma: no cover - compiled
    """Per point: nest the radius levels, take log RMS distances; sum them over the points, in place.

    ``log_sums[m, level, dn]`` gets the sum of ``ln(mean squared distance) / 2`` over the
    points with at least one non-zero distance, ``n_used[m, level, dn]`` their number.
    """
    n, n_dims, n_lev, width = factor.shape
    total = np.empty(width)
    nonzero = np.empty(width, dtype=np.int64)
    for p in range(n):
        for m in range(n_dims):
            total[:] = 0.0
            nonzero[:] = 0
            for level in range(n_lev):
                for dn in range(width):
                    total[dn] += factor[p, m, level, dn]
                    nonzero[dn] += counts[p, m, level] - zeros[p, m, level, dn]
                    if nonzero[dn] > 0:
                        log_sums[m, level, dn] += np.log(total[dn] / nonzero[dn]) / 2.0
                        n_used[m, level, dn] += 1
