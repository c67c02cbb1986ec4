"""Pictures of the scene: each head camera's view and an outside view (``docs/figures/icub_*.png``).

Run ``python -m kinlearn.icub.views [--out docs/figures] [--q q1 ... q6]``.
"""

from __future__ import annotations

import argparse
import io
from pathlib import Path

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    RenderCameraCore,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo, RgbdSensor

from kinlearn.icub.cameras import RENDERER
from kinlearn.icub.scene import SceneConfig, add_scene
from kinlearn.learning.persistence import atomic_write_bytes
from kinlearn.learning.types import FloatArray

SERVO_DEFAULT = (-1.3, 0.4, 0.6, 0.8, -0.3, 0.2)
"""A posture with the ball near the image centres, 0.31 m from the eyes [rad]."""


def look_at(eye: FloatArray, target: FloatArray,
            up: FloatArray = (0.0, 0.0, 1.0)) -> RigidTransform:
    """Pose X_WC of a Drake camera at ``eye`` looking at ``target`` (+z forward, +y down)."""
    eye = np.asarray(eye, dtype=float)
    z = np.asarray(target, dtype=float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(-np.asarray(up, dtype=float), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return RigidTransform(RotationMatrix(np.column_stack([x, y, z])), eye)


def render_views(q: FloatArray, out_dir: Path) -> dict[str, Path]:
    """Render the left and right camera images and an outside view at posture q [rad]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    builder = DiagramBuilder()
    pieces = add_scene(builder, SceneConfig())
    world_id = pieces.plant.GetBodyFrameIdOrThrow(pieces.plant.world_body().index())
    core = RenderCameraCore(RENDERER, CameraInfo(640, 480, np.pi / 5), ClippingRange(0.05, 10.0),
                            RigidTransform())
    outside = builder.AddSystem(RgbdSensor(
        world_id, look_at([-0.9, -0.75, 0.55], [-0.15, -0.08, 0.15]),
        ColorRenderCamera(core, False), DepthRenderCamera(core, DepthRange(0.05, 10.0))))
    builder.Connect(pieces.scene_graph.get_query_output_port(), outside.query_object_input_port())
    builder.ExportInput(pieces.integrator.dq_input, "dq")
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(ctx, np.zeros(6))
    pieces.set_posture(ctx, np.asarray(q, dtype=float))
    out_dir.mkdir(parents=True, exist_ok=True)
    sensors = {"left": pieces.cameras.left, "right": pieces.cameras.right, "scene": outside}
    files = {}
    for name, sensor in sensors.items():
        img = sensor.color_image_output_port().Eval(sensor.GetMyContextFromRoot(ctx)).data
        path = out_dir / f"icub_{name}.png"
        buf = io.BytesIO()
        plt.imsave(buf, np.ascontiguousarray(img[:, :, :3]), format="png")
        atomic_write_bytes(path, buf.getvalue())   # a killed render leaves no half PNG
        files[name] = path
    return files


def main(argv: list[str] | None = None) -> None:
    """Command line: write the three PNGs."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/figures"))
    ap.add_argument("--q", type=float, nargs=6, default=list(SERVO_DEFAULT),
                    help="posture of the six chain joints [rad]")
    args = ap.parse_args(argv)
    for name, path in render_views(np.array(args.q), args.out).items():
        print(f"{name}: {path}")


if __name__ == "__main__":
    main()
