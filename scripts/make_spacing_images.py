"""The in-between engine's pictures in docs/images (issue 15), from the built-in synthetic
clip only (never from ../shared/mocap, as scripts/make_readme_images.sh says why):

    .venv/bin/python scripts/make_spacing_images.py [--before OLD_SCHEDULE.json]

* spacing.png: the spacing chart (``monaca plot --kind spacing``) of key interval 1;
* inbetweens_before_after.png: the contact sheet of key intervals 0–2 as the greedy
  Algorithm 2 with its repair passes drew them (the schedule given by --before, written by
  the engine before issue 15: ``monaca convert --schedule`` at commit 118067c with the pose
  edits off), as the solver draws them now, and as even downsampling does. Without --before
  only spacing.png is made.

The conversions turn the pose edits off, so that every row shows the source poses its
schedule chose and the rows differ only in which frames were drawn.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import monaca
from monaca import plots

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "images"
PLAIN = dict(pose_edit__twist_omission=False, pose_edit__hand_pinning=False, pose_edit__foot_pinning=False)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", type=Path, help="the schedule the old engine wrote for the synthetic clip")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    clip = monaca.synthetic_clip()
    now = monaca.convert(clip, **PLAIN)
    plots.spacing_chart(now, OUT / "spacing.png", 1, size=(1000, 560))
    if args.before is None:
        return
    old = monaca.read_schedule(args.before)
    if tuple(old.keyposes) != tuple(now.schedule.keyposes):
        raise SystemExit(f"{args.before}: other key poses than today's conversion")
    before = dataclasses.replace(now, schedule=old,
                                 drawings=now.working.select_frames([d.source_frame for d in old.drawings],
                                                                    old.fps_out))
    ds = monaca.convert(clip, method="ds", **PLAIN)
    plots.contact_sheet([("before: greedy Algorithm 2 + repair", before), ("now: the solver", now),
                         ("even downsampling", ds)], OUT / "inbetweens_before_after.png", columns=24,
                        intervals=(0, 2))


if __name__ == "__main__":
    main()
