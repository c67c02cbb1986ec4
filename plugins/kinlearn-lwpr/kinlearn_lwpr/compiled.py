"""The two ways the plugin compiles its kernels with Numba.

* :data:`entry` -- functions called from Python (and the rare structural
  changes). They run without Numba's reference counting (``_nrt=False``), so
  they never allocate: scratch space comes from a
  :class:`kinlearn_lwpr.workspace.Workspace`.
* :data:`helper` -- the per-RF pieces, inlined into the entries.
* :data:`outlined` -- a piece called once per output and query whose body, inlined
  into every pass that may call it, slowed the hot loops (the relative cutoff's set,
  :func:`kinlearn_lwpr.kernel.relative_set`: inlined, ``kinlearn bench learner lwpr``
  lost 10-15 % even with the rule off).

Why: Numba increments and decrements the reference count of the array
arguments of every (inlined) function body with atomic instructions, and
passes arrays to non-inlined functions field by field; per RF and per helper
either cost about a third of the run time.

Both use NumPy's floating-point error model (a division by zero gives inf or
NaN, as in the C library, instead of raising).
"""

from __future__ import annotations

import numba

entry = numba.njit(cache=True, error_model="numpy", _nrt=False,  # type: ignore[call-overload]
                   fastmath={"contract"})
helper = numba.njit(cache=True, error_model="numpy", inline="always", fastmath={"contract"})
outlined = numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
