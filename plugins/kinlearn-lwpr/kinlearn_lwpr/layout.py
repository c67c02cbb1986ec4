"""Field indices of the receptive-field storage and of the compiled configuration vector.

The receptive fields (RFs) of all output dimensions live in five preallocated
float64 arrays (see :mod:`kinlearn_lwpr.storage`), indexed ``[output d, rf k, ...]``.
The layout keeps what one step touches close together: the activation scan
over all RFs reads only the small ``kern`` block; an update of an active RF
reads the leading (diagonal) part of its ``metric`` block and the rows of
the projections in use. These module constants name the fields; the compiled
kernels read them as compile-time constants. Notation follows Vijayakumar,
D'Souza & Schaal (2005) and the LWPR library.

Arrays (n inputs, T = n (n + 1) / 2):

* ``kern`` (n_out, N_KERN, n, cap): the centers c_i and D_ii, contiguous over the RFs
  (the activation scan runs vectorized over them).
* ``metric`` (n_out, cap, N_METRIC, T): the upper triangles of M, D, alpha, b, h,
  packed with the diagonal first (see :func:`kinlearn_lwpr.kernel.tri`).
* ``proj`` (n_out, cap, n, N_PSCAL + 4 n): row j is PLS projection j: its
  scalars, then the vectors u_j, p_j, SXresYres_j, SSXres_j (block b at U0 + b n).
* ``rfvec`` (n_out, cap, N_RFVEC, n): per-input vectors.
* ``scal`` (n_out, cap, N_SCAL): per-RF scalars.
"""

from __future__ import annotations

# kern: (n_out, N_KERN, n, cap)
K_CENTER = 0    # center c_i (normalized kernel-input units)
K_DDIAG = 1     # D_ii (copy of the diagonal of D for the activation scan)
N_KERN = 2

# metric: (n_out, cap, N_METRIC, T) packed upper triangles, diagonal first
M_CHOL = 0    # M, upper triangular, D = M^T M
D_METRIC = 1  # D, the distance metric (symmetric; upper triangle stored)
ALPHA = 2     # learning rates of the elements of M
B_LOG = 3     # b = log(alpha), meta learning memory
H_META = 4    # h, meta learning trace of the gradient
N_METRIC = 5

# proj: (n_out, cap, n, N_PSCAL + 4 n) -- row j: projection j
BETA = 0        # regression coefficient beta_j
SSS2 = 1        # sum of w s_j^2
SSYRES = 2      # sum of w ytarget_j s_j
H_TRACE = 3     # H_j, memory trace of the leave-one-out gradient
R_TRACE = 4     # r_j, memory trace of the leave-one-out gradient
SUM_W = 5       # discounted sum of weights
SUM_E_CV2 = 6   # discounted sum of w e_cv,j^2
N_DATA = 7      # discounted number of samples
LAMBDA = 8      # forgetting factor lambda_j
S_PROJ = 9      # last projected input s_j
N_PSCAL = 10
U0 = N_PSCAL    # the vectors follow the scalars: block b at U0 + b * n .. U0 + (b + 1) * n
U_BLK = 0       # u_j, unit regression direction
P_BLK = 1       # p_j, input reduction direction
SXY_BLK = 2     # SXresYres_j, sum of w ytarget_j xres_j (the unnormalized u_j)
SSX_BLK = 3     # SSXres_j, sum of w s_j xres_j
N_PBLK = 4


def proj_width(n: int) -> int:
    """Length of a projection row for n inputs."""
    return N_PSCAL + N_PBLK * n

# rfvec: (n_out, cap, N_RFVEC, n)
MEAN_X = 0      # weighted input mean
VAR_X = 1       # weighted input variance
SLOPE = 2       # cached gradient of the local model
N_RFVEC = 3

# scal: (n_out, cap, N_SCAL)
BETA0 = 0       # intercept (weighted output mean)
SUM_E2 = 1      # discounted sum of w e^2 (error after the update)
SSP = 2         # sufficient statistic of the confidence bounds
W_LAST = 3      # last activation
TRUST = 4       # 1 once the RF has seen more than 2 n samples
N_REG = 5       # number of PLS projections in use
SLOPE_OK = 6    # 1 while SLOPE matches the current model
N_SCAL = 7

# init: (N_INIT, T) -- packed metric of a new RF, and the bounds of every RF's metric
INIT_D = 0
INIT_M = 1
INIT_ALPHA = 2
INIT_MIN_D = 3  # lower bounds of D_ii, one per input in the first n entries (0: none)
N_INIT = 4

# workspace (see kinlearn_lwpr.workspace): vectors (N_WV, n), one row each
WV_DX = 0         # z - c
WV_XMZ = 1        # mean-zero regression input
WV_S = 2          # projections
WV_E_CV = 3       # leave-one-out residuals per projection
WV_YTARGET = 4    # regression targets per projection
WV_TMP = 5        # deflated input
WV_PS = 6         # s_j / SSs2_j
WV_DERIV_OK = 7   # projections with enough data for the metric gradient
WV_DDX = 8        # D (z - c)
WV_SUM_DW = 9     # sum of dw/dz
WV_ACC = 10       # gradient accumulator
N_WV = 11
# packed-triangle scratch (N_WT, T)
WT_DWDM = 0
WT_DJ2DM = 1
WT_DDWDMDM = 2
WT_DDJ2DMDM = 3
N_WT = 4

# cfg: (N_CFG + n_out,) float64 -- the parameters as the compiled code reads them, then
# the period of each output (C_PERIOD + d; 0: not periodic).
C_W_GEN = 0
C_W_PRUNE = 1
C_PENALTY = 2
C_UPDATE_D = 3
C_META = 4
C_META_RATE = 5
C_DIAG_ONLY = 6
C_ADD_THRESHOLD = 7
C_INIT_LAMBDA = 8
C_FINAL_LAMBDA = 9
C_TAU_LAMBDA = 10
C_INIT_S2 = 11
C_KERNEL = 12       # 0 Gaussian, 1 bisquare
C_CENTERED = 13     # 1: local models with intercept on mean-zero inputs (zeroth order)
C_W_UPDATE = 14     # RFs activated above this are updated (library: 0.001)
C_CUTOFF = 15       # prediction cutoff
C_INIT_NREG = 16    # projections of a new RF (from init_D)
C_RELATIVE = 17     # 1: the cutoff is relative to the query's largest trustworthy activation
N_CFG = 18
C_PERIOD = N_CFG  # the period of output d at C_PERIOD + d (normalized units; 0: none)

GAUSSIAN = 0
BISQUARE = 1

#: activation above which an RF is updated (fixed in the LWPR library).
W_UPDATE = 0.001
