"""One simulated iCub under servo control, stepped from Python, one control tick at a time.

The diagram is :func:`kinlearn.icub.systems.build_servo_plant` (scene + ball sensor, the
velocity command as input). Each tick: read q and the percept (the sensor renders once), let
the Jacobian source learn from the last transition, compute dq with the servo law, fix the
command, and advance the simulation to just before the next tick (``k dt - time_step / 2``,
so the command integrator's update at ``k dt`` is the next thing that happens).

Targets are world points seen by the cameras: their head-frame position is the projection of
the point into both images (quantized like the ideal ball), reprojected.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import Simulator

from kinlearn.experiment.samples import SampleBuilder
from kinlearn.experiment.sources import AnalyticSource, JacobianSource, LearnedSource
from kinlearn.icub.config import IcubScenario
from kinlearn.icub.description import BALL_FRAME
from kinlearn.icub.perception import seen_point
from kinlearn.icub.posture import aim_neck, reach_arm, view_frame
from kinlearn.icub.servo import ServoLaw
from kinlearn.icub.systems import ServoDiagram, build_servo_plant
from kinlearn.kinematics import Kinematics
from kinlearn.learning import create
from kinlearn.learning.types import FloatArray
from kinlearn.robots import from_urdf


@dataclass
class Observation:
    """What one tick sees.

    Attributes:
        q: joint angles [rad].
        x: perceived ball in the head frame [m] (NaN when not seen).
        visible: the whole ball is inside both images.
        truth: Drake's ball centre in the head frame [m].
        ball_W: Drake's ball centre in the world [m].
        X_WH: head pose in the world (4 x 4).
    """

    q: FloatArray
    x: FloatArray
    visible: bool
    truth: FloatArray
    ball_W: FloatArray
    X_WH: FloatArray


@dataclass
class TaskResult:
    """One reaching task.

    Attributes:
        target_W: the target [m] (world).
        reached: the perceived distance fell below the goal threshold.
        lost: the ball left an image (the task was aborted; a reset follows).
        steps: control steps taken.
        x: perceived ball per tick, head frame [m], (k + 1, 3).
        target: perceived target per tick, head frame [m], (k + 1, 3).
        ball_W: true ball per tick, world [m], (k + 1, 3).
        jac_err: relative Frobenius error of each J used against Pinocchio's.
    """

    target_W: FloatArray
    reached: bool
    lost: bool
    steps: int
    x: FloatArray
    target: FloatArray
    ball_W: FloatArray
    jac_err: list[float] = field(default_factory=list)


def home_posture(sc: IcubScenario, kin_world: Kinematics, kin_head: Kinematics,
                 rig: object) -> FloatArray:
    """The posture with the ball at the asterisk centre, the head aimed at it [rad]."""
    q, err = reach_arm(kin_world, np.asarray(sc.asterisk.center, float),
                       kin_world.robot.default)
    if err > 1e-3:
        from kinlearn.errors import ConfigError

        raise ConfigError(f"asterisk.center {sc.asterisk.center} is out of the arm's reach "
                          f"(closest {err * 1000:.1f} mm away)", field="asterisk.center",
                          value=sc.asterisk.center, expected="a reachable point [m]")
    return aim_neck(kin_head, rig, q)  # type: ignore[arg-type]


class ServoSession:
    """A scene, a Jacobian source and the servo law, stepped tick by tick.

    Args:
        sc: the scenario.
        seed: the run's seed (the learner's).

    Attributes:
        robot: the servoing chain (ball in the head frame).
        kin: Pinocchio ground truth of the ball in the head frame.
        kin_world: the same in the world frame.
        source: the Jacobian source (analytic or learned).
        law: the servo law.
        q_home: home posture [rad].
        ticks: control ticks simulated so far.
        resets: scripted resets so far.
    """

    def __init__(self, sc: IcubScenario, seed: int) -> None:
        self.sc = sc
        self.dt = sc.plant.dt
        self.sd: ServoDiagram = build_servo_plant(perception=sc.task_space.perception,
                                                  scene_config=sc.plant,
                                                  quantum=sc.task_space.quantum)
        scene = self.sd.scene
        self.robot = scene.robot
        self.kin = Kinematics(self.robot)
        self.kin_world = Kinematics(from_urdf(self.robot.urdf, joints=self.robot.joints,
                                              ee_frame=BALL_FRAME, root=self.robot.root,
                                              default=list(self.robot.default)))
        self.rig = self.sd.rig
        self.radius = scene.additions.ball.radius
        o, R = view_frame(self.rig)
        self.law = ServoLaw(view_origin=o, view_rotation=R, lower=self.robot.lower,
                            upper=self.robot.upper, config=sc.controller)
        self.source: JacobianSource
        if sc.learner.name == "analytic":
            self.source = AnalyticSource()
            self.learner = None
        else:
            self.learner = create(sc.learner.name, self.robot.spec(n_task=3, seed=seed),
                                  **sc.learner.params)
            self.source = LearnedSource(self.learner, SampleBuilder(
                self.robot.lower, self.robot.upper, self.dt,
                learn_at_limits=sc.protocol.learn_at_limits,
                min_error=sc.protocol.sample_min_error))
        self.q_home = home_posture(sc, self.kin_world, self.kin, self.rig)
        d = self.sd.diagram
        self.ctx = d.CreateDefaultContext()
        self._dq = d.GetInputPort("dq")
        self._out = {n: d.GetOutputPort(n) for n in ("q", "ball", "visible", "truth")}
        self._dq.FixValue(self.ctx, np.zeros(6))
        scene.set_posture(self.ctx, self.q_home)
        self.sim = Simulator(d, self.ctx)
        self.sim.Initialize()
        self.ticks = 0
        self.resets = 0
        self._k = 0
        self.rng = np.random.default_rng(seed + 7919)

    # --- the tick ------------------------------------------------------------------------------
    def observe(self) -> Observation:
        """q, the percept and the ground truth at the current tick."""
        X = self.sd.scene.pose(self.ctx, "head").GetAsMatrix4()
        truth = self._out["truth"].Eval(self.ctx).copy()
        return Observation(q=self._out["q"].Eval(self.ctx).copy(),
                           x=self._out["ball"].Eval(self.ctx).copy(),
                           visible=bool(self._out["visible"].Eval(self.ctx)[0] > 0.5),
                           truth=truth, ball_W=X[:3, :3] @ truth + X[:3, 3], X_WH=X)

    def target_in_head(self, target_W: FloatArray, obs: Observation) -> FloatArray:
        """The target as the cameras see it, in the head frame [m]."""
        X = obs.X_WH
        p_H = X[:3, :3].T @ (np.asarray(target_W, float) - X[:3, 3])
        q = self.sc.task_space.target_quantum
        if q <= 0:
            return p_H
        seen = seen_point(p_H, self.rig, q)
        return seen if np.all(np.isfinite(seen)) else p_H

    def command(self, dq: FloatArray) -> None:
        """Apply dq [rad/s] for one control period and advance to just before the next tick."""
        self._dq.FixValue(self.ctx, np.asarray(dq, dtype=float))
        self._k += 1
        self.ticks += 1
        self.sim.AdvanceTo(self._k * self.dt - 0.5 * self.sc.plant.time_step)

    def teleport(self, q: FloatArray) -> None:
        """Put the robot at q [rad] at rest (between ticks); the next transition is no sample."""
        self.sd.scene.set_posture(self.ctx, q)
        self._dq.FixValue(self.ctx, np.zeros(6))
        self.source.reset()

    # --- tasks ---------------------------------------------------------------------------------
    def reach(self, target_W: FloatArray, *, learn: bool, budget: int | None = None
              ) -> TaskResult:
        """Servo the ball to a world target until reached, lost, or out of steps.

        Args:
            target_W: the target [m].
            learn: learning on (the source learns each transition, and the exploration
                noise ``protocol.explore`` is added to the command).
            budget: at most this many steps (default: the step limit).
        """
        p = self.sc.protocol
        limit = p.step_limit if budget is None else min(p.step_limit, budget)
        xs, ts, ws, errs = [], [], [], []
        reached = lost = False
        steps = 0
        while True:
            obs = self.observe()
            tgt = self.target_in_head(target_W, obs)
            xs.append(obs.x)
            ts.append(tgt)
            ws.append(obs.ball_W)
            if not obs.visible:
                lost = True
                break
            if float(np.linalg.norm(obs.x - tgt)) < p.goal_threshold:
                reached = True
                break
            if steps >= limit:
                break
            self.source.observe(obs.q, obs.x, learn)
            J_true = self.kin.jacobian(obs.q)
            J = self.source.jacobian(obs.q, J_true)
            errs.append(float(np.linalg.norm(J - J_true) / max(np.linalg.norm(J_true), 1e-12)))
            dq = self.law.step(J, obs.x, tgt, obs.q, (steps + 1) * self.dt, self.dt)
            if learn and p.explore > 0:
                dq = dq + self.rng.normal(scale=p.explore, size=dq.shape)
            self.command(dq)
            steps += 1
        return TaskResult(target_W=np.asarray(target_W, float), reached=reached, lost=lost,
                          steps=steps, x=np.array(xs), target=np.array(ts), ball_W=np.array(ws),
                          jac_err=errs)

    def go_home(self, budget: int | None = None, learn: bool = False) -> int:
        """The scripted reset: joints driven home at bounded speed; returns the steps taken.

        Args:
            budget: at most this many steps (and at most ``protocol.reset_steps``).
            learn: learn from the reset's motion while the ball is in view.
        """
        p = self.sc.protocol
        limit = p.reset_steps if budget is None else min(p.reset_steps, budget)
        self.resets += 1
        self.source.reset()
        steps = 0
        while steps < limit:
            obs = self.observe()
            if learn and obs.visible:
                self.source.observe(obs.q, obs.x, True)
            else:
                self.source.reset()
            if np.abs(obs.q - self.q_home).max() < p.home_tolerance:
                break
            self.command(np.clip(2.0 * (self.q_home - obs.q), -1.0, 1.0))
            steps += 1
        self.source.reset()
        return steps

    def at_home(self) -> bool:
        """Whether every joint is within ``protocol.home_tolerance`` of the home posture."""
        q = self._out["q"].Eval(self.ctx)   # the joints only: no percept is drawn
        return bool(np.abs(q - self.q_home).max() < self.sc.protocol.home_tolerance)

    @property
    def n_rfs(self) -> int:
        """Receptive fields of the learner (0 for the analytic source)."""
        return int(self.source.n_rfs)
