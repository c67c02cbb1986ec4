"""Drake systems between the velocity command and the PD-controlled actuators.

``CommandIntegrator`` integrates the commanded joint velocity into the desired posture the
plant's PD actuators track; :func:`add_gravity_feedforward` adds the gravity torque as
feedforward (the role the iCub's integral terms play on the real robot), so the PD tracks
without a sag.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import (
    BasicVector,
    Context,
    DiagramBuilder,
    DiscreteValues,
    LeafSystem,
)
from pydrake.systems.primitives import MatrixGain

from kinlearn.learning.types import FloatArray


class CommandIntegrator(LeafSystem):
    """Integrates a joint-velocity command into the PD actuators' desired state.

    Every ``dt`` seconds: q_d <- clip(q_d + dq dt, lower, upper), with dq sampled at that time.

    Input ports:
        dq: commanded joint velocity [rad/s], size n.

    Output ports:
        desired_state: [q_d; dq_d], size 2n (dq_d: the last command, as velocity feedforward).
        desired_position: q_d [rad], size n.

    Args:
        lower: lower joint limits [rad].
        upper: upper joint limits [rad].
        dt: control period [s].
        q0: initial desired posture [rad].

    """

    def __init__(self, *, lower: FloatArray, upper: FloatArray, dt: float,
                 q0: FloatArray) -> None:
        super().__init__()
        self._lo = np.asarray(lower, dtype=float)
        self._hi = np.asarray(upper, dtype=float)
        n = self._lo.shape[0]
        self.n = n
        self.dt = float(dt)
        self.dq_input = self.DeclareVectorInputPort("dq", n)
        q0 = np.clip(np.asarray(q0, dtype=float), self._lo, self._hi)
        self._state = self.DeclareDiscreteState(np.concatenate([q0, np.zeros(n)]))
        self.DeclarePeriodicDiscreteUpdateEvent(self.dt, 0.0, self._update)
        self.desired_state_output = self.DeclareStateOutputPort("desired_state", self._state)
        self.desired_position_output = self.DeclareVectorOutputPort(
            "desired_position", n, self._calc_position, {self.xd_ticket()})

    def _update(self, context: Context, discrete: DiscreteValues) -> None:
        x = context.get_discrete_state(self._state).get_value()
        dq = np.nan_to_num(self.dq_input.Eval(context), nan=0.0, posinf=0.0, neginf=0.0)
        q = np.clip(x[: self.n] + dq * self.dt, self._lo, self._hi)
        discrete.get_mutable_vector(self._state).SetFromVector(np.concatenate([q, dq]))

    def _calc_position(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._state).get_value()[: self.n])

    def set_posture(self, context: Context, q: FloatArray) -> None:
        """Set q_d (and a zero velocity command) in this system's context."""
        q = np.clip(np.asarray(q, dtype=float), self._lo, self._hi)
        context.get_mutable_discrete_state(self._state).SetFromVector(
            np.concatenate([q, np.zeros(self.n)]))


def add_gravity_feedforward(builder: DiagramBuilder, plant: MultibodyPlant) -> None:
    """Feed u = B^+ (-tau_g(q)) into the plant's actuation input (Drake's C++ InverseDynamics).

    Args:
        builder: the builder holding the finalized plant.
        plant: the plant; every actuator's joint is a chain joint.
    """
    grav = builder.AddSystem(InverseDynamics(plant, InverseDynamics.InverseDynamicsMode
                                             .kGravityCompensation))
    grav.set_name("gravity_compensation")
    to_actuators = builder.AddSystem(MatrixGain(np.linalg.pinv(plant.MakeActuationMatrix())))
    to_actuators.set_name("gravity_feedforward")
    builder.Connect(plant.get_state_output_port(), grav.get_input_port_estimated_state())
    builder.Connect(grav.get_output_port_generalized_force(), to_actuators.get_input_port())
    builder.Connect(to_actuators.get_output_port(), plant.get_actuation_input_port())
