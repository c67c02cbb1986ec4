"""Ball perception from the head cameras (pure NumPy; thesis 9.1).

Three paths give the ball centre in the head frame [m]:

* **stereo** (:func:`stereo_ball`): a green threshold in both colour images, the sub-pixel
  centroid of each blob, reprojection of the rectified pair (Z = fx B / d, thesis Fig. 9.3).
  The silhouette of a sphere is an ellipse whose centre is not the projection of the sphere's
  centre (off the optical axis it lies up to ~1 px further out at 0.3 m); with the known radius
  that perspective offset is predicted from the current estimate and removed (two fixed-point
  iterations), which keeps the depth error from a biased disparity small.
* **ideal** (:func:`ideal_ball`): the true centre projected into both cameras, each pixel
  coordinate quantized to the centre of the pixel it falls in, then the same reprojection; for
  long training runs without rendering.
* **point cloud** (:func:`pointcloud_ball`): the depth image as an Open3D point cloud, its green
  points, and a least-squares fit of a sphere of the known radius (outliers trimmed).

Pixel convention (as Drake renders): u = fx x/z + cx, v = fy y/z + cy in the camera frame
(+z forward, +x right, +y down); pixel (row i, column j) covers u in [j, j+1), v in [i, i+1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

NOT_SEEN = np.full(3, np.nan)


@dataclass(frozen=True)
class StereoRig:
    """A rectified pinhole pair: both cameras share intrinsics and orientation.

    Attributes:
        width: image width [px].
        height: image height [px].
        fx: focal length along u [px].
        fy: focal length along v [px].
        cx: principal point u [px].
        cy: principal point v [px].
        X_HL: pose of the left camera in the head frame, 4x4.
        X_HR: pose of the right camera in the head frame, 4x4.
        near: minimal depth [m].
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    X_HL: FloatArray
    X_HR: FloatArray
    near: float = 0.01

    def __post_init__(self) -> None:
        R_L, R_R = self.X_HL[:3, :3], self.X_HR[:3, :3]
        if np.abs(R_L - R_R).max() > 1e-9:
            raise ConfigError("stereo cameras must share their orientation (rectified pair)",
                              field="cameras.rpy", value=None, expected="parallel cameras")
        t = R_L.T @ (self.X_HR[:3, 3] - self.X_HL[:3, 3])
        if not (t[0] > 0 and abs(t[1]) < 1e-9 and abs(t[2]) < 1e-9):
            raise ConfigError(f"the right camera must sit on the left camera's +x axis, found "
                              f"offset {t} m in the left camera frame", field="cameras.right",
                              value=t.tolist(), expected="[baseline, 0, 0]")

    @classmethod
    def from_spec(cls, spec: object) -> StereoRig:
        """From a :class:`kinlearn.icub.description.CameraSpec`."""
        return cls(width=spec.width, height=spec.height, fx=spec.fx, fy=spec.fy,  # type: ignore[attr-defined]
                   cx=spec.cx, cy=spec.cy, X_HL=spec.X_PC("left"),  # type: ignore[attr-defined]
                   X_HR=spec.X_PC("right"), near=spec.near)  # type: ignore[attr-defined]

    @property
    def baseline(self) -> float:
        """Distance between the camera centres [m]."""
        return float(np.linalg.norm(self.X_HR[:3, 3] - self.X_HL[:3, 3]))

    def to_camera(self, p_H: FloatArray, side: str) -> FloatArray:
        """A head-frame point [m] in the ``left`` or ``right`` camera frame."""
        X = self.X_HL if side == "left" else self.X_HR
        return X[:3, :3].T @ (np.asarray(p_H, dtype=float) - X[:3, 3])

    def project(self, p_C: FloatArray) -> FloatArray:
        """Pixel (u, v) of a camera-frame point [m]."""
        return np.array([self.fx * p_C[0] / p_C[2] + self.cx, self.fy * p_C[1] / p_C[2] + self.cy])

    def project_head(self, p_H: FloatArray) -> FloatArray:
        """(u_L, v_L, u_R, v_R) [px] of a head-frame point."""
        return np.concatenate([self.project(self.to_camera(p_H, "left")),
                               self.project(self.to_camera(p_H, "right"))])

    def reproject(self, pixels: FloatArray) -> FloatArray:
        """Head-frame point [m] from (u_L, v_L, u_R, v_R) [px]; NaN for a disparity <= 0."""
        uL, vL, uR, vR = (float(v) for v in pixels)
        d = uL - uR
        if not d > 0:
            return NOT_SEEN.copy()
        Z = self.fx * self.baseline / d
        p_L = np.array([(uL - self.cx) * Z / self.fx, (0.5 * (vL + vR) - self.cy) * Z / self.fy, Z])
        return self.X_HL[:3, :3] @ p_L + self.X_HL[:3, 3]

    def silhouette(self, p_C: FloatArray, radius: float
                   ) -> tuple[FloatArray, FloatArray, float] | None:
        """Image of a sphere: centre (u, v) [px], half extents (du, dv) [px], area [px^2].

        None unless the whole sphere lies in front of the camera. The tangent cone of a
        sphere (centre c, radius r) meets the image plane z = 1 in the conic x^T M x = 0,
        M = c c^T - k I, k = |c|^2 - r^2, x = (x, y, 1). In closed form (Sherman-Morrison on
        its 2 x 2 block, the dual conic c c^T - r^2 I for the bounding box), with
        s = c_z^2 - r^2 > 0: centre (c_x, c_y) c_z / s, half extents
        r sqrt(c_i^2 + s) / s, area pi r^2 sqrt(k) / s^1.5 (normalized units; times fx, fy).
        """
        cx_, cy_, cz = (float(v) for v in p_C)
        r2 = radius * radius
        s = cz * cz - r2
        k = cx_ * cx_ + cy_ * cy_ + s
        if cz - radius <= self.near or s <= 0.0 or k <= 0.0:
            return None
        return (np.array([self.fx * cx_ * cz / s + self.cx, self.fy * cy_ * cz / s + self.cy]),
                np.array([self.fx * radius * math.sqrt(cx_ * cx_ + s) / s,
                          self.fy * radius * math.sqrt(cy_ * cy_ + s) / s]),
                math.pi * r2 * math.sqrt(k) / s ** 1.5 * self.fx * self.fy)

    def silhouettes(self, p_H: FloatArray, radius: float) -> list:
        """:meth:`silhouette` in the left and the right camera of a head-frame point."""
        return [self.silhouette(self.to_camera(p_H, s), radius) for s in ("left", "right")]

    def inside(self, sils: list, margin: float = 1.0) -> bool:
        """True if every silhouette exists and lies ``margin`` px inside the image."""
        for sil in sils:
            if sil is None:
                return False
            (u, v), (du, dv), _ = sil
            if not (margin <= u - du and u + du <= self.width - margin
                    and margin <= v - dv and v + dv <= self.height - margin):
                return False
        return True

    def in_view(self, p_H: FloatArray, radius: float, margin: float = 1.0) -> bool:
        """True if the sphere's image lies inside both images, ``margin`` px from the border."""
        return self.inside(self.silhouettes(p_H, radius), margin)


@dataclass(frozen=True)
class Percept:
    """What a perception path reports.

    Attributes:
        position: ball centre in the head frame [m] (NaN if not seen).
        pixels: (u_L, v_L, u_R, v_R) [px] used for the reprojection (NaN if not seen).
        visible: the ball was found entirely inside both images.
        area: blob area in each image [px] (the ideal path: the predicted ellipse areas).
    """

    position: FloatArray
    pixels: FloatArray
    visible: bool
    area: FloatArray


@dataclass(frozen=True)
class BlobParams:
    """The green threshold.

    Attributes:
        min_green: minimal green channel (0-255).
        ratio: green must exceed ``ratio`` times red and blue.
        min_pixels: smaller blobs count as not seen.
    """

    min_green: int = 25
    ratio: float = 1.6
    min_pixels: int = 12


def green_mask(rgb: np.ndarray, params: BlobParams = BlobParams()) -> np.ndarray:
    """Boolean mask of the green pixels of an (H, W, 3 or 4) uint8 image."""
    img = np.asarray(rgb)
    r = img[..., 0].astype(np.float32)
    g = img[..., 1].astype(np.float32)
    b = img[..., 2].astype(np.float32)
    return (g >= params.min_green) & (g > params.ratio * r) & (g > params.ratio * b)


def blob_centroid(mask: np.ndarray, params: BlobParams = BlobParams()
                  ) -> tuple[FloatArray, int, bool] | None:
    """Sub-pixel centroid (u, v) [px] of a mask, its area [px] and whether it touches the border.

    Returns None for fewer than ``params.min_pixels`` pixels.
    """
    rows, cols = np.nonzero(mask)
    n = rows.shape[0]
    if n < params.min_pixels:
        return None
    h, w = mask.shape
    border = bool(rows.min() == 0 or cols.min() == 0 or rows.max() == h - 1 or cols.max() == w - 1)
    return np.array([cols.mean() + 0.5, rows.mean() + 0.5]), int(n), border


def _not_seen(area: FloatArray | None = None) -> Percept:
    return Percept(position=NOT_SEEN.copy(), pixels=np.full(4, np.nan), visible=False,
                   area=np.zeros(2) if area is None else area)


def correct_perspective(rig: StereoRig, pixels: FloatArray, radius: float,
                        iterations: int = 2) -> FloatArray:
    """Head-frame centre [m] from the two silhouette centroids of a sphere of known radius.

    Fixed point: p <- reproject(pixels - (silhouette centre(p) - projection(p))).
    """
    p = rig.reproject(pixels)
    for _ in range(iterations):
        if not np.all(np.isfinite(p)):
            return p
        offset = np.empty(4)
        for k, side in enumerate(("left", "right")):
            p_C = rig.to_camera(p, side)
            sil = rig.silhouette(p_C, radius)
            if sil is None:
                return p
            offset[2 * k: 2 * k + 2] = sil[0] - rig.project(p_C)
        p = rig.reproject(np.asarray(pixels, dtype=float) - offset)
    return p


def stereo_ball(left_rgb: np.ndarray, right_rgb: np.ndarray, rig: StereoRig, radius: float,
                params: BlobParams = BlobParams(), perspective: bool = True) -> Percept:
    """The stereo path: threshold, centroids, reprojection (optionally perspective-corrected).

    Args:
        left_rgb: left colour image, (H, W, 3|4) uint8.
        right_rgb: right colour image.
        rig: the stereo rig.
        radius: ball radius [m] (for the perspective correction).
        params: the green threshold.
        perspective: remove the sphere's silhouette offset (see module docstring).
    """
    found = [blob_centroid(green_mask(img, params), params) for img in (left_rgb, right_rgb)]
    area = np.array([f[1] if f is not None else 0 for f in found], dtype=float)
    if found[0] is None or found[1] is None:
        return _not_seen(area)
    pixels = np.concatenate([found[0][0], found[1][0]])
    visible = not (found[0][2] or found[1][2])
    p = correct_perspective(rig, pixels, radius) if perspective else rig.reproject(pixels)
    if not np.all(np.isfinite(p)):
        return Percept(position=NOT_SEEN.copy(), pixels=pixels, visible=False, area=area)
    return Percept(position=p, pixels=pixels, visible=visible, area=area)


def quantize(pixels: FloatArray, quantum: float = 1.0) -> FloatArray:
    """Each coordinate moved to the centre of its cell of ``quantum`` px (0: unchanged)."""
    px = np.asarray(pixels, dtype=float)
    if quantum <= 0:
        return px.copy()
    return (np.floor(px / quantum) + 0.5) * quantum


def ideal_ball(p_H: FloatArray, rig: StereoRig, radius: float, quantum: float = 1.0) -> Percept:
    """The ideal path: project the true centre, quantize the pixels, reproject.

    Args:
        p_H: true ball centre in the head frame [m].
        rig: the stereo rig.
        radius: ball radius [m] (decides visibility: the whole ball inside both images).
        quantum: pixel quantization [px]; 1 is the camera's pixel grid, 0 turns it off.
    """
    p_H = np.asarray(p_H, dtype=float)
    sils = rig.silhouettes(p_H, radius)
    if sils[0] is None or sils[1] is None:
        return _not_seen()
    pixels = quantize(rig.project_head(p_H), quantum)
    return Percept(position=rig.reproject(pixels), pixels=pixels, visible=rig.inside(sils),
                   area=np.array([sils[0][2], sils[1][2]]))


def seen_point(p_H: FloatArray, rig: StereoRig, quantum: float = 1.0) -> FloatArray:
    """A point as the ideal stereo pair reports it: projected, quantized, reprojected [m].

    NaN if it is not in front of both cameras.
    """
    p_H = np.asarray(p_H, dtype=float)
    if min(rig.to_camera(p_H, "left")[2], rig.to_camera(p_H, "right")[2]) <= rig.near:
        return NOT_SEEN.copy()
    return rig.reproject(quantize(rig.project_head(p_H), quantum))


def sphere_residuals(points: FloatArray, center: FloatArray, radius: float
                     ) -> tuple[FloatArray, FloatArray]:
    """Residuals |p_i - c| - r [m] of (N, 3) points and their derivative by c: ((N,), (N, 3))."""
    d = np.asarray(points, dtype=float) - center
    n = np.linalg.norm(d, axis=1)
    n = np.where(n > 1e-12, n, 1e-12)
    return n - radius, -d / n[:, None]


def fit_sphere(points: FloatArray, radius: float | None = None,
               iterations: int = 10) -> FloatArray:
    """Least-squares sphere centre of (N, 3) points [m].

    An algebraic fit |p|^2 = 2 c.p + k starts; with a known ``radius``, Gauss-Newton on
    sum (|p_i - c| - r)^2 refines it.
    """
    P = np.asarray(points, dtype=float)
    if P.shape[0] < 4:
        return NOT_SEEN.copy()
    A = np.column_stack([2.0 * P, np.ones(P.shape[0])])
    sol, *_ = np.linalg.lstsq(A, (P * P).sum(axis=1), rcond=None)
    c = sol[:3]
    if radius is None:
        return c
    for _ in range(iterations):
        res, Jc = sphere_residuals(P, c, radius)
        step, *_ = np.linalg.lstsq(Jc, -res, rcond=None)
        c = c + step
        if np.linalg.norm(step) < 1e-9:
            break
    return c


def load_open3d():  # noqa: ANN201 - the open3d module
    """Import Open3D, preloading the libusb it links against (from ``libusb_package``)."""
    import ctypes

    try:
        import libusb_package  # type: ignore[import-not-found]

        ctypes.CDLL(str(libusb_package.get_library_path()), mode=ctypes.RTLD_GLOBAL)
    except (ImportError, OSError):
        pass
    import open3d  # type: ignore[import-not-found]

    return open3d


def depth_to_cloud(depth: np.ndarray, rgb: np.ndarray, rig: StereoRig,
                   far: float) -> tuple[FloatArray, FloatArray]:
    """Open3D point cloud of a depth image [m] with its colours: (N, 3) points [m], (N, 3) rgb.

    Open3D back-projects pixel (j, i) as ((j - cx) z / fx, (i - cy) z / fy, z); passing
    cx - 0.5, cy - 0.5 puts the ray through the pixel centre as in Drake's renderer.
    """
    o3d = load_open3d()
    d = np.asarray(depth, dtype=np.float32).reshape(rig.height, rig.width)
    d = np.where(np.isfinite(d) & (d > 0), d, 0.0).astype(np.float32)
    color = np.ascontiguousarray(np.asarray(rgb)[..., :3], dtype=np.uint8)
    rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(
        o3d.geometry.Image(color), o3d.geometry.Image(np.ascontiguousarray(d)),
        depth_scale=1.0, depth_trunc=float(far), convert_rgb_to_intensity=False)
    intr = o3d.camera.PinholeCameraIntrinsic(rig.width, rig.height, rig.fx, rig.fy,
                                             rig.cx - 0.5, rig.cy - 0.5)
    cloud = o3d.geometry.PointCloud.create_from_rgbd_image(rgbd, intr)
    return np.asarray(cloud.points), np.asarray(cloud.colors) * 255.0


def pointcloud_ball(depth: np.ndarray, rgb: np.ndarray, rig: StereoRig, radius: float,
                    side: str = "left", far: float = 3.0,
                    params: BlobParams = BlobParams(), trim: float = 0.002
                    ) -> tuple[FloatArray, int]:
    """The point-cloud path: green points of one camera's cloud, sphere fit, in the head frame.

    Green points farther than the ball's diameter from their median depth are dropped, a
    sphere of the known radius is fitted, points more than ``trim`` [m] off it are dropped and
    the sphere is fitted again.

    Args:
        depth: depth image [m], (H, W) or (H, W, 1) float32.
        rgb: the same camera's colour image.
        rig: the stereo rig (for the camera's intrinsics and pose).
        radius: ball radius [m].
        side: ``left`` or ``right`` camera.
        far: maximal depth kept [m].
        params: the green threshold.
        trim: residual above which a point is dropped before the final fit [m].

    Returns:
        Ball centre in the head frame [m] (NaN if fewer than ``params.min_pixels`` green points)
        and the number of green points used.
    """
    pts, cols = depth_to_cloud(depth, rgb, rig, far)
    keep = green_mask(cols[None, :, :], params)[0] if len(pts) else np.zeros(0, bool)
    P = pts[keep]
    if len(P) >= params.min_pixels:  # a ball spans at most its diameter in depth
        P = P[np.abs(P[:, 2] - np.median(P[:, 2])) <= 2.0 * radius]
    n = int(len(P))
    if n < params.min_pixels:
        return NOT_SEEN.copy(), n
    c = fit_sphere(P, radius)
    # edge pixels can pair the ball's colour with the depth of what lies behind it: drop the
    # points off the fitted sphere by more than ``trim`` and fit again
    off = np.abs(np.linalg.norm(P - c, axis=1) - radius) > trim
    if off.any() and (~off).sum() >= params.min_pixels:
        P = P[~off]
        n = int(len(P))
        c = fit_sphere(P, radius)
    X = rig.X_HL if side == "left" else rig.X_HR
    return X[:3, :3] @ c + X[:3, 3], n
