"""Population bookkeeping: the receptive fields as preallocated structure-of-arrays.

Slots ``0 .. size-1`` hold the live RFs (macro-classifiers); removing one moves the
last slot into the hole, so every kernel loops over a dense prefix. The capacity is
``n_max + 2``: at most two offspring exist beside a full population before deletion.

Per RF (slot j), with n inputs, d regressors and k outputs:

=========  ============  ==================================================================
array      shape         meaning
=========  ============  ==================================================================
center     (C, n)        center c in normalized input coordinates
radii      (C, n)        semi-axes sigma (normalized units)
angles     (C, n(n-1)/2) Givens rotation angles [rad], pairs (i, j), i < j, lexicographic
rot        (C, n, n)     rotation V (columns: principal axes), a function of the angles
tri        (C, n(n+1)/2) upper-triangular R with R^T R = V S^-2 V^T, packed row-major,
                         so that d^2(x) = |R (x - c)|^2
trit       (n(n+1)/2, C) the same, transposed (one contiguous row per entry): vectorized pass
centert    (n, C)        the centers, transposed
logvol     (C,)          sum of the log radii (log volume up to a constant)
ct32       (n, C)        centert in float32 (bounding-box prefilter)
iht32      (n, C)        inverse bounding-box half-widths, float32, narrowed against rounding
pq         (G*T, C)      float32 coefficients of the RF's projections onto G windows of
                         g = min(4, n) consecutive coordinates (see fields.windows): the
                         upper triangle (T = g(g+1)/2 entries, off-diagonals doubled) of
                         the inverse marginal covariance; inside => z^T S_w^-1 z <= 1
rho        (C,)          box ratio max_c |x_c - c_c| / halfw_c of a query point: a lower
                         bound of the ellipsoidal distance d (float32 scratch; rtmp too)
beta       (C, d, k)     RLS coefficients of the local model y ~= beta^T u
gain       (C, d, d)     RLS gain matrix P
err        (C,)          prediction error estimate epsilon [output units]
fit        (C,)          fitness F (of the macro-classifier)
msize      (C,)          match-set size estimate psi [micro-classifiers]
num        (C,)          numerosity
exp        (C,)          experience [samples]
ts         (C,)          iteration of the last GA in a match set holding the RF
hist       (C, K, W)     ring buffer of the last K samples for guided mutation, each row
                         [x (n) | u (d) | y (k)], W = n + d + k
hcount     (C,)          samples in the ring buffer (<= K)
hhead      (C,)          next write position of the ring buffer
reusex     (n,)          the input of the match set that pop.midx holds (see reuse)
reuse      (2,)          [0]: size of the match set of reusex in pop.midx[:reuse[0]], -1 if
                         midx holds none valid for the current population (any new,
                         removed or reshaped slot sets -1); [1]: the WIDE hint a fresh
                         match at reusex would write, -1 if it would leave WIDE unchanged
inm        (C8,)         scratch: 1 marks the RFs of the current match set while the GA
                         changes the population (moves with the slot, like flags)
=========  ============  ==================================================================

``meta`` holds SIZE (live slots), T (learning iterations), NUMSUM (sum of numerosities)
and WIDE (a matching-path hint; it never changes a result).
``midx``/``mark``/``vote``/``dist``/``acc``/``delta``/``flags`` are scratch buffers
(``flags`` is padded to a multiple of 8 bytes so that it can be scanned word-wise).

All arrays are views into four flat buffers (float64, int64, float32, uint8). Compiled
entry points take the buffers and a layout vector and rebuild the same views with
:func:`unpack`: passing four arrays costs about a microsecond per call, a
namedtuple of thirty arrays about ten.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from kinlearn.learning import FloatArray
from numba import njit

SIZE = 0
T = 1
NUMSUM = 2
WIDE = 3  # 1 if the last match found most RFs inside their boxes (skip the prefilter)
N_META = 4

# (name, buffer, shape) in buffer order; shapes use C, n, d, k, K, na = n(n-1)/2,
# nt = n(n+1)/2. unpack() below must list the same fields in the same order.
FIELDS = (
    ("center", "f8", "C n"), ("radii", "f8", "C n"), ("angles", "f8", "C na"),
    ("rot", "f8", "C n n"), ("tri", "f8", "C nt"), ("trit", "f8", "nt C"),
    ("centert", "f8", "n C"), ("logvol", "f8", "C"),
    ("beta", "f8", "C d k"),
    ("gain", "f8", "C d d"), ("err", "f8", "C"), ("fit", "f8", "C"), ("msize", "f8", "C"),
    ("hist", "f8", "C K W"), ("vote", "f8", "C"),
    ("dist", "f8", "C"), ("acc", "f8", "C"), ("delta", "f8", "n C"),
    ("num", "i8", "C"), ("exp", "i8", "C"), ("ts", "i8", "C"), ("hcount", "i8", "C"),
    ("hhead", "i8", "C"), ("meta", "i8", "M"), ("midx", "i8", "C"), ("mark", "i8", "C"),
    ("ct32", "f4", "n C"), ("iht32", "f4", "n C"), ("pq", "f4", "GT C"), ("rho", "f4", "C"),
    ("rtmp", "f4", "C"), ("flags", "u1", "C8"), ("reusex", "f8", "n"), ("reuse", "i8", "R"),
    ("inm", "u1", "C8"),
)
BUFFERS = {"f8": np.float64, "i8": np.int64, "f4": np.float32, "u1": np.uint8}

Population = namedtuple("Population", [f[0] for f in FIELDS])

#: Arrays that hold learned state (saved); the DERIVED_FIELDS are recomputed from them.
STATE_FIELDS = ("center", "radii", "angles", "beta", "gain", "err", "fit", "msize", "num",
                "exp", "ts", "hist", "hcount", "hhead")
DERIVED_FIELDS = ("rot", "tri", "trit", "centert", "logvol", "ct32", "iht32", "pq")
N_DIMS = 5  # layout[0:5] = C, n, d, k, K; then one offset per field


@njit(cache=True)
def _tri(g: int) -> int:
    return g * (g + 1) // 2


@njit(cache=True)
def window_count(n: int) -> int:
    """Number of prefilter windows of min(4, n) consecutive coordinates covering n inputs."""
    if n <= 4:
        return 1
    return (n - 4 + 2) // 3 + 1


@njit(cache=True)
def window_start(w: int, n: int) -> int:
    """First coordinate of window w: 0, 3, 6, ..., the last one ending at n - 1."""
    g = min(4, n)
    return min(3 * w, n - g)


def _shape(spec: str, dims: dict[str, int]) -> tuple[int, ...]:
    return tuple(dims[s] for s in spec.split())


def allocate(capacity: int, n: int, d: int, k: int, history: int
             ) -> tuple[Population, tuple[np.ndarray, ...], np.ndarray]:
    """An empty population with room for ``capacity`` RFs.

    Args:
        capacity: number of slots C.
        n: input dimension (matching space).
        d: regressor dimension of the local models.
        k: output dimension.
        history: K, samples stored per RF for guided mutation (0: none).

    Returns:
        (views, buffers, layout): the named views, the four flat buffers
        (f8, i8, f4, u1) and the int64 layout vector that :func:`unpack` reads.
    """
    dims = {"C": capacity, "n": n, "d": d, "k": k, "K": history, "na": n * (n - 1) // 2,
            "nt": n * (n + 1) // 2, "M": N_META, "W": n + d + k,
            "C8": 8 * ((capacity + 7) // 8), "GT": window_count(n) * _tri(min(4, n)),
            "R": 2}
    sizes = dict.fromkeys(BUFFERS, 0)
    offsets = []
    for _, buf, spec in FIELDS:
        offsets.append(sizes[buf])
        sizes[buf] += int(np.prod(_shape(spec, dims), dtype=np.int64))
    bufs = {b: np.zeros(max(sizes[b], 1), dtype=t) for b, t in BUFFERS.items()}
    views = []
    for (_, buf, spec), off in zip(FIELDS, offsets):
        shp = _shape(spec, dims)
        size = int(np.prod(shp, dtype=np.int64))
        views.append(bufs[buf][off:off + size].reshape(shp))
    pop = Population(*views)
    pop.radii[:] = 1.0
    pop.reuse[:] = -1
    layout = np.array([capacity, n, d, k, history, *offsets], dtype=np.int64)
    return pop, (bufs["f8"], bufs["i8"], bufs["f4"], bufs["u1"]), layout


@njit(cache=True)
def unpack(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
           lay: np.ndarray) -> Population:
    """The views of :func:`allocate`, rebuilt inside compiled code (no copies)."""
    C, n, d, k, K = lay[0], lay[1], lay[2], lay[3], lay[4]
    na = n * (n - 1) // 2
    nt = n * (n + 1) // 2
    W = n + d + k
    C8 = 8 * ((C + 7) // 8)
    GT = window_count(n) * _tri(min(4, n))
    o = lay[N_DIMS:]
    return Population(
        f8[o[0]:o[0] + C * n].reshape((C, n)),
        f8[o[1]:o[1] + C * n].reshape((C, n)),
        f8[o[2]:o[2] + C * na].reshape((C, na)),
        f8[o[3]:o[3] + C * n * n].reshape((C, n, n)),
        f8[o[4]:o[4] + C * nt].reshape((C, nt)),
        f8[o[5]:o[5] + nt * C].reshape((nt, C)),
        f8[o[6]:o[6] + n * C].reshape((n, C)),
        f8[o[7]:o[7] + C],
        f8[o[8]:o[8] + C * d * k].reshape((C, d, k)),
        f8[o[9]:o[9] + C * d * d].reshape((C, d, d)),
        f8[o[10]:o[10] + C],
        f8[o[11]:o[11] + C],
        f8[o[12]:o[12] + C],
        f8[o[13]:o[13] + C * K * W].reshape((C, K, W)),
        f8[o[14]:o[14] + C],
        f8[o[15]:o[15] + C],
        f8[o[16]:o[16] + C],
        f8[o[17]:o[17] + n * C].reshape((n, C)),
        i8[o[18]:o[18] + C],
        i8[o[19]:o[19] + C],
        i8[o[20]:o[20] + C],
        i8[o[21]:o[21] + C],
        i8[o[22]:o[22] + C],
        i8[o[23]:o[23] + N_META],
        i8[o[24]:o[24] + C],
        i8[o[25]:o[25] + C],
        f4[o[26]:o[26] + n * C].reshape((n, C)),
        f4[o[27]:o[27] + n * C].reshape((n, C)),
        f4[o[28]:o[28] + GT * C].reshape((GT, C)),
        f4[o[29]:o[29] + C],
        f4[o[30]:o[30] + C],
        u1[o[31]:o[31] + C8],
        f8[o[32]:o[32] + n],
        i8[o[33]:o[33] + 2],
        u1[o[34]:o[34] + C8],
    )


# Numba's slice assignment (a[j] = b[k]) goes through a generic broadcasting path that
# costs about a microsecond; these explicit loops copy a slot's block in nanoseconds.
@njit(cache=True)
def copy_row(a: np.ndarray, src: int, dst: int) -> None:
    """a[dst, :] = a[src, :] for a 2-D array."""
    for i in range(a.shape[1]):
        a[dst, i] = a[src, i]


@njit(cache=True)
def copy_block(a: np.ndarray, src: int, dst: int, rows: int) -> None:
    """a[dst, :rows, :] = a[src, :rows, :] for a 3-D array."""
    for r in range(rows):
        for i in range(a.shape[2]):
            a[dst, r, i] = a[src, r, i]


@njit(cache=True)
def copy_col(a: np.ndarray, src: int, dst: int) -> None:
    """a[:, dst] = a[:, src] for a 2-D array."""
    for i in range(a.shape[0]):
        a[i, dst] = a[i, src]


@njit(cache=True)
def set_row(a: np.ndarray, j: int, v: np.ndarray) -> None:
    """a[j, :] = v for a 2-D array."""
    for i in range(a.shape[1]):
        a[j, i] = v[i]


@njit(cache=True)
def copy_slot(pop: Population, src: int, dst: int) -> None:
    """Copy every per-RF array of slot ``src`` into slot ``dst``."""
    copy_row(pop.center, src, dst)
    copy_row(pop.radii, src, dst)
    copy_row(pop.angles, src, dst)
    copy_block(pop.rot, src, dst, pop.rot.shape[1])
    copy_row(pop.tri, src, dst)
    copy_col(pop.trit, src, dst)
    copy_col(pop.centert, src, dst)
    pop.logvol[dst] = pop.logvol[src]
    copy_col(pop.ct32, src, dst)
    copy_col(pop.iht32, src, dst)
    copy_col(pop.pq, src, dst)
    copy_block(pop.beta, src, dst, pop.beta.shape[1])
    copy_block(pop.gain, src, dst, pop.gain.shape[1])
    pop.err[dst] = pop.err[src]
    pop.fit[dst] = pop.fit[src]
    pop.msize[dst] = pop.msize[src]
    pop.num[dst] = pop.num[src]
    pop.exp[dst] = pop.exp[src]
    pop.ts[dst] = pop.ts[src]
    c = pop.hcount[src]
    copy_block(pop.hist, src, dst, c)
    pop.hcount[dst] = c
    pop.hhead[dst] = pop.hhead[src]
    pop.flags[dst] = pop.flags[src]  # scratch marks that follow the RF (see system.py)
    pop.inm[dst] = pop.inm[src]


@njit(cache=True)
def clone_slot(pop: Population, src: int, dst: int) -> None:
    """Copy what an offspring inherits: genotype, rotation, local model, bookkeeping, samples.

    The other derived arrays (tri, trit, centert, logvol, ct32, iht32) are left stale:
    an offspring is refreshed after any change and discarded if unchanged.
    """
    copy_row(pop.center, src, dst)
    copy_row(pop.radii, src, dst)
    copy_row(pop.angles, src, dst)
    copy_block(pop.rot, src, dst, pop.rot.shape[1])
    copy_block(pop.beta, src, dst, pop.beta.shape[1])
    copy_block(pop.gain, src, dst, pop.gain.shape[1])
    pop.err[dst] = pop.err[src]
    pop.fit[dst] = pop.fit[src]
    pop.msize[dst] = pop.msize[src]
    pop.num[dst] = pop.num[src]
    pop.exp[dst] = pop.exp[src]
    pop.ts[dst] = pop.ts[src]
    c = pop.hcount[src]
    copy_block(pop.hist, src, dst, c)
    pop.hcount[dst] = c
    pop.hhead[dst] = pop.hhead[src]


@njit(cache=True)
def new_slot(pop: Population) -> int:
    """Index of a fresh slot at the end of the live prefix (contents undefined)."""
    j = pop.meta[SIZE]
    if j >= pop.center.shape[0]:
        raise RuntimeError("XCSF population capacity exceeded")
    pop.reuse[0] = -1  # a recorded match set no longer describes the population
    pop.meta[SIZE] = j + 1
    return j


@njit(cache=True)
def remove_slot(pop: Population, j: int) -> None:
    """Remove slot ``j``: the last live slot moves into it. NUMSUM is left to the caller."""
    last = pop.meta[SIZE] - 1
    pop.reuse[0] = -1  # a recorded match set no longer describes the population
    if j != last:
        copy_slot(pop, last, j)
    pop.meta[SIZE] = last


def to_state(pop: Population) -> dict[str, FloatArray]:
    """The learned state of the live slots as a flat dict of arrays (copies)."""
    size = int(pop.meta[SIZE])
    out: dict[str, FloatArray] = {name: getattr(pop, name)[:size].copy()
                                  for name in STATE_FIELDS}
    out["meta"] = pop.meta.copy()
    return out


def load_state(pop: Population, state: dict[str, FloatArray]) -> int:
    """Copy a state from :func:`to_state` into ``pop``; returns the number of live slots.

    Everything is checked before anything is copied: a refused state leaves ``pop`` as it was.

    Raises:
        ValueError: an entry is missing, does not fit this population's shapes, or holds values
            no population can have (non-finite numbers, radii <= 0, numerosity < 1, negative
            experience, errors or fitness, history counters outside the ring buffer).
    """
    if "meta" not in state:
        raise ValueError("state lacks the entry 'meta'")
    meta = np.asarray(state["meta"], dtype=np.int64)
    if meta.shape == (WIDE,):
        # states saved before the WIDE matching hint existed: the hint starts at 0
        meta = np.append(meta, 0)
    if meta.shape != pop.meta.shape:
        raise ValueError(f"state entry 'meta' has shape {meta.shape}, expected {pop.meta.shape}")
    size = int(meta[SIZE])
    if not 0 <= size <= pop.center.shape[0]:
        raise ValueError(f"state holds {size} RFs; this population has room for "
                         f"{pop.center.shape[0]}")
    arrays = {}
    for name in STATE_FIELDS:
        if name not in state:
            raise ValueError(f"state lacks the entry {name!r}")
        target = getattr(pop, name)
        arr = np.asarray(state[name], dtype=target.dtype)
        if arr.shape != (size,) + target.shape[1:]:
            raise ValueError(f"state entry {name!r} has shape {arr.shape}, expected "
                             f"{(size,) + target.shape[1:]}")
        if arr.dtype.kind == "f" and not np.isfinite(arr).all():
            raise ValueError(f"state entry {name!r} holds non-finite values")
        arrays[name] = arr
    history = pop.hist.shape[1]
    for name, ok, what in (
            ("radii", lambda a: a >= 1e-100, ">= 1e-100 (its square and inverse finite)"),
            ("num", lambda a: a >= 1, ">= 1"),
            ("exp", lambda a: a >= 0, ">= 0"), ("err", lambda a: a >= 0, ">= 0"),
            ("fit", lambda a: a >= 0, ">= 0"), ("msize", lambda a: a >= 0, ">= 0"),
            ("hcount", lambda a: (a >= 0) & (a <= history), f"in [0, {history}]"),
            ("hhead", lambda a: (a >= 0) & (a < max(history, 1)), f"in [0, {max(history, 1)})")):
        bad = ~ok(arrays[name])
        if bad.any():
            i = int(np.argmax(bad.reshape(bad.shape[0], -1).any(axis=1)))
            raise ValueError(f"state entry {name!r} of RF {i} is {arrays[name][i]}, expected "
                             f"{what}")
    for name, arr in arrays.items():
        getattr(pop, name)[:size] = arr
    pop.meta[:] = meta
    return size
