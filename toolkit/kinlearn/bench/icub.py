"""``kinlearn bench icub`` (also ``kinlearn bench diagram --scenario icub-...``): servo steps/s.

Control steps per second of the iCub visual-servoing loop (Drake physics, PD actuators) with
each perception mode: ``ideal`` (no rendering), ``stereo`` (both colour images rendered each
step), ``pointcloud`` (left depth + colour, Open3D). Timed two ways:

* ``session``: the experiment's loop (:class:`kinlearn.icub.session.ServoSession`: Python
  supervisor, ball reaching back and forth between the asterisk centre and a point 5 cm away);
* ``diagram``: the closed-loop Drake diagram (:func:`kinlearn.icub.systems.build_servo_loop`)
  advanced by the Simulator alone.

Also: milliseconds per rendered 320 x 240 image (colour, depth) and per physics step alone.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from kinlearn.bench.common import (
    add_quiet,
    choices_of,
    machine_info,
    memory_info,
    pin_one_core,
    progress,
    restores_affinity,
    summarize,
)

MODES = ("ideal", "stereo", "pointcloud")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the iCub benchmark."""
    parser.add_argument("--scenario", default="icub-visual-servoing-analytic",
                        help="an icub-visual-servoing scenario (its learner, plant, controller)")
    parser.add_argument("--modes", default=",".join(MODES),
                        help=f"perception modes to time, comma separated, out of "
                             f"{', '.join(MODES)}")
    parser.add_argument("--ticks", type=int, default=200, help="control steps per timing, ideal")
    parser.add_argument("--rendered-ticks", type=int, default=40,
                        help="control steps per timing with rendering")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--renders", type=int, default=20, help="images per render timing")
    add_quiet(parser)


def _opt(args: argparse.Namespace, name: str, default: Any) -> Any:
    value = getattr(args, name, None)
    return default if value is None else value


def time_session(sc: Any, ticks: int) -> tuple[float, int, int]:
    """Seconds, steps and the learner's n_rfs after ``ticks`` steps of the session loop."""
    from kinlearn.icub.session import ServoSession

    s = ServoSession(sc, 0)
    c = np.asarray(sc.asterisk.center, dtype=float)
    targets = [c + np.array([0.0, 0.05, 0.0]), c]
    s.reach(targets[0], learn=False, budget=2)  # warm-up: first render, Numba
    t0, n0, k = time.perf_counter(), s.ticks, 0
    while s.ticks - n0 < ticks:
        res = s.reach(targets[k % 2], learn=sc.learner.name != "analytic",
                      budget=ticks - (s.ticks - n0))
        if res.lost:
            s.go_home()
        k += 1
    wall = time.perf_counter() - t0
    return wall, s.ticks - n0, 0 if s.learner is None else int(s.learner.n_rfs)


def time_diagram(sc: Any, mode: str, ticks: int) -> float:
    """Seconds for ``ticks`` control steps of the closed-loop diagram under the Simulator."""
    from pydrake.systems.analysis import Simulator

    from kinlearn.icub.description import BALL_FRAME, load_additions, servo_robot
    from kinlearn.icub.perception import StereoRig
    from kinlearn.icub.posture import view_frame
    from kinlearn.icub.servo import ServoLaw
    from kinlearn.icub.session import home_posture
    from kinlearn.icub.systems import MODE_SERVO, build_servo_loop
    from kinlearn.kinematics import Kinematics, TaskKinematics
    from kinlearn.robots import from_urdf

    r = servo_robot()
    kw = Kinematics(from_urdf(r.urdf, joints=r.joints, ee_frame=BALL_FRAME, root=r.root,
                              default=list(r.default)))
    q_home = home_posture(sc, kw, Kinematics(r), StereoRig.from_spec(load_additions().cameras))

    def law(rig, robot):  # noqa: ANN001, ANN202
        o, R = view_frame(rig)
        return ServoLaw(view_origin=o, view_rotation=R, lower=robot.lower, upper=robot.upper,
                        config=sc.controller)

    def source(robot):  # noqa: ANN001, ANN202
        if sc.learner.name == "analytic":
            from kinlearn.systems.jacobian import AnalyticJacobian

            return AnalyticJacobian(task_kin=TaskKinematics.of(robot))
        from kinlearn.learning import create
        from kinlearn.systems.jacobian import LearnedJacobian

        return LearnedJacobian(learner=create(sc.learner.name, robot.spec(3, 0),
                                              **sc.learner.params),
                               lower=robot.lower, upper=robot.upper, dt=sc.plant.dt)

    loop = build_servo_loop(perception=mode, jacobian_factory=source, law_factory=law,
                            q_home=q_home, scene_config=sc.plant,
                            quantum=sc.task_space.quantum)
    d = loop.diagram
    ctx = d.CreateDefaultContext()
    loop.scene.set_posture(ctx, q_home)
    d.GetInputPort("target_W").FixValue(ctx, np.asarray(sc.asterisk.center) + [0, 0.05, 0])
    d.GetInputPort("mode").FixValue(ctx, [MODE_SERVO])
    d.GetInputPort("t").FixValue(ctx, [1.0])
    if d.HasInputPort("learn"):
        d.GetInputPort("learn").FixValue(ctx, [1.0])
    sim = Simulator(d, ctx)
    dt = sc.plant.dt
    sim.AdvanceTo(2 * dt)  # warm-up
    t0 = time.perf_counter()
    sim.AdvanceTo((2 + ticks) * dt)
    return time.perf_counter() - t0


def time_renders(n: int) -> dict[str, float]:
    """Milliseconds per 320 x 240 colour and depth image of one head camera."""
    from kinlearn.icub.config import SceneConfig
    from kinlearn.icub.scene import build_scene
    from kinlearn.icub.views import SERVO_DEFAULT

    d, pieces = build_scene(SceneConfig())
    ctx = d.CreateDefaultContext()
    cam = pieces.cameras.left
    cctx = cam.GetMyContextFromRoot(ctx)
    q0 = np.array(SERVO_DEFAULT)
    out = {}
    for name, port in (("color", cam.color_image_output_port()),
                       ("depth", cam.depth_image_32F_output_port())):
        pieces.set_posture(ctx, q0)
        port.Eval(cctx)  # warm-up
        t0 = time.perf_counter()
        for k in range(n):
            pieces.set_posture(ctx, q0 + 1e-3 * (k + 1))  # new pose: no cached image
            port.Eval(cctx)
        out[f"ms_per_{name}_image"] = 1e3 * (time.perf_counter() - t0) / n
    return out


def time_physics(sc: Any, ticks: int) -> float:
    """Milliseconds per control step of the plant alone (PD actuators, no perception)."""
    from dataclasses import replace

    from pydrake.systems.analysis import Simulator

    from kinlearn.icub.scene import build_scene
    from kinlearn.icub.views import SERVO_DEFAULT

    d, pieces = build_scene(replace(sc.plant, cameras=False))
    ctx = d.CreateDefaultContext()
    pieces.set_posture(ctx, np.array(SERVO_DEFAULT))
    d.get_input_port(0).FixValue(ctx, np.full(6, 0.02))
    sim = Simulator(d, ctx)
    dt = sc.plant.dt
    sim.AdvanceTo(dt)
    t0 = time.perf_counter()
    sim.AdvanceTo((1 + ticks) * dt)
    return 1e3 * (time.perf_counter() - t0) / ticks


@restores_affinity
def run(args: argparse.Namespace) -> dict[str, Any]:
    """Time every requested perception mode; JSON-able result."""
    from kinlearn.icub.config import load_icub_scenario

    if not hasattr(args, "rendered_ticks"):  # via `kinlearn bench diagram --scenario icub-...`
        args = argparse.Namespace(scenario=args.scenario,
                                  repeats=getattr(args, "repeats", None),
                                  quiet=getattr(args, "quiet", False))
    text = str(_opt(args, "modes", ",".join(MODES)))
    # checked before any timing; an empty --modes times the renders and the physics only
    modes = choices_of(text, "--modes", MODES, "perception mode") if text.strip(", ") else []
    pin_one_core()
    name = _opt(args, "scenario", "icub-visual-servoing-analytic")
    ticks = int(_opt(args, "ticks", 200))
    rticks = int(_opt(args, "rendered_ticks", 40))
    repeats = int(_opt(args, "repeats", 3))
    base = load_icub_scenario(name)
    say = progress(args)
    out: dict[str, Any] = {"benchmark": "icub", "scenario": base.name,
                           "learner": base.learner.name, "modes": {}}
    for mode in modes:
        sc = load_icub_scenario(name, {"task_space.perception": mode})
        n = ticks if mode == "ideal" else rticks
        sess, diag = [], []
        for _ in range(repeats):
            wall, steps, n_rfs = time_session(sc, n)
            sess.append(steps / wall)
            diag.append(n / time_diagram(sc, mode, n))
        out["modes"][mode] = {
            "steps_per_s": summarize(sess)["median"], "session": summarize(sess),
            "diagram_steps_per_s": summarize(diag)["median"], "diagram": summarize(diag),
            "ticks": n}
        say(f"bench icub {mode}: {out['modes'][mode]['steps_per_s']:.1f} steps/s")
    out.update(time_renders(int(_opt(args, "renders", 20))))
    out["ms_per_physics_step"] = time_physics(base, ticks)
    out["steps_per_s"] = out["modes"][modes[0]]["steps_per_s"] if modes else None
    out["n_rfs"] = n_rfs if modes else None   # the learner after the last timed session
    plugins: tuple[str, ...] = ()
    if base.learner.name != "analytic":
        from kinlearn.learning import discover

        info = discover().plugins.get(base.learner.name)
        plugins = (info.distribution,) if info is not None else ()
    out["memory"] = memory_info()
    out.update(machine_info(plugins))   # top level, as every other benchmark's JSON
    return out
