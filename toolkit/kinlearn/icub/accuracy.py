"""Measure the perception error (the numbers of docs/icub.md).

``python -m kinlearn.icub.accuracy --postures 200 --probes 200 --seed 0 [--json out.json]``
renders each case once (both cameras, colour + depth) and compares the stereo (with and
without the perspective correction: ``stereo``, ``stereo_raw``), point-cloud and ideal (1 px
and 0.1 px quantization: ``ideal``, ``ideal_fine``) estimates with the true ball centre;
``ideal_vs_rendered_px`` is the largest pixel gap between the ideal (1 px) and the rendered
centroids.

* **reachable**: the hand's ball at random postures (ground truth: Pinocchio). The four arm
  joints are uniform within their limits; the neck then points the head at the ball (least
  squares on the image offset) plus a uniform perturbation of +-0.15 rad, clipped to the neck
  limits. A posture is kept if the whole ball lies inside both images and its centre is
  0.25-0.6 m from the midpoint of the cameras. The iCub's arm reaches only ~0.4 m from the eyes.
* **probe**: to cover 0.25-0.6 m, a free ball of the same size placed at random in front of the
  head (distance uniform in 0.25-0.6 m, image position uniform with the whole ball inside both
  images), the arm lowered out of view, the neck at random (pitch -0.2..0.5, yaw +-0.9 rad).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from kinlearn.icub.perception import StereoRig, ideal_ball, pointcloud_ball, stereo_ball
from kinlearn.icub.posture import aim_neck
from kinlearn.kinematics import Kinematics
from kinlearn.learning.types import FloatArray
from kinlearn.robots import Robot

ARM_LOWERED = (0.0, 0.15, 0.0, 0.2)
"""Arm posture [rad] with the hand's ball out of view (for the probe cases)."""


def sample_postures(robot: Robot, rig: StereoRig, radius: float, n: int, seed: int,
                    dist: tuple[float, float] = (0.25, 0.6), neck_jitter: float = 0.15,
                    max_tries: int = 200_000) -> FloatArray:
    """``n`` random postures with the whole ball in both images at ``dist`` [m] from the eyes."""
    kin = Kinematics(robot)
    rng = np.random.default_rng(seed)
    mid = 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3])
    out = []
    for _ in range(max_tries):
        q = aim_neck(kin, rig, rng.uniform(robot.lower, robot.upper))
        q[4:] = np.clip(q[4:] + rng.uniform(-neck_jitter, neck_jitter, 2), robot.lower[4:],
                        robot.upper[4:])
        p = kin.position(q)
        if dist[0] <= float(np.linalg.norm(p - mid)) <= dist[1] and \
                rig.in_view(p, radius, margin=2.0):
            out.append(q)
            if len(out) == n:
                break
    return np.array(out)


def _in_image(rig: StereoRig, p_C: FloatArray, radius: float) -> bool:
    sil = rig.silhouette(p_C, radius)
    if sil is None:
        return False
    (u, v), (du, dv), _ = sil
    return u + du > 0 and u - du < rig.width and v + dv > 0 and v - dv < rig.height


def sample_probes(robot: Robot, rig: StereoRig, radius: float, n: int, seed: int,
                  dist: tuple[float, float] = (0.25, 0.6)) -> tuple[FloatArray, FloatArray]:
    """``n`` (posture, head-frame probe centre [m]) pairs.

    The probe lies inside both images, the hand's ball in neither.
    """
    kin = Kinematics(robot)
    rng = np.random.default_rng(seed)
    mid = 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3])
    R = rig.X_HL[:3, :3]
    qs, ps = [], []
    while len(qs) < n:
        q = np.r_[ARM_LOWERED, rng.uniform(-0.2, 0.5), rng.uniform(-0.9, 0.9)]
        ray = np.array([(rng.uniform(0, rig.width) - rig.cx) / rig.fx,
                        (rng.uniform(0, rig.height) - rig.cy) / rig.fy, 1.0])
        p = mid + R @ (rng.uniform(*dist) * ray / np.linalg.norm(ray))
        hand = kin.position(q)
        if rig.in_view(p, radius, margin=2.0) and not any(
                _in_image(rig, rig.to_camera(hand, s), radius) for s in ("left", "right")):
            qs.append(q)
            ps.append(p)
    return np.array(qs), np.array(ps)


@dataclass
class Row:
    """One case: distance from the eyes [m], errors [m], ideal-vs-rendered gap [px]."""

    distance: float
    stereo: float
    stereo_raw: float
    cloud: float
    ideal: float
    ideal_fine: float
    ideal_px: float
    area_ratio: float


def measure(postures: int, probes: int, seed: int) -> dict:
    """Render the reachable and the probe cases; error statistics of every path (JSON-able)."""
    from kinlearn.icub.scene import SceneConfig, build_scene

    diagram, pieces = build_scene(SceneConfig(probe_ball=True))
    ctx = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(ctx, np.zeros(6))
    rig = StereoRig.from_spec(pieces.additions.cameras)
    radius = pieces.additions.ball.radius
    far = pieces.additions.cameras.far
    kin = Kinematics(pieces.robot)
    qs = sample_postures(pieces.robot, rig, radius, postures, seed)
    pq, pp = sample_probes(pieces.robot, rig, radius, probes, seed + 1)
    mid = 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3])
    ports = {k: diagram.GetOutputPort(k) for k in ("left_color", "right_color", "left_depth")}
    parked = np.array([0.0, -5.0, 0.0])  # the probe, when unused: 5 m above the head
    cases = [(q, None) for q in qs] + list(zip(pq, pp, strict=True))
    rows: dict[str, list[Row]] = {"reachable": [], "probe": []}
    t0 = time.perf_counter()
    for q, probe in cases:
        pieces.set_posture(ctx, q)
        pieces.place_probe(ctx, parked if probe is None else probe)
        truth = kin.position(q) if probe is None else probe
        left = ports["left_color"].Eval(ctx).data
        right = ports["right_color"].Eval(ctx).data
        depth = ports["left_depth"].Eval(ctx).data
        st = stereo_ball(left, right, rig, radius)
        raw = stereo_ball(left, right, rig, radius, perspective=False)
        cloud, _ = pointcloud_ball(depth, left, rig, radius, far=far)
        ideal = ideal_ball(truth, rig, radius)
        rows["reachable" if probe is None else "probe"].append(Row(
            distance=float(np.linalg.norm(truth - mid)),
            stereo=float(np.linalg.norm(st.position - truth)),
            stereo_raw=float(np.linalg.norm(raw.position - truth)),
            cloud=float(np.linalg.norm(cloud - truth)),
            ideal=float(np.linalg.norm(ideal.position - truth)),
            ideal_fine=float(np.linalg.norm(
                ideal_ball(truth, rig, radius, quantum=0.1).position - truth)),
            ideal_px=float(np.abs(ideal.pixels - st.pixels).max()),
            area_ratio=float(np.min(st.area / np.maximum(ideal.area, 1e-9))),
        ))
    return {"seed": seed, "render_seconds": time.perf_counter() - t0, "cases": len(cases),
            "reachable": summarize(rows["reachable"]), "probe": summarize(rows["probe"])}


def _stats(v: np.ndarray) -> dict[str, float]:
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {"n": 0}
    return {"n": int(v.size), "median": float(np.median(v)), "q75": float(np.quantile(v, 0.75)),
            "q95": float(np.quantile(v, 0.95)), "max": float(v.max()), "mean": float(v.mean())}


def summarize(rows: list[Row]) -> dict:
    """Error statistics: all cases, unoccluded ones, per distance band.

    Unoccluded: blob area >= 90 % of the predicted ellipse's in both images.
    """
    if not rows:
        return {"cases": 0}
    arr = {f.name: np.array([getattr(r, f.name) for r in rows]) for f in fields(Row)}
    clean = arr["area_ratio"] >= 0.90
    out: dict = {"cases": len(rows), "unoccluded": int(clean.sum()),
                 "min_area_ratio": float(arr["area_ratio"].min()),
                 "distance_m": {"min": float(arr["distance"].min()),
                                "max": float(arr["distance"].max())}}
    for key in ("stereo", "stereo_raw", "cloud", "ideal", "ideal_fine"):
        out[f"{key}_err_m"] = {"all": _stats(arr[key]), "unoccluded": _stats(arr[key][clean])}
    out["ideal_vs_rendered_px"] = {"all": _stats(arr["ideal_px"]),
                                   "unoccluded": _stats(arr["ideal_px"][clean])}
    bands = {}
    for lo, hi in ((0.25, 0.35), (0.35, 0.45), (0.45, 0.6)):
        sel = (arr["distance"] >= lo) & (arr["distance"] < hi)
        bands[f"{lo:.2f}-{hi:.2f}"] = {"stereo": _stats(arr["stereo"][sel]),
                                       "cloud": _stats(arr["cloud"][sel])}
    out["by_distance_m"] = bands
    return out


def main(argv: list[str] | None = None) -> None:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--postures", type=int, default=200, help="reachable postures")
    ap.add_argument("--probes", type=int, default=200, help="free-ball placements")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    text = json.dumps(measure(args.postures, args.probes, args.seed), indent=1)
    if args.json:
        from kinlearn.learning.persistence import atomic_write_bytes

        atomic_write_bytes(args.json, (text + "\n").encode("utf-8"))
    print(text)


if __name__ == "__main__":
    main()
