"""The schedule: which source pose is drawn at which output frame, for how long (spec §6).

A :class:`Schedule` is what a conversion hands to a host: key poses, per-interval choices,
the drawings tiling the output timeline, and the cuts with their cameras. It mirrors the
schedule file (``"format": "monaca.schedule", "version": 1``) field for field; the file is
parsed and validated by the C++ core, so Python and C++ accept exactly the same files.

Frame numbers: ``source_frame`` and every frame in ``keyposes``/``intervals`` count at the
working rate ``source.fps`` (120 by default); ``out_frame`` counts at ``fps_out``.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Tuple

from . import _core

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

#: Settings of the koma timing that lays the drawings on the output frames (``timing.*``):
#: a class of the core whose fields are the settings table's rows, as
#: ``monaca.KeyposeSettings``.
TimingSettings = _core.TimingSettings


@dataclass(frozen=True)
class Drawing:
    source_frame: int
    out_frame: int
    hold: int
    role: str  # "key" | "inbetween" | "obake"
    interval: int
    cut: int

    @property
    def out_end(self) -> int:
        """One past the last output frame showing this drawing."""
        return self.out_frame + self.hold


@dataclass(frozen=True)
class Interval:
    start: int
    end: int
    koma: int
    inbetweens: Tuple[int, ...]
    fast: bool
    omitted: Optional[Tuple[int, int]]
    obake: Tuple[int, ...]
    spacing: str
    curve: str = "natural_cubic"
    hold: str = "start"
    count_capped: bool = False
    #: In-betweens asked for (fixed or the automatic count's choice) and why fewer were
    #: placed: "none", "fewer", "budget" or "free_allocation" (spec §3.5 relaxation).
    requested: int = 0
    relaxation: str = "none"


@dataclass(frozen=True)
class CutCamera:
    position: Tuple[float, float, float]
    target: Tuple[float, float, float]
    up: Tuple[float, float, float]
    fov_deg: float
    orthographic: bool = False
    ortho_scale: float = 1.0


@dataclass(frozen=True)
class Cut:
    out_start: int
    out_end: int
    camera: CutCamera


@dataclass(frozen=True)
class Source:
    path: str
    fps: float
    num_frames: int
    height: float
    file_fps: float
    file_frames: int
    first_frame: int = 0


def _cut_camera(d: Mapping[str, Any]) -> CutCamera:
    camera: Dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items()}
    return CutCamera(**camera)


@dataclass(frozen=True)
class ScheduleDefect:
    """A capture defect the conversion found (spec §6 ``defects``): ``kind`` "spike",
    "seam", "tpose" or "frozen"; ``frames`` ``(first, last)`` at the working rate (a
    spike's repaired frames, a seam's two anchors: the last frame of one take and the first
    of the next, an excluded frame, a frozen span); ``action`` "repaired", "split",
    "excluded" or "held"."""

    kind: str
    frames: Tuple[int, int]
    action: str


@dataclass(frozen=True)
class Schedule:
    source: Source
    fps_out: float
    method: str
    keyposes: Tuple[int, ...]
    intervals: Tuple[Interval, ...]
    drawings: Tuple[Drawing, ...]
    cuts: Tuple[Cut, ...]
    settings: Dict[str, Any] = field(default_factory=dict)
    notices: Tuple[str, ...] = ()
    #: Per key pose: "valley", "extreme", "fixed" or "contact" (spec §6; empty in older files).
    keyposes_kind: Tuple[str, ...] = ()
    #: The takes the clip was converted as, ``(first, last)`` (one for a clip without seams).
    takes: Tuple[Tuple[int, int], ...] = ()
    defects: Tuple[ScheduleDefect, ...] = ()

    @property
    def num_out_frames(self) -> int:
        return self.drawings[-1].out_end if self.drawings else 0

    def drawing_at(self, out_frame: int) -> Drawing:
        """The drawing shown at an output frame."""
        import bisect

        starts = [d.out_frame for d in self.drawings]
        i = bisect.bisect_right(starts, out_frame) - 1
        if i < 0 or out_frame >= self.num_out_frames:
            raise IndexError(f"output frame {out_frame} is outside 0..{self.num_out_frames - 1}")
        return self.drawings[i]

    def source_frames(self) -> List[int]:
        """The source frame shown at every output frame."""
        out: List[int] = []
        for d in self.drawings:
            out.extend([d.source_frame] * d.hold)
        return out

    # --- the file -------------------------------------------------------------------------
    def to_dict(self) -> Dict[str, Any]:
        # Field by field rather than dataclasses.asdict, whose recursive deep copy took 0.2 s
        # of the 0.33 s to write the 22,000 drawings of an hour's schedule.
        def fields_of(obj: DataclassInstance) -> Dict[str, Any]:
            return {f: getattr(obj, f) for f in obj.__dataclass_fields__}

        intervals = []
        for iv in self.intervals:
            d = fields_of(iv)
            d["inbetweens"] = list(iv.inbetweens)
            d["obake"] = list(iv.obake)
            d["omitted"] = list(iv.omitted) if iv.omitted is not None else None
            intervals.append(d)
        names = tuple(Drawing.__dataclass_fields__)
        return {
            "format": "monaca.schedule",
            "version": 1,
            "source": fields_of(self.source),
            "fps_out": self.fps_out,
            "method": self.method,
            "keyposes": list(self.keyposes),
            "keyposes_kind": list(self.keyposes_kind),
            "takes": [list(t) for t in self.takes],
            "defects": [{"kind": d.kind, "frames": list(d.frames), "action": d.action} for d in self.defects],
            "intervals": intervals,
            "drawings": [dict(zip(names, (getattr(dr, n) for n in names))) for dr in self.drawings],
            "cuts": [{"out_start": c.out_start, "out_end": c.out_end,
                      "camera": {k: (list(v) if isinstance(v, tuple) else v) for k, v in fields_of(c.camera).items()}}
                     for c in self.cuts],
            "settings": copy.deepcopy(self.settings),
            "notices": list(self.notices),
        }

    def to_json(self) -> str:
        """The schedule file's text, in the core's canonical layout (validated)."""
        # A schedule read from canonical text writes that text again, unless its one mutable
        # part (the settings dict) has changed since: an hour's schedule is 5 MB.
        cached = self.__dict__.get("_canonical")
        if cached is not None and cached[1] == self.settings:
            return str(cached[0])
        return _core.normalize_schedule(json.dumps(self.to_dict()), "<schedule>")

    @classmethod
    def from_json(cls, text: str, source_name: str = "<string>") -> "Schedule":
        """Parses and validates schedule JSON (raises ParseError naming the field and line)."""
        return cls._from_canonical(_core.normalize_schedule(text, source_name))

    @classmethod
    def _from_canonical(cls, text: str) -> "Schedule":
        # `text` is the core's canonical, validated layout (normalize_schedule or convert).
        sch = cls._from_dict(json.loads(text))
        object.__setattr__(sch, "_canonical", (text, copy.deepcopy(sch.settings)))
        return sch

    @classmethod
    def _from_dict(cls, d: Dict[str, Any]) -> "Schedule":
        return cls(
            source=Source(**d["source"]),
            fps_out=d["fps_out"],
            method=d["method"],
            keyposes=tuple(d["keyposes"]),
            intervals=tuple(
                Interval(**{**iv, "inbetweens": tuple(iv["inbetweens"]), "obake": tuple(iv["obake"]),
                            "omitted": tuple(iv["omitted"]) if iv["omitted"] is not None else None})
                for iv in d["intervals"]
            ),
            drawings=tuple(Drawing(**dr) for dr in d["drawings"]),
            cuts=tuple(
                Cut(c["out_start"], c["out_end"],
                    _cut_camera(c["camera"]))
                for c in d["cuts"]
            ),
            settings=d.get("settings", {}),
            notices=tuple(d.get("notices", ())),
            keyposes_kind=tuple(d.get("keyposes_kind", ())),
            takes=tuple(tuple(t) for t in d.get("takes", ())),
            defects=tuple(ScheduleDefect(x["kind"], tuple(x["frames"]), x["action"]) for x in d.get("defects", ())),
        )


def read_schedule(path: "os.PathLike[str] | str") -> Schedule:
    """Reads and validates a schedule file."""
    return Schedule._from_dict(json.loads(_core.read_schedule_text(os.fspath(path))))


def write_schedule(schedule: Schedule, path: "os.PathLike[str] | str") -> None:
    """Writes the schedule file atomically (temporary file, then rename)."""
    _core.write_file_text_atomic(os.fspath(path), schedule.to_json())


def schedule_id(schedule: Schedule) -> str:
    """The schedule's id: the SHA-256 (64 hex digits) of its file text, the bytes
    :func:`write_schedule` writes (``sha256sum walk.json`` prints it). glTF extras and USD
    attributes carry it to name the schedule they were made from."""
    return _core.schedule_id(schedule.to_json())


__all__ = ["Schedule", "TimingSettings", "Drawing", "Interval", "Cut", "CutCamera", "Source", "ScheduleDefect", "read_schedule",
           "write_schedule", "schedule_id"]
