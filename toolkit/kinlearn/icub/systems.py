"""Drake systems around the pure perception and servo code, and the closed-loop diagram.

The loop (thesis Fig. 9.4)::

    scene (plant, cameras) --images / body poses--> ball sensor --x--> Jacobian source --J-->
    target sensor --x*--> ServoController (J_h tracks, J_a reaches) --dq--> CommandIntegrator
    --desired state--> PD actuators

The Jacobian source is kinlearn's :class:`~kinlearn.systems.jacobian.AnalyticJacobian`
(Pinocchio) or :class:`~kinlearn.systems.jacobian.LearnedJacobian` (any plugin, learning from
the perceived ball), so swapping it changes nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import (
    BasicVector,
    Context,
    Diagram,
    DiagramBuilder,
    LeafSystem,
    ValueProducer,
)
from pydrake.systems.primitives import MatrixGain
from pydrake.systems.sensors import ImageDepth32F, ImageRgba8U

from kinlearn.errors import ConfigError
from kinlearn.icub.description import BALL_FRAME, HEAD_FRAME
from kinlearn.icub.perception import (
    BlobParams,
    Percept,
    StereoRig,
    ideal_ball,
    pointcloud_ball,
    seen_point,
    stereo_ball,
)
from kinlearn.icub.scene import SceneConfig, ScenePieces, add_scene
from kinlearn.icub.servo import ServoLaw
from kinlearn.learning.types import FloatArray

PERCEPTION_MODES = ("stereo", "ideal", "pointcloud")
"""Ball perception paths: rendered stereo pair, ideal projection, rendered depth point cloud."""

MODE_SERVO, MODE_HOME, MODE_HOLD = 0, 1, 2
"""ServoController modes: the servo law, the scripted return home, zero velocity."""


class _BallOutputs(LeafSystem):
    """Common ports of the ball sensors; the percept is computed once per (time, plant state).

    Input ports:
        state: the plant's state. The percept is recomputed only when it changes (the images
            are rendered only then): a second consumer at the same state costs nothing.
    Output ports:
        position (3): ball centre in the head frame [m] (NaN when not seen).
        pixels (4): (u_L, v_L, u_R, v_R) [px] (NaN when not seen or not measured).
        visible (1): 1 if the whole ball was seen in both images, else 0.
    """

    def __init__(self, n_state: int) -> None:
        super().__init__()
        self.state_input = self.DeclareVectorInputPort("state", n_state)
        self._key: bytes | None = None
        self._last = _empty()
        self.evaluations = 0
        self._percept_cache = self.DeclareCacheEntry(
            "percept", ValueProducer(allocate=lambda: AbstractValue.Make(_empty()),
                                     calc=self._calc_cache),
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.position_output = self.DeclareVectorOutputPort(
            "position", 3, lambda c, o: o.SetFromVector(self._percept(c).position),
            {self._percept_cache.ticket()})
        self.pixels_output = self.DeclareVectorOutputPort(
            "pixels", 4, lambda c, o: o.SetFromVector(self._percept(c).pixels),
            {self._percept_cache.ticket()})
        self.visible_output = self.DeclareVectorOutputPort(
            "visible", 1, lambda c, o: o.SetFromVector([float(self._percept(c).visible)]),
            {self._percept_cache.ticket()})

    def _percept(self, context: Context) -> Percept:
        return self._percept_cache.Eval(context)

    def _calc_cache(self, context: Context, value: AbstractValue) -> None:
        key = self.state_input.Eval(context).tobytes()
        if key != self._key:
            self._key = key
            self._last = self.perceive(context)
            self.evaluations += 1
        value.set_value(self._last)

    def perceive(self, context: Context) -> Percept:
        """The percept of this context (subclasses)."""
        raise NotImplementedError


def _empty() -> Percept:
    return Percept(position=np.full(3, np.nan), pixels=np.full(4, np.nan), visible=False,
                   area=np.zeros(2))


class StereoBallSensor(_BallOutputs):
    """The rendered stereo path: green blobs in both colour images, reprojection.

    Input ports:
        left_color, right_color: ImageRgba8U of the two cameras.
    Output ports: see ``_BallOutputs`` (position, pixels, visible).

    Args:
        rig: the stereo rig.
        radius: ball radius [m].
        params: the green threshold.
    """

    def __init__(self, *, n_state: int, rig: StereoRig, radius: float,
                 params: BlobParams | None = None) -> None:
        self.rig, self.radius, self.params = rig, radius, params or BlobParams()
        super().__init__(n_state)
        self.left_input = self.DeclareAbstractInputPort("left_color",
                                                        AbstractValue.Make(ImageRgba8U()))
        self.right_input = self.DeclareAbstractInputPort("right_color",
                                                         AbstractValue.Make(ImageRgba8U()))

    def perceive(self, context: Context) -> Percept:
        """Threshold, centroids, perspective-corrected reprojection."""
        left = self.left_input.Eval(context).data
        right = self.right_input.Eval(context).data
        return stereo_ball(left, right, self.rig, self.radius, self.params)


class _PoseReader:
    """Reads the head and ball poses out of the plant's body-poses port."""

    def __init__(self, plant: MultibodyPlant) -> None:
        self.head = int(plant.GetBodyByName(HEAD_FRAME).index())
        self.ball = int(plant.GetBodyByName(BALL_FRAME).index())

    def head_point(self, poses: list[RigidTransform], p_W: FloatArray) -> FloatArray:
        return poses[self.head].inverse().multiply(np.asarray(p_W, dtype=float))

    def ball_in_head(self, poses: list[RigidTransform]) -> FloatArray:
        return self.head_point(poses, poses[self.ball].translation())


class IdealBallSensor(_BallOutputs):
    """The ideal path: the true ball centre projected, quantized and reprojected (no render).

    Input ports:
        body_poses: the plant's body poses.
    Output ports: see ``_BallOutputs``.

    Args:
        plant: the finalized plant.
        rig: the stereo rig.
        radius: ball radius [m].
        quantum: pixel quantization [px] (0: none).
    """

    def __init__(self, *, plant: MultibodyPlant, rig: StereoRig, radius: float,
                 quantum: float = 1.0) -> None:
        self.rig, self.radius, self.quantum = rig, radius, quantum
        self._poses = _PoseReader(plant)
        super().__init__(plant.num_multibody_states())
        self.poses_input = self.DeclareAbstractInputPort("body_poses",
                                                         AbstractValue.Make([RigidTransform()]))

    def perceive(self, context: Context) -> Percept:
        """Project the true centre."""
        p = self._poses.ball_in_head(self.poses_input.Eval(context))
        return ideal_ball(p, self.rig, self.radius, self.quantum)


class PointCloudBallSensor(_BallOutputs):
    """The point-cloud path: one camera's depth image, its green points, a sphere fit.

    Input ports:
        depth: ImageDepth32F [m] of the camera.
        color: ImageRgba8U of the same camera.
    Output ports: see ``_BallOutputs`` (``pixels`` stays NaN).

    Args:
        rig: the stereo rig.
        radius: ball radius [m].
        side: ``left`` or ``right``.
        far: maximal depth [m].
    """

    def __init__(self, *, n_state: int, rig: StereoRig, radius: float, side: str = "left",
                 far: float = 3.0) -> None:
        self.rig, self.radius, self.side, self.far = rig, radius, side, far
        super().__init__(n_state)
        self.depth_input = self.DeclareAbstractInputPort("depth",
                                                         AbstractValue.Make(ImageDepth32F()))
        self.color_input = self.DeclareAbstractInputPort("color",
                                                         AbstractValue.Make(ImageRgba8U()))

    def perceive(self, context: Context) -> Percept:
        """Cloud, green points, sphere fit."""
        p, n = pointcloud_ball(self.depth_input.Eval(context).data,
                               self.color_input.Eval(context).data, self.rig, self.radius,
                               self.side, self.far)
        seen = bool(np.all(np.isfinite(p)))
        return Percept(position=p, pixels=np.full(4, np.nan),
                       visible=seen and self.rig.in_view(p, self.radius),
                       area=np.array([float(n), 0.0]))


class TargetSensor(LeafSystem):
    """A target fixed in the world, seen by the cameras: ideal projection into both images.

    Input ports:
        target_W (3): target point in the world [m].
        body_poses: the plant's body poses.
    Output ports:
        target (3): the perceived target in the head frame [m].

    Args:
        plant: the finalized plant.
        rig: the stereo rig.
        quantum: pixel quantization [px] (0: the exact head-frame point).
    """

    def __init__(self, *, plant: MultibodyPlant, rig: StereoRig, quantum: float = 1.0) -> None:
        super().__init__()
        self.rig, self.quantum = rig, quantum
        self._poses = _PoseReader(plant)
        self.target_input = self.DeclareVectorInputPort("target_W", 3)
        self.poses_input = self.DeclareAbstractInputPort("body_poses",
                                                         AbstractValue.Make([RigidTransform()]))
        self.target_output = self.DeclareVectorOutputPort("target", 3, self._calc)

    def _calc(self, context: Context, out: BasicVector) -> None:
        p = self._poses.head_point(self.poses_input.Eval(context), self.target_input.Eval(context))
        if self.quantum > 0:
            seen = seen_point(p, self.rig, self.quantum)
            p = seen if np.all(np.isfinite(seen)) else p
        out.SetFromVector(p)


class ServoController(LeafSystem):
    """The section 9.2 control split as a system, plus a scripted return home.

    Input ports:
        J (18): Jacobian of the ball over the six joints, row-major (3 x 6) [m/rad].
        ball (3): perceived ball in the head frame [m].
        target (3): perceived target in the head frame [m].
        q (6): joint angles [rad].
        t (1): time since the task started, at the end of the coming step [s].
        mode (1): 0 servo (:class:`~kinlearn.icub.servo.ServoLaw`), 1 home (scripted:
            dq = clip(gain (q_home - q)) to ``home_speed``), 2 hold (dq = 0).
    Output ports:
        dq (6): joint velocity command [rad/s].

    Args:
        law: the servo law.
        dt: control period [s].
        q_home: home posture [rad].
        home_gain: gain of the scripted return [1/s].
        home_speed: its joint speed bound [rad/s].
    """

    def __init__(self, *, law: ServoLaw, dt: float, q_home: FloatArray, home_gain: float = 2.0,
                 home_speed: float = 1.0) -> None:
        super().__init__()
        self.law, self.dt = law, float(dt)
        self.q_home = np.asarray(q_home, dtype=float)
        self.home_gain, self.home_speed = float(home_gain), float(home_speed)
        self.J_input = self.DeclareVectorInputPort("J", 18)
        self.ball_input = self.DeclareVectorInputPort("ball", 3)
        self.target_input = self.DeclareVectorInputPort("target", 3)
        self.q_input = self.DeclareVectorInputPort("q", 6)
        self.t_input = self.DeclareVectorInputPort("t", 1)
        self.mode_input = self.DeclareVectorInputPort("mode", 1)
        self.dq_output = self.DeclareVectorOutputPort("dq", 6, self._calc_dq)

    def home_velocity(self, q: FloatArray) -> FloatArray:
        """The scripted return: dq = clip(gain (q_home - q), +-home_speed) [rad/s]."""
        return np.clip(self.home_gain * (self.q_home - q), -self.home_speed, self.home_speed)

    def _calc_dq(self, context: Context, out: BasicVector) -> None:
        mode = int(round(float(self.mode_input.Eval(context)[0])))
        q = self.q_input.Eval(context)
        if mode == MODE_HOLD:
            out.SetFromVector(np.zeros(6))
            return
        if mode == MODE_HOME:
            out.SetFromVector(self.home_velocity(q))
            return
        x = self.ball_input.Eval(context)
        if not np.all(np.isfinite(x)):  # nothing seen: stand still (the supervisor resets)
            out.SetFromVector(np.zeros(6))
            return
        J = self.J_input.Eval(context).reshape(3, 6)
        out.SetFromVector(self.law.step(J, x, self.target_input.Eval(context), q,
                                        float(self.t_input.Eval(context)[0]), self.dt))


class _TruthSensor(LeafSystem):
    """Drake's ball centre in the head frame [m] (ground truth, for reports).

    Input ports:
        body_poses: the plant's body poses.
    Output ports:
        truth (3): the ball centre in the head frame [m].
    """

    def __init__(self, plant: MultibodyPlant) -> None:
        super().__init__()
        self._poses = _PoseReader(plant)
        self.poses_input = self.DeclareAbstractInputPort("body_poses",
                                                         AbstractValue.Make([RigidTransform()]))
        self.truth_output = self.DeclareVectorOutputPort(
            "truth", 3, lambda c, o: o.SetFromVector(
                self._poses.ball_in_head(self.poses_input.Eval(c))))


@dataclass
class ServoDiagram:
    """A servoing diagram and handles to its parts.

    Attributes:
        diagram: the built diagram. Outputs: ``q`` (6) [rad], ``ball`` (3) [m], ``visible``
            (1), ``pixels`` (4) [px], ``truth`` (3) [m, Drake's ball centre in the head frame]
            and, closed loop, ``target`` (3) and ``dq`` (6). Inputs: open loop ``dq`` (6)
            [rad/s]; closed loop ``target_W`` (3) [m], ``t`` (1) [s], ``mode`` (1) and, with a
            learned source, ``learn`` (1).
        scene: the scene pieces (plant, cameras, integrator, robot).
        sensor: the ball sensor.
        rig: the stereo rig.
        jacobian: the Jacobian source system (closed loop only).
        controller: the ServoController (closed loop only).
    """

    diagram: Diagram
    scene: ScenePieces
    sensor: _BallOutputs
    rig: StereoRig
    jacobian: LeafSystem | None = None
    controller: ServoController | None = None


def _add_sensing(builder: DiagramBuilder, perception: str, scene_config: SceneConfig,
                 quantum: float) -> tuple[ScenePieces, _BallOutputs, MatrixGain, StereoRig]:
    from dataclasses import replace

    if perception not in PERCEPTION_MODES:
        raise ConfigError(f"unknown perception {perception!r}; expected one of "
                          f"{', '.join(PERCEPTION_MODES)}", field="task_space.perception",
                          value=perception, expected=" | ".join(PERCEPTION_MODES))
    scene = add_scene(builder, replace(scene_config, cameras=perception != "ideal"))
    plant = scene.plant
    rig = StereoRig.from_spec(scene.additions.cameras)
    radius = scene.additions.ball.radius
    nx = plant.num_multibody_states()
    S = np.zeros((6, nx))  # the chain's q out of the plant state [q; v]
    S[np.arange(6), scene.q_index] = 1.0
    q_sel = builder.AddSystem(MatrixGain(S))
    q_sel.set_name("chain_positions")
    builder.Connect(plant.get_state_output_port(), q_sel.get_input_port())
    sensor: _BallOutputs
    if perception == "stereo":
        sensor = builder.AddSystem(StereoBallSensor(n_state=nx, rig=rig, radius=radius))
        builder.Connect(scene.cameras.left.color_image_output_port(), sensor.left_input)
        builder.Connect(scene.cameras.right.color_image_output_port(), sensor.right_input)
    elif perception == "pointcloud":
        sensor = builder.AddSystem(PointCloudBallSensor(n_state=nx, rig=rig, radius=radius,
                                                        far=scene.additions.cameras.far))
        builder.Connect(scene.cameras.left.depth_image_32F_output_port(), sensor.depth_input)
        builder.Connect(scene.cameras.left.color_image_output_port(), sensor.color_input)
    else:
        sensor = builder.AddSystem(IdealBallSensor(plant=plant, rig=rig, radius=radius,
                                                   quantum=quantum))
        builder.Connect(plant.get_body_poses_output_port(), sensor.poses_input)
    sensor.set_name(f"{perception}_ball_sensor")
    builder.Connect(plant.get_state_output_port(), sensor.state_input)
    truth = builder.AddSystem(_TruthSensor(plant))
    builder.Connect(plant.get_body_poses_output_port(), truth.poses_input)
    builder.ExportOutput(q_sel.get_output_port(), "q")
    builder.ExportOutput(sensor.position_output, "ball")
    builder.ExportOutput(sensor.visible_output, "visible")
    builder.ExportOutput(sensor.pixels_output, "pixels")
    builder.ExportOutput(truth.truth_output, "truth")
    return scene, sensor, q_sel, rig


def build_servo_plant(*, perception: str, scene_config: SceneConfig | None = None,
                      quantum: float = 1.0) -> ServoDiagram:
    """The open loop for a supervisor in Python: scene + ball sensor, ``dq`` as the input.

    The caller reads the outputs just before each control tick (the sensor renders once per
    state), computes dq and fixes the ``dq`` input (see :mod:`kinlearn.icub.experiment`).

    Args:
        perception: ``stereo``, ``ideal`` or ``pointcloud`` (``ideal`` builds no cameras).
        scene_config: physics and actuation.
        quantum: pixel quantization of the ideal sensor [px].
    """
    builder = DiagramBuilder()
    scene_config = scene_config or SceneConfig()
    scene, sensor, _, rig = _add_sensing(builder, perception, scene_config, quantum)
    builder.ExportInput(scene.integrator.dq_input, "dq")
    diagram = builder.Build()
    diagram.set_name(f"icub_servo_plant_{perception}")
    return ServoDiagram(diagram=diagram, scene=scene, sensor=sensor, rig=rig)


def build_servo_loop(*, perception: str, jacobian_factory, law_factory,  # noqa: ANN001
                     q_home: FloatArray, scene_config: SceneConfig | None = None,
                     quantum: float = 1.0, target_quantum: float | None = None
                     ) -> ServoDiagram:
    """The closed loop: sensor -> Jacobian source -> ServoController -> integrator.

    Args:
        perception: ``stereo``, ``ideal`` or ``pointcloud`` (``ideal`` builds no cameras).
        jacobian_factory: ``robot -> LeafSystem`` with input ports ``q`` (and, if learned,
            ``x`` and ``learn``) and output ``J`` (see :mod:`kinlearn.systems.jacobian`).
        law_factory: ``(rig, robot) -> ServoLaw``.
        q_home: home posture of the scripted reset [rad].
        scene_config: physics and actuation.
        quantum: pixel quantization of the ideal ball sensor [px].
        target_quantum: pixel quantization of the target sensor (default: ``quantum``).
    """
    builder = DiagramBuilder()
    scene_config = scene_config or SceneConfig()
    scene, sensor, q_sel, rig = _add_sensing(builder, perception, scene_config, quantum)
    plant, robot = scene.plant, scene.robot
    target = builder.AddSystem(TargetSensor(
        plant=plant, rig=rig, quantum=quantum if target_quantum is None else target_quantum))
    builder.Connect(plant.get_body_poses_output_port(), target.poses_input)
    jac = builder.AddSystem(jacobian_factory(robot))
    jac.set_name("jacobian_source")
    builder.Connect(q_sel.get_output_port(), jac.GetInputPort("q"))
    if jac.HasInputPort("x"):
        builder.Connect(sensor.position_output, jac.GetInputPort("x"))
    ctrl = builder.AddSystem(ServoController(law=law_factory(rig, robot),
                                             dt=scene_config.dt, q_home=q_home))
    ctrl.set_name("servo_controller")
    builder.Connect(jac.GetOutputPort("J"), ctrl.J_input)
    builder.Connect(sensor.position_output, ctrl.ball_input)
    builder.Connect(target.target_output, ctrl.target_input)
    builder.Connect(q_sel.get_output_port(), ctrl.q_input)
    builder.Connect(ctrl.dq_output, scene.integrator.dq_input)
    builder.ExportInput(target.target_input, "target_W")
    builder.ExportInput(ctrl.t_input, "t")
    builder.ExportInput(ctrl.mode_input, "mode")
    if jac.HasInputPort("learn"):
        builder.ExportInput(jac.GetInputPort("learn"), "learn")
    builder.ExportOutput(target.target_output, "target")
    builder.ExportOutput(ctrl.dq_output, "dq")
    diagram = builder.Build()
    diagram.set_name(f"icub_servo_loop_{perception}")
    return ServoDiagram(diagram=diagram, scene=scene, sensor=sensor, rig=rig, jacobian=jac,
                        controller=ctrl)
