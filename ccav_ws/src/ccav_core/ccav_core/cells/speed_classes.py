"""Which speed class a report is counted at and which class a segment is judged at.

P(rate > gamma) falls with speed (the CSI ages faster: ``RadioModel.csi_correlation``), so both
rules round towards the pessimistic side and the cells never claim coverage the speed the ESM
gives lacks:

- a segment is judged at the slowest class at or above its ESM speed (``judged_class``); a
  segment faster than every class has no class to be judged at (index ``len(classes)``) and is
  not covered;
- a report is counted at the fastest class at or below its speed (``report_class``), so the
  reports of a class were driven no slower than any ESM speed judged at it; a report slower than
  every class is counted at the slowest (the one place a class holds reports driven slower);
- a segment's estimate is the lower of the estimates at its judged class and at the class its
  ESM speed's reports are counted at (the class below, or the same one at a class speed). P at
  the ESM speed is at most P at the class below, so an estimate below the requirement there
  means the bin is not covered at the ESM speed either; and the reports driven at the ESM speed,
  which only the class below holds, thus take a bin out of its cell when its coverage is lost
  (the class above holds only reports driven at or above its speed, the survey's).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def judged_class(speeds_mps: ArrayLike, classes_mps: ArrayLike) -> NDArray[np.int64]:
    """Index of the slowest class at or above each speed; ``len(classes_mps)`` above them all
    (``classes_mps`` strictly increasing)."""
    classes = np.asarray(classes_mps, dtype=np.float64)
    return np.searchsorted(classes, np.asarray(speeds_mps, dtype=np.float64), side="left")


def report_class(speeds_mps: ArrayLike, classes_mps: ArrayLike) -> NDArray[np.int64]:
    """Index of the fastest class at or below each speed; 0 below them all (``classes_mps``
    strictly increasing)."""
    classes = np.asarray(classes_mps, dtype=np.float64)
    below = np.searchsorted(classes, np.asarray(speeds_mps, dtype=np.float64), side="right")
    return np.maximum(below - 1, 0)
