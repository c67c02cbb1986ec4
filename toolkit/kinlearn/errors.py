"""The exception hierarchy: every kinlearn error derives from :class:`KinlearnError`."""

from __future__ import annotations


class KinlearnError(Exception):
    """Root of every error kinlearn raises on purpose."""


class ConfigError(KinlearnError, ValueError):
    """A scenario, parameter or command-line value is malformed.

    Attributes:
        source: file or origin of the value (``"<command line>"`` if none).
        field: dotted key of the offending field.
        value: the value that was given.
        expected: what would have been accepted.
    """

    def __init__(self, message: str, *, source: str = "", field: str = "",
                 value: object = None, expected: str = "") -> None:
        super().__init__(message)
        self.source = source
        self.field = field
        self.value = value
        self.expected = expected


class UnknownNameError(KinlearnError, KeyError):
    """A robot, learner, scenario or solver name is not known."""

    def __str__(self) -> str:  # KeyError quotes its message otherwise
        return str(self.args[0])


class PluginLoadError(KinlearnError):
    """A learner plugin could not be imported or is malformed."""


class PluginError(KinlearnError, ValueError):
    """A plugin's learner broke the plugin API at run time (e.g. a Jacobian of the wrong shape)."""


class SampleError(KinlearnError, ValueError):
    """A sample was refused before it reached a model (which is left unchanged)."""


class ShapeError(KinlearnError, ValueError):
    """An array handed to the plugin API has another size than the spec asks for.

    For instance the ``q`` of a Jacobian query with another number of entries than the
    learner's joints. A ``ValueError``, so that ``except ValueError`` keeps catching it.
    """


class ModelFileError(KinlearnError, ValueError):
    """A saved model file is corrupt, truncated or not a kinlearn model."""


class NotWithinLimitsError(KinlearnError, ValueError):
    """A joint configuration lies outside the joint limits.

    Attributes:
        joint: joint name.
        value: offending value [rad].
        lower: lower limit [rad].
        upper: upper limit [rad].
        note: optional: why this configuration is refused where it is (appended in brackets).
    """

    def __init__(self, joint: str, value: float, lower: float, upper: float,
                 note: str = "") -> None:
        super().__init__(
            f"joint {joint!r} = {value:.6g} rad is outside its limits [{lower:.6g}, {upper:.6g}]"
            + (f" ({note})" if note else "")
        )
        self.joint = joint
        self.value = value
        self.lower = lower
        self.upper = upper
