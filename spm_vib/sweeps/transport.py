"""How a sweep's robot travels to a worker process (a local pool's or a cluster's).

A worker must evaluate exactly what this process would. Its targets travel as plain numbers
(:class:`~spm_vib.mechanism.assembly.CheckedTargets`: every target is checked once, in the
sweep's process, and one that fails is recorded there with its reason, so nothing of a user's
own classes is ever sent). The robot travels as a :class:`RobotDescription`, its spec pickled
and its URDF text, which a worker builds into the robot once and reuses for every later task.

Why the robot's Pinocchio model is checked rather than copied. The description is the robot,
and a worker builds it from the description; so the robot in the sweep's process must be what
its description says, or the results would depend on where a chunk runs. A sweep could ensure
that by working from a private robot of its own, built from the description at submission; or
it can check the robot it is given (:func:`~spm_vib.description.mechanism.check_unedited`, about
0.1 ms) and refuse one whose model, spec or URDF was changed in place. The check is kept:

- a private copy costs a robot's build (and its home assembly and tables) in every process
  for every robot swept, where the check costs a digest; a design sweep, which builds one
  robot per value and sweeps it once, would build each twice;
- a private copy would silently ignore an edit to ``mechanism.model``, which the one-pose
  functions (:func:`~spm_vib.vibration.model.vibration_model`) read: a sweep and a single call
  on the same robot would then disagree without a word. The check says so, and what to
  change instead (the spec or the URDF, from which a robot is rebuilt).

The model itself is never sent (it is not part of the description), so no worker ever holds a
model a user can change.
"""

from __future__ import annotations

import hashlib
import pickle
from dataclasses import dataclass

from ..description.mechanism import Mechanism
from ..mechanism.assembly import home_configuration

__all__ = ["RobotDescription"]

#: Robots this process built from descriptions, or swept itself, by their description's
#: :attr:`RobotDescription.key`: a worker that receives the same robot with every task builds it
#: once, and one forked after a sweep started takes the sweep's robot, its tables built.
_KNOWN: dict[bytes, Mechanism] = {}
_KNOWN_MAX = 8


def _remember(key: bytes, mechanism: Mechanism) -> None:
    _KNOWN.pop(key, None)
    if len(_KNOWN) >= _KNOWN_MAX:
        _KNOWN.pop(next(iter(_KNOWN)))
    _KNOWN[key] = mechanism


@dataclass(frozen=True)
class RobotDescription:
    """A robot as text and bytes, which nothing can change: its spec (pickled), its URDF text
    and where the URDF came from (for messages), and :attr:`key`, a digest of both."""

    spec: bytes
    urdf_xml: str
    urdf_source: str
    key: bytes

    @classmethod
    def of(cls, mechanism: Mechanism) -> RobotDescription:
        """The description of ``mechanism`` (its spec and URDF as they are now: a sweep checks
        first that they are those it was built from). This process's sweeps, and the workers
        forked from it afterwards, take ``mechanism`` itself for it."""
        spec = pickle.dumps(mechanism.spec)
        urdf = mechanism.urdf_xml
        description = cls(spec, urdf, mechanism._urdf_source, hashlib.sha256(spec + urdf.encode()).digest())
        _remember(description.key, mechanism)
        return description

    def mechanism(self) -> Mechanism:
        """The robot: the one this process took this description of (or built from it) before,
        else built now, its home assembled as a sweep's robot's is (and remembered)."""
        mechanism = _KNOWN.get(self.key)
        if mechanism is None:
            mechanism = Mechanism(pickle.loads(self.spec), self.urdf_xml, self.urdf_source)
            home_configuration(mechanism)  # assembled once: every chunk's assembly starts from it
            _remember(self.key, mechanism)
        return mechanism
