"""The conversion as stage jobs: :class:`Conversion` (issue 19).

:func:`monaca.convert` runs every stage at once. A host that lets the artist correct a step
before the next (the paper's interface, §6 (B)–(E)) runs a prefix of the stages, reads
:attr:`Conversion.analysis`, changes that stage's input (key poses, a camera or a cut plan, contact spans)
and resumes; each stage keeps its results while the settings it reads are unchanged, so only
the changed stage and those after it run again. ``Conversion(m, s).run()`` gives exactly
``convert(m, s)``.
"""

from __future__ import annotations

import json
from typing import Any, List, Mapping, Optional, Sequence, Tuple, Union

from . import _core
from ._core import Analysis, Motion
from .errors import SettingsError
from .pipeline import ConversionResult, Settings, _result
from .schedule import Schedule
from .view import CutPlan, CutSettings, ViewSettings, _plan

#: Contact spans per foot (left, right): inclusive ``(first, last)`` working-rate frames.
ContactSpans = Sequence[Sequence[Tuple[int, int]]]


def _settings(settings: Union[Settings, Mapping[str, Any], None]) -> Settings:
    if isinstance(settings, Settings):
        return settings
    return Settings(settings)


class Conversion:
    """One conversion of ``motion``, run stage by stage.

    Stages, in order (:meth:`stage_names`): ``analysis`` (working rate, FK, H, roles, capture
    defects), ``contacts``, ``keyposes``, ``cuts`` (cameras, cuts, 2D projection),
    ``inbetweens`` (with the fast-motion techniques), ``timing``, ``pose_edit``, ``output``.

    The motion is not copied; this object keeps it alive. :attr:`analysis` refers into the
    conversion: while it (or an array or item taken from it) is referenced, a call that would
    run a stage again or discard one raises :class:`monaca.MonacaError` instead of changing
    what the arrays show; copy what you need first (``numpy.array(a.speed)``).

    Raises (constructor):
        SettingsError: a setting outside its range (named), or ``threads`` outside [0, 256].
        InputError: a motion of fewer than two frames.
    """

    def __init__(self, motion: Motion, settings: Union[Settings, Mapping[str, Any], None] = None, *,
                 source_path: str = "", threads: int = 0) -> None:
        self._core = _core.Conversion(motion, _settings(settings).to_json(), str(source_path), int(threads))

    @staticmethod
    def stage_names() -> List[str]:
        """The stage names in run order."""
        return list(_core.Conversion.stage_names())

    def run(self) -> None:
        """Runs every stage not yet run (or whose settings changed)."""
        self._core.run()

    def run_until(self, stage: str) -> None:
        """Runs the stages up to and including ``stage``.

        Raises:
            SettingsError: an unknown stage name (setting ``"stage"``).
        """
        self._core.run_until(str(stage))

    def next_stage(self) -> str:
        """The next stage to run; ``""`` once every stage has run."""
        return self._core.next_stage()

    def has_run(self, stage: str) -> bool:
        """Whether ``stage``'s results (and every earlier stage's) are current."""
        return self._core.has_run(str(stage))

    def run_count(self, stage: str) -> int:
        """How many times ``stage`` actually ran (a cached stage is not counted again)."""
        return self._core.run_count(str(stage))

    def discard(self, stage: str) -> None:
        """Discards ``stage``'s results and every later stage's; they run on the next run."""
        self._core.discard(str(stage))

    @property
    def settings(self) -> Settings:
        """Every setting as the conversion holds it (with the inputs set below)."""
        return Settings(json.loads(self._core.settings_json))

    def set_settings(self, settings: Union[Settings, Mapping[str, Any], None]) -> None:
        """Replaces every setting; the next run re-runs the stages whose settings changed."""
        self._core.set_settings(_settings(settings).to_json())

    def set_keyposes(self, frames: Sequence[int]) -> None:
        """The user's key poses (working-rate frames, ``keyposes.frames``) from ``keyposes``
        on; empty = the automatic ones again.

        Raises:
            SettingsError (``"keyposes.frames"``): not strictly increasing, outside the clip,
                or (once ``analysis`` ran) on the excluded T-pose frame or a seam.
        """
        self._core.set_keyposes([int(f) for f in frames])

    def set_camera(self, camera: Optional[Mapping[str, Any]]) -> None:
        """The user's camera (as the ``camera`` setting: position, target, up, fov_deg,
        orthographic, ortho_scale) for every cut, from ``cuts`` on; None = the automatic
        views and cuts again.

        Raises:
            SettingsError (``"camera..."``): an unknown field or a camera that cannot project.
        """
        self._core.set_camera(json.dumps(None if camera is None else _plain(camera)))

    def set_cut_plan(self, plan: Sequence[Tuple[int, Mapping[str, Any]]]) -> None:
        """The host's own cuts (``cuts.plan``, paper §6 (D)), from ``cuts`` on: ``(first_frame,
        camera)`` pairs, frames at the working rate and increasing, each camera as the
        ``camera`` setting (or a :class:`monaca.view.Camera`). Each camera is used as is from
        the key pose nearest its frame to the next cut's; the first also shows the frames
        before. An empty plan gives the automatic views and cuts again.

        Raises:
            SettingsError (``"cuts.plan[i]..."``): frames not increasing, a camera that cannot
            project, a plan beside a ``camera``; when ``cuts`` runs, two cuts nearest the same
            key pose or a cut nearest the clip's last one.
        """
        cuts = [{"first_frame": int(f), "camera": _plain(cam.to_dict() if hasattr(cam, "to_dict") else cam)}
                for f, cam in plan]
        self._core.set_cut_plan(json.dumps(cuts))

    def set_contact_spans(self, spans: Optional[ContactSpans]) -> None:
        """The user's foot contact spans (left, right), from ``contacts`` on; None = the
        detected spans again.

        Raises:
            SettingsError (``"contacts.spans"``): a span with first > last or outside the clip.
        """
        if spans is None:
            self._core.set_contact_spans(None)
            return
        feet = [[(int(a), int(b)) for a, b in foot] for foot in spans]
        if len(feet) != 2:
            raise SettingsError(f"contacts.spans: expected two feet (left, right), got {len(feet)}",
                                "contacts.spans")
        self._core.set_contact_spans((feet[0], feet[1]))

    @property
    def threads(self) -> int:
        return self._core.threads

    def set_threads(self, threads: int) -> None:
        """Threads for the stages whose items are independent; not an input (results do not
        depend on it)."""
        self._core.set_threads(int(threads))

    @property
    def analysis(self) -> Analysis:
        """The stages' results so far (later fields empty), a read-only :class:`monaca.Analysis`
        referring into this conversion."""
        return self._core.analysis

    @property
    def cut_plan(self) -> CutPlan:
        """The cuts and cameras on the source frames (as :func:`monaca.view.plan_cuts` gives
        them), once ``cuts`` has run (no cuts before)."""
        s = self.settings.to_dict()
        cuts = CutSettings(**{k: s["cuts"][k] for k in CutSettings.field_names()})  # not the host's plan
        return _plan(self._core.cut_plan(), cuts, ViewSettings(**s["view"]))

    @property
    def schedule(self) -> Schedule:
        """The schedule as far as the stages run so far fill it; complete after ``output``."""
        return self._core.schedule  # type: ignore[no-any-return]

    def result(self) -> ConversionResult:
        """The whole result, as :func:`monaca.convert` returns it (a copy: the conversion
        keeps its results for the next change and run).

        Raises:
            SettingsError (``"stage"``): a stage has not run.
        """
        return _result(self._core.result())

    def take_result(self) -> ConversionResult:
        """As :meth:`result` without the copy: the results move out, and every stage runs
        again on the next run."""
        return _result(self._core.take_result())


def _plain(value: Any) -> Any:
    """A camera dict as JSON values (numpy arrays and numbers become lists and floats)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


__all__ = ["Conversion", "ContactSpans"]
