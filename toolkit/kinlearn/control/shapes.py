"""The shapes a controller's step takes: J (m, n), dx* (m,), q (n,); checked before any kernel."""

from __future__ import annotations

import numpy as np

from kinlearn.learning.types import FloatArray


def check_step(J: np.ndarray, dx_des: np.ndarray, q: FloatArray, n: int | None = None) -> None:
    """Raise ValueError unless J is (m, n), dx_des (m,) and q (n,) (n: the robot's, if known).

    ``J`` and ``dx_des`` are arrays (the controllers convert them first). The compiled kernels
    read them by index, so a wrong shape would read past them or leave entries of dq
    undefined. The test itself costs a few attribute reads; the message is built only on
    failure.
    """
    shape = J.shape
    if (len(shape) == 2 and dx_des.shape == shape[:1] and (n is None or shape[1] == n)
            and getattr(q, "shape", None) == shape[1:]):
        return
    _explain(J, dx_des, q, n)


def _explain(J: np.ndarray, dx_des: np.ndarray, q: FloatArray, n: int | None) -> None:
    if np.ndim(J) != 2:
        raise ValueError(f"controller step: J must be a 2-D (task, joints) array, got shape "
                         f"{np.shape(J)}")
    m, cols = np.shape(J)
    if n is not None and cols != n:
        raise ValueError(f"controller step: J has {cols} columns, this controller drives {n} "
                         "joints")
    if np.shape(dx_des) != (m,):
        raise ValueError(f"controller step: dx_des has shape {np.shape(dx_des)}, J {np.shape(J)} "
                         f"needs ({m},)")
    if np.shape(q) != (cols,):
        raise ValueError(f"controller step: q has shape {np.shape(q)}, J {np.shape(J)} needs "
                         f"({cols},)")
