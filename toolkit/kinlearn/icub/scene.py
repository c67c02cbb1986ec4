"""The iCub servoing scene in Drake: a discrete MultibodyPlant with physics, PD actuators, cameras.

The plant loads :func:`kinlearn.icub.description.scene_urdf` (root welded to the world, every
joint outside the chain welded at its posture, the ball fixed to the left hand, camera links in
the head). The six chain joints get PD-controlled actuators (Drake's implicit PD under the SAP
solver) tracking the desired state of a :class:`CommandIntegrator`, plus gravity feedforward.
Gravity, inertia and the URDF's joint damping act on the arm and the neck.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.geometry import SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    DiscreteContactApproximation,
    MultibodyPlant,
)
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.framework import Context, Diagram, DiagramBuilder

from kinlearn.icub.cameras import HeadCameras, add_head_cameras
from kinlearn.icub.config import SceneConfig
from kinlearn.icub.description import (
    BALL_FRAME,
    CAMERA_FRAMES,
    HEAD_FRAME,
    Additions,
    load_additions,
    scene_urdf,
    servo_robot,
)
from kinlearn.learning.types import FloatArray
from kinlearn.robots import Robot
from kinlearn.systems.actuation import CommandIntegrator, add_gravity_feedforward

PROBE_BALL = "probe_ball"


@dataclass
class ScenePieces:
    """Handles to the systems :func:`add_scene` put into a builder.

    Attributes:
        plant: the MultibodyPlant.
        scene_graph: its SceneGraph.
        cameras: the head cameras (None if disabled).
        integrator: the command integrator (its ``dq`` input is still free).
        robot: the servoing chain (joints, limits, default posture; ball in the head frame).
        additions: ball and camera description.
        config: the scene configuration.
        q_index: index in the plant's q of each chain joint, in chain order.

    """

    plant: MultibodyPlant
    scene_graph: SceneGraph
    cameras: HeadCameras | None
    integrator: CommandIntegrator
    robot: Robot
    additions: Additions
    config: SceneConfig
    q_index: FloatArray = field(default_factory=lambda: np.zeros(0, dtype=int))

    # --- context helpers ------------------------------------------------------------------------
    def positions(self, root_context: Context) -> FloatArray:
        """Measured chain joint angles [rad], chain order."""
        ctx = self.plant.GetMyContextFromRoot(root_context)
        return self.plant.GetPositions(ctx)[self.q_index].copy()

    def set_posture(self, root_context: Context, q: FloatArray) -> None:
        """Teleport: joints to q [rad] at rest, and the integrator's desired posture to q."""
        q = self.robot.clip(np.asarray(q, dtype=float))
        ctx = self.plant.GetMyContextFromRoot(root_context)
        qa = self.plant.GetPositions(ctx)
        qa[self.q_index] = q
        self.plant.SetPositions(ctx, qa)
        self.plant.SetVelocities(ctx, np.zeros(self.plant.num_velocities()))
        self.integrator.set_posture(self.integrator.GetMyMutableContextFromRoot(root_context), q)

    def pose(self, root_context: Context, frame: str) -> RigidTransform:
        """World pose of a body (``head``, ``ball``, a camera link, ...)."""
        ctx = self.plant.GetMyContextFromRoot(root_context)
        return self.plant.EvalBodyPoseInWorld(ctx, self.plant.GetBodyByName(frame))

    def place_probe(self, root_context: Context, p_H: FloatArray) -> None:
        """Put the probe ball's centre at ``p_H`` [m] in the current head frame."""
        X_WH = self.pose(root_context, HEAD_FRAME)
        ctx = self.plant.GetMyContextFromRoot(root_context)
        body = self.plant.GetBodyByName(PROBE_BALL)
        self.plant.SetFreeBodyPose(ctx, body, RigidTransform(X_WH.multiply(np.asarray(p_H))))

    def ball_in_head(self, root_context: Context) -> FloatArray:
        """Drake's ball centre in the head frame [m] (ground truth)."""
        X_WH = self.pose(root_context, HEAD_FRAME)
        p_WB = self.pose(root_context, BALL_FRAME).translation()
        return X_WH.inverse().multiply(p_WB)


def _add_probe(plant: MultibodyPlant, add: Additions) -> None:
    from pydrake.geometry import Sphere
    from pydrake.multibody.tree import SpatialInertia, UnitInertia

    b = add.ball
    instance = plant.AddModelInstance(PROBE_BALL)
    body = plant.AddRigidBody(PROBE_BALL, instance, SpatialInertia(
        b.mass, np.zeros(3), UnitInertia.SolidSphere(b.radius)))
    plant.RegisterVisualGeometry(body, RigidTransform(), Sphere(b.radius), "probe_ball_visual",
                                 np.array(b.rgba))


def add_scene(builder: DiagramBuilder, config: SceneConfig | None = None, *,
              additions: Additions | None = None) -> ScenePieces:
    """Add plant, scene graph, actuation and (optionally) the cameras to ``builder``.

    The caller connects a joint-velocity command to ``pieces.integrator.dq_input``.
    """
    config = config or SceneConfig()
    add = additions or load_additions()
    robot = servo_robot(meshes=False, additions=add)
    urdf = scene_urdf(additions=add, meshes=True)
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=config.time_step)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    (model,) = Parser(plant).AddModels(str(urdf))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.root, model))
    gains = PdControllerGains(p=config.kp, d=config.kd)
    for name in robot.joints:
        joint = plant.GetJointByName(name, model)
        act = plant.AddJointActuator(f"{name}_motor", joint, config.effort_limit)
        act.set_controller_gains(gains)
    if config.probe_ball:
        _add_probe(plant, add)
    plant.Finalize()
    for name in (BALL_FRAME, HEAD_FRAME, *CAMERA_FRAMES):
        plant.GetBodyByName(name, model)  # fail early with Drake's message if missing
    q_index = np.array([plant.GetJointByName(n, model).position_start() for n in robot.joints])
    integrator = builder.AddSystem(CommandIntegrator(lower=robot.lower, upper=robot.upper,
                                                     dt=config.dt, q0=robot.default))
    integrator.set_name("command_integrator")
    builder.Connect(integrator.desired_state_output, plant.get_desired_state_input_port(model))
    if config.gravity_feedforward:
        add_gravity_feedforward(builder, plant)
    else:
        from pydrake.systems.primitives import ConstantVectorSource

        zero = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    cameras = add_head_cameras(builder, plant, scene_graph, add.cameras) if config.cameras \
        else None
    return ScenePieces(plant=plant, scene_graph=scene_graph, cameras=cameras,
                       integrator=integrator, robot=robot, additions=add, config=config,
                       q_index=q_index)


def build_scene(config: SceneConfig | None = None, *,
                additions: Additions | None = None) -> tuple[Diagram, ScenePieces]:
    """The scene alone: a diagram whose ``dq`` input port is the velocity command."""
    builder = DiagramBuilder()
    pieces = add_scene(builder, config, additions=additions)
    builder.ExportInput(pieces.integrator.dq_input, "dq")
    if pieces.cameras is not None:
        for side, cam in (("left", pieces.cameras.left), ("right", pieces.cameras.right)):
            builder.ExportOutput(cam.color_image_output_port(), f"{side}_color")
            builder.ExportOutput(cam.depth_image_32F_output_port(), f"{side}_depth")
    diagram = builder.Build()
    diagram.set_name("icub_scene")
    return diagram, pieces
