"""The schedule: which source pose is drawn at which output frame, for how long (spec §6).

A :class:`Schedule` is what a conversion hands to a host: key poses, per-interval choices,
the drawings tiling the output timeline, and the cuts with their cameras. It is the file
(``"format": "monaca.schedule", "version": 1``) field for field, and its classes are the
core's (``cpp/include/monaca/schedule.hpp``, bound read-only): the format is defined, parsed
and validated once, in C++, so Python and C++ accept exactly the same files.

Frame numbers: ``source_frame`` and every frame in ``keyposes``/``intervals`` count at the
working rate ``source.fps`` (120 by default); ``out_frame`` counts at ``fps_out``.

The parts (:class:`Drawing`, :class:`Interval`, :class:`Cut`, :class:`CutCamera`,
:class:`Source`, :class:`ScheduleDefect`) are values: read-only, equal and hashable by their
fields. A schedule's sequences are tuples made once per schedule. Its ``settings`` is a
plain dict: ``to_json`` writes it as edited.
"""

from __future__ import annotations

import os

from . import _core

Schedule = _core.Schedule
Drawing = _core.Drawing
Interval = _core.Interval
Cut = _core.Cut
CutCamera = _core.CutCamera
Source = _core.Source
ScheduleDefect = _core.ScheduleDefect

#: Settings of the koma timing that lays the drawings on the output frames (``timing.*``):
#: a class of the core whose fields are the settings table's rows, as
#: ``monaca.KeyposeSettings``.
TimingSettings = _core.TimingSettings


def read_schedule(path: "os.PathLike[str] | str") -> Schedule:
    """Reads and validates a schedule file (ParseError naming the file, line and field)."""
    return _core.read_schedule(os.fspath(path))


def write_schedule(schedule: Schedule, path: "os.PathLike[str] | str") -> None:
    """Writes the schedule file atomically (temporary file, then rename)."""
    _core.write_file_text_atomic(os.fspath(path), schedule.to_json())


def schedule_id(schedule: Schedule) -> str:
    """The schedule's id: the SHA-256 (64 hex digits) of its file text, the bytes
    :func:`write_schedule` writes (``sha256sum walk.json`` prints it). glTF extras and USD
    attributes carry it to name the schedule they were made from."""
    return _core.schedule_id(schedule.to_json())


__all__ = ["Schedule", "TimingSettings", "Drawing", "Interval", "Cut", "CutCamera", "Source", "ScheduleDefect",
           "read_schedule", "write_schedule", "schedule_id"]
