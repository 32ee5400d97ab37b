"""Pictures of a conversion for a person to look at (PNG, matplotlib with the Agg backend).

Every function takes a :class:`monaca.ConversionResult` (what :func:`monaca.convert`
returns), writes one PNG atomically (a temporary file, then a rename) at an exact pixel
size, and returns a small dict describing what it drew (``"size"``, the labels …), so a
test or a script can check the picture without reading pixels.

:func:`speed_graph`
    The picture the paper's interface shows while choosing key poses (§6 (C)): the speed
    distribution S (raw and low-passed) in H/s over the working frames, every candidate
    (a local minimum of the filtered speed) with its strength drawn as the valley depth
    above it, the chosen key poses, the fast key intervals, an excluded T-pose frame, and
    the foot contacts per foot as spans underneath (§6 (B)).
:func:`trajectory_plot`
    Figure 2 for one key interval: each main joint's 2D trajectory through the interval's
    camera (blue), the curve rebuilt through the chosen frames (orange, the interval's curve
    kind) with the chosen points, and the fastest frame k_h (a blue circle).
:func:`spacing_chart`
    The distance D per segment of one key interval (Algorithm 1) as bars, the fastest
    segment highlighted, beside each segment's share of the interval's time (what an even
    downsampling would give), and underneath the animator's timing chart: the key-to-key
    bar with a tick per in-between at its cumulative D — the tsume-wari read at a glance.
:func:`contact_sheet`
    Like the paper's Figures 4 and 6: the drawings of a clip in order as stick figures seen
    through their cut's camera, key poses framed, obake drawn as ghosts and marked, one row
    per method when comparing (columns aligned per key interval, so the keys line up).

The stick figure (:func:`stick_figure`) is shared with :mod:`monaca.preview`: the bones on
the paths from the hips to the head, wrists and ankles (plus one toe joint per foot), so a
100-joint rig draws as cleanly as a 20-joint one; left limbs blue, right limbs red.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple, Union, cast

import numpy as np

from ._typing import FloatArray, IntArray
from .errors import SettingsError

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    from ._core import InbetweenResult, Motion, RoleMap
    from .pipeline import ConversionResult
    from .schedule import Cut, CutCamera, Drawing, Schedule

PathLike = Union[str, "os.PathLike[str]"]
#: One result, results by label, or a sequence of results or (label, result) pairs.
Results = Union["ConversionResult", Mapping[str, "ConversionResult"],
                Iterable[Union["ConversionResult", Tuple[str, "ConversionResult"]]]]

#: Labels of the methods (``convert(method=...)``) in pictures and videos.
METHOD_LABELS: Dict[str, str] = {
    "monaca": "MoNACA",
    "ds": "DS (even downsampling)",
    "morishima": "Morishima et al.",
    "roberts": "Roberts et al.",
}

#: Colours (RGB 0-255) of the stick figure: centre (torso, head), left limbs, right limbs.
SIDE_COLOURS: Tuple[Tuple[int, int, int], ...] = ((40, 40, 48), (32, 96, 200), (210, 60, 40))
#: Colour of obake (ghost) drawings.
GHOST_COLOUR: Tuple[int, int, int] = (120, 90, 200)
#: Colour that frames key poses.
KEY_COLOUR: Tuple[int, int, int] = (230, 150, 0)
#: Extreme keys (issue 20) in the contact sheet and the speed graph.
EXTREME_COLOUR_RGB: Tuple[int, int, int] = (200, 0, 120)
EXTREME_COLOUR = "#c80078"

#: The main joints of Figure 2 (the pose-triangle joints of spec §3.2).
MAIN_ROLES: Tuple[str, ...] = (
    "head", "hips", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
    "left_knee", "right_knee", "left_ankle", "right_ankle",
)


# --- shared geometry ----------------------------------------------------------------------


@dataclass(frozen=True)
class StickFigure:
    """The bones drawn for a skeleton.

    Attributes:
        joints: the drawn joints (indices into the skeleton).
        bones: ``(B, 2)`` (child, parent) joint indices.
        sides: ``(B,)`` 0 = centre, 1 = left, 2 = right (index into :data:`SIDE_COLOURS`).
        joint_sides: ``(len(joints),)`` the same for the joints.
        head, neck: the head joint and its parent (the head circle sits beyond the head
            joint, along neck → head).
        hips: the hips joint.
    """

    joints: IntArray
    bones: IntArray
    sides: IntArray
    joint_sides: IntArray
    head: int
    neck: int
    hips: int


def stick_figure(motion: Motion, roles: Optional[RoleMap] = None) -> StickFigure:
    """The stick figure of ``motion``'s skeleton (``roles``: a :class:`monaca.RoleMap`,
    detected when None). Raises RoleError when roles cannot be detected."""
    import monaca

    if roles is None:
        roles = monaca.detect_roles(motion)
    parents = list(motion.parents)
    positions = motion.world_positions()[0]
    hips = int(roles["hips"])

    def chain(joint: int) -> List[int]:
        out = [joint]
        while out[-1] != hips and parents[out[-1]] >= 0:
            out.append(parents[out[-1]])
        return out if out[-1] == hips else [joint]

    keep = {hips}
    ends = [int(roles[r]) for r in ("head", "left_wrist", "right_wrist", "left_ankle", "right_ankle")]
    for end in ends:
        keep.update(chain(end))
    children: Dict[int, List[int]] = {}
    for j, p in enumerate(parents):
        children.setdefault(p, []).append(j)
    for ankle in (int(roles["left_ankle"]), int(roles["right_ankle"])):
        kids = children.get(ankle, [])
        if kids:  # the toe: the child farthest from the ankle
            toe = max(kids, key=lambda k: float(np.linalg.norm(positions[k] - positions[ankle])))
            keep.add(toe)

    def subtree(root: int) -> Set[int]:
        out: Set[int] = set()
        todo = [root]
        while todo:
            j = todo.pop()
            out.add(j)
            todo.extend(children.get(j, []))
        return out

    left = subtree(int(roles["left_shoulder"])) | subtree(int(roles["left_thigh"]))
    right = subtree(int(roles["right_shoulder"])) | subtree(int(roles["right_thigh"]))

    def side(j: int) -> int:
        return 1 if j in left else (2 if j in right else 0)

    joints = np.array(sorted(keep), dtype=np.int64)
    bones = np.array([(j, parents[j]) for j in joints if j != hips and parents[j] in keep],
                     dtype=np.int64).reshape(-1, 2)
    head = int(roles["head"])
    return StickFigure(
        joints=joints,
        bones=bones,
        sides=np.array([side(int(c)) for c, _ in bones], dtype=np.int64),
        joint_sides=np.array([side(int(j)) for j in joints], dtype=np.int64),
        head=head,
        neck=int(parents[head]) if parents[head] >= 0 else head,
        hips=hips,
    )


def floor_height(motion: Motion) -> float:
    """The floor's Y: the 1st percentile over frames of the lowest joint (robust to a stray
    frame; a jump lifts the lowest joint, the floor stays)."""
    lows = motion.world_positions()[:, :, 1].min(axis=1)
    return float(np.percentile(lows, 1.0))


def camera_dict(camera: Union[CutCamera, Mapping[str, Any]]) -> Dict[str, Any]:
    """A schedule's :class:`~monaca.schedule.CutCamera` (or a mapping) as the dict that
    :func:`monaca.view.project` takes."""
    if not isinstance(camera, Mapping):
        return camera.to_dict()
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in camera.items()}


def view_half_extent(camera: Union[CutCamera, Mapping[str, Any]], height: float) -> float:
    """Half the camera's view across the frame's shorter side on the plane through its
    target, in units of H (the units of :func:`monaca.view.project`)."""
    c = camera_dict(camera)
    if c.get("orthographic"):
        return 0.5 * float(c.get("ortho_scale", 1.0)) / height
    dist = float(np.linalg.norm(np.subtract(c["target"], c["position"])))
    return dist * float(np.tan(np.radians(float(c["fov_deg"])) / 2.0)) / height


def project_by_cut(positions: FloatArray, cut_of: IntArray, cuts: Sequence[Cut], height: float) -> FloatArray:
    """Projects poses ``(N, J, 3)``, pose i through ``cuts[cut_of[i]].camera``, to
    ``(N, J, 2)`` in units of H."""
    from .view import project

    out = np.zeros(positions.shape[:2] + (2,), dtype=np.float64)
    for c in np.unique(cut_of):
        sel = np.nonzero(cut_of == c)[0]
        out[sel] = project(np.ascontiguousarray(positions[sel]), camera_dict(cuts[int(c)].camera), height)
    return out


def floor_point_2d(camera: Union[CutCamera, Mapping[str, Any]], floor: float, height: float) -> FloatArray:
    """The 2D point (units of H) of the floor below the camera's target."""
    from .view import project

    c = camera_dict(camera)
    p = np.array(c["target"], dtype=np.float64)
    p[1] = floor
    return np.asarray(project(p.reshape(1, 1, 3), c, height)[0, 0], dtype=np.float64)


def ghost_source_frames(schedule: Schedule, drawing: Drawing, count: int = 4) -> List[int]:
    """For an obake drawing: source frames of afterimages spread over its interval's
    omitted span (the motion the ghost stands for, paper §5.3 (b)); [] otherwise."""
    if drawing.role != "obake":
        return []
    iv = schedule.intervals[drawing.interval]
    if iv.omitted is None:
        return []
    first, last = int(iv.omitted[0]), int(iv.omitted[1])
    return sorted({int(round(v)) for v in np.linspace(first, last, count + 2)[1:-1]})


def method_label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


# --- helpers ------------------------------------------------------------------------------


def _pyplot() -> ModuleType:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _check_size(size: Tuple[int, int]) -> Tuple[int, int]:
    w, h = int(size[0]), int(size[1])
    if w < 100 or h < 100 or w > 20000 or h > 20000:
        raise SettingsError(f"size: expected width and height in 100..20000 pixels, got {w}x{h}", "size")
    return w, h


def _save(fig: Figure, path: PathLike, dpi: float) -> Tuple[int, int]:
    """Writes the PNG atomically and returns its size in pixels."""
    plt = _pyplot()
    path = os.fspath(path)
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    tmp = path + ".tmp.png"
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        from PIL import Image

        with Image.open(tmp) as im:
            size = (int(im.size[0]), int(im.size[1]))
        os.replace(tmp, path)  # never a half-written file (spec §5)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)
    return size


def _rgb(c: Tuple[int, int, int], alpha: float = 1.0) -> Tuple[float, float, float, float]:
    return (c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha)


def _interval_index(result: ConversionResult, interval: Optional[int]) -> int:
    ivs = result.schedule.intervals
    if not ivs:
        raise SettingsError("interval: the conversion has no key interval", "interval")
    if interval is None:
        return default_interval(result)
    if not 0 <= interval < len(ivs):
        raise SettingsError(f"interval: expected 0..{len(ivs) - 1}, got {interval}", "interval")
    return int(interval)


def default_interval(result: ConversionResult) -> int:
    """The key interval the pictures show when none is named: the one with the most
    in-betweens among those whose fastest frame lies in an inner segment (so the spacing
    can shrink toward both keys, as in Figure 2), else the one with the most in-betweens."""
    ivs = result.schedule.intervals
    info = result.analysis.inbetweens

    def inner(i: int) -> bool:
        if i >= len(info):
            return False
        seg = int(info[i].fastest_segment)
        return 0 < seg < len(info[i].frames) - 2

    return max(range(len(ivs)), key=lambda i: (inner(i), len(ivs[i].inbetweens), -i))


def _clip_name(result: ConversionResult) -> str:
    path = result.schedule.source.path
    return os.path.basename(path) if path and not path.startswith("<") else "synthetic clip"


# --- speed graph --------------------------------------------------------------------------


def speed_graph(result: ConversionResult, path: PathLike, *, size: Tuple[int, int] = (1200, 520), title: str = "",
                dpi: float = 100.0) -> Dict[str, Any]:
    """The speed distribution with candidates, strengths, key poses and foot contacts.

    Returns ``{"size", "keyposes", "candidates", "selected", "extremes" (the extreme keys'
    frames), "contacts"}``.
    """
    plt = _pyplot()
    from matplotlib.patches import Patch
    from matplotlib.lines import Line2D

    w, h = _check_size(size)
    a = result.analysis
    s = result.schedule
    fps = float(s.source.fps)
    height = float(a.height)
    speed = np.asarray(a.speed, dtype=np.float64) / height
    filt = np.asarray(a.filtered_speed, dtype=np.float64) / height
    n = speed.size
    frames = np.arange(n)
    cands = a.candidates
    keys = [int(k) for k in a.keyposes]
    fixed = {int(k) for k in a.fixed_keyposes}
    kinds = list(a.keyposes_kind) or ["valley"] * len(keys)
    extreme_keys = [k for k, kind in zip(keys, kinds) if kind == "extreme"]
    first_usable = int(a.first_usable_frame)

    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    grid = fig.add_gridspec(2, 1, height_ratios=[5, 1], hspace=0.2, left=0.06, right=0.985,
                            top=0.86, bottom=0.17)
    ax = fig.add_subplot(grid[0])
    axc = fig.add_subplot(grid[1], sharex=ax)

    top = float(np.percentile(speed[first_usable:], 99.5)) * 1.15 if n > first_usable else 1.0
    top = max(top, float(filt.max()) * 1.1, 1e-6)
    for i, iv in enumerate(s.intervals):
        if iv.fast:
            ax.axvspan(iv.start, iv.end, color="#ffe2b8", lw=0, zorder=0)
        if iv.omitted is not None:
            ax.axvspan(iv.omitted[0], iv.omitted[1], color="#ffc680", lw=0, zorder=0.1)
    if first_usable > 0:
        ax.axvspan(0, first_usable, color="0.85", hatch="//", lw=0, zorder=0)
    ax.plot(frames, np.minimum(speed, top * 0.999), color="0.72", lw=0.8, zorder=1)
    ax.plot(frames, filt, color="#1f4e9c", lw=1.8, zorder=2)
    for k in keys:
        ax.axvline(k, color="#d62728", lw=1.2 if k not in fixed else 2.0,
                   ls="--" if k not in fixed else "-", alpha=0.85, zorder=1.5)
    sel_x: List[float] = []
    sel_y: List[float] = []
    off_x: List[float] = []
    off_y: List[float] = []
    for c in cands:
        k = int(c.frame)
        y = float(filt[k])
        depth = float(c.strength) / height
        ax.plot([k, k], [y, y + depth], color="#2ca02c" if c.selected else "0.6",
                lw=2.4 if c.selected else 1.2, alpha=0.8, solid_capstyle="butt", zorder=2.5)
        (sel_x if c.selected else off_x).append(k)
        (sel_y if c.selected else off_y).append(y)
    ax.scatter(off_x, off_y, s=22, facecolor="white", edgecolor="0.45", lw=1.0, zorder=3)
    ax.scatter(sel_x, sel_y, s=30, color="#2ca02c", edgecolor="black", lw=0.6, zorder=3)
    others = [k for k in keys if k not in set(extreme_keys)]
    ax.scatter(others, filt[others], s=46, marker="D", color="#d62728", edgecolor="black", lw=0.6, zorder=4)
    # Extreme keys (issue 20): a limb at full extension or a jump's top, usually inside a
    # speed hump rather than in a valley; a star, and "·x" after the key's name.
    ax.scatter(extreme_keys, filt[extreme_keys], s=150, marker="*", color=EXTREME_COLOUR, edgecolor="black",
               lw=0.6, zorder=4.5)
    for i, (k, kind) in enumerate(zip(keys, kinds)):
        ax.annotate(f"K{i}" + ("\u00b7x" if kind == "extreme" else ""), (k, top), xytext=(0, -2),
                    textcoords="offset points", ha="center", va="top", fontsize=7,
                    color=EXTREME_COLOUR if kind == "extreme" else "#d62728")
    ax.set_ylim(0, top)
    ax.set_xlim(-0.005 * n, 1.01 * (n - 1))
    ax.set_ylabel("speed S  [H / s]")
    ax.tick_params(labelbottom=False)
    ax.grid(axis="y", color="0.92")
    sec = ax.secondary_xaxis("top", functions=(lambda f: f / fps, lambda t: t * fps))
    sec.set_xlabel("time [s]", fontsize=8)
    sec.tick_params(labelsize=8)

    handles = [
        Line2D([], [], color="0.72", lw=0.8, label="S (raw)"),
        Line2D([], [], color="#1f4e9c", lw=1.8, label="S filtered"),
        Line2D([], [], marker="o", ls="", mfc="white", mec="0.45", label="candidate"),
        Line2D([], [], marker="o", ls="", color="#2ca02c", mec="black", label="selected candidate"),
        Line2D([], [], color="#2ca02c", lw=2.4, label="strength (valley depth)"),
        Line2D([], [], marker="D", color="#d62728", ls="--", mec="black", label="key pose"),
        Line2D([], [], marker="*", color=EXTREME_COLOUR, ls="", mec="black", ms=11, label="extreme key (·x)"),
        Patch(color="#ffe2b8", label="fast interval"),
        Patch(color="#ffc680", label="omitted span"),
    ]
    if first_usable > 0:
        handles.append(Patch(facecolor="0.85", hatch="//", label="excluded T-pose frame"))
    fig.legend(handles=handles, loc="lower center", fontsize=7.5, ncol=len(handles), frameon=False,
               bbox_to_anchor=(0.5, 0.0))

    contacts = a.contacts
    names = ["left foot", "right foot"][: len(contacts)] or ["feet"]
    for row, spans in enumerate(contacts):
        bars = [(int(f0), int(f1) - int(f0) + 1) for f0, f1 in spans]
        axc.broken_barh(bars, (row - 0.35, 0.7), color=["#3260c8", "#d23c28"][row % 2], alpha=0.8)
    axc.set_yticks(range(len(names)))
    axc.set_yticklabels(names, fontsize=8)
    axc.set_ylim(-0.6, max(len(names), 1) - 0.4)
    axc.invert_yaxis()
    axc.set_xlabel(f"frame (working rate, {fps:g} fps)")
    axc.set_title("foot contacts", fontsize=8, loc="left", pad=2)
    for k in keys:
        axc.axvline(k, color="#d62728", lw=0.8, ls="--", alpha=0.6)

    n_sel = sum(bool(c.selected) for c in cands)
    fig.suptitle(title or f"{_clip_name(result)}: speed distribution, {len(cands)} candidates, "
                 f"{len(keys)} key poses ({n_sel} automatic)", fontsize=11, y=0.985)
    size_px = _save(fig, path, dpi)
    return {"size": size_px, "keyposes": keys, "candidates": len(cands), "selected": n_sel,
            "extremes": extreme_keys, "contacts": [list(map(tuple, c)) for c in contacts]}


# --- Figure 2 -----------------------------------------------------------------------------


def _interval_frames(result: ConversionResult, i: int) -> Tuple[List[int], Optional[InbetweenResult]]:
    """The chosen source frames of interval i (keys and in-betweens) and its analysis."""
    iv = result.schedule.intervals[i]
    ibs = result.analysis.inbetweens
    info = ibs[i] if i < len(ibs) else None
    frames = sorted({iv.start, iv.end, *iv.inbetweens})
    return frames, info


def trajectory_plot(result: ConversionResult, path: PathLike, interval: Optional[int] = None, *,
                    size: Tuple[int, int] = (900, 800), joints: Optional[Sequence[str]] = None,
                    samples: int = 24, title: str = "", dpi: float = 100.0) -> Dict[str, Any]:
    """Figure 2 for one key interval (default: the one with the most in-betweens).

    ``joints``: role names to draw (default :data:`MAIN_ROLES`). The 2D coordinates are the
    analysis' projection through the interval's camera, in units of H (y up).

    Returns ``{"size", "interval", "frames", "fastest_frame", "joints"}`` (source frames).
    """
    from .curves import Curve

    plt = _pyplot()
    from matplotlib.lines import Line2D

    w, h = _check_size(size)
    i = _interval_index(result, interval)
    iv = result.schedule.intervals[i]
    frames, info = _interval_frames(result, i)
    roles = result.analysis.roles
    names = list(joints) if joints is not None else list(MAIN_ROLES)
    idx = []
    for r in names:
        try:
            idx.append(int(roles[r]))
        except Exception:
            raise SettingsError(f"joints: unknown role {r!r}", "joints") from None
    seg = result.interval_projection(i)
    local = np.array(frames) - iv.start
    kh_local = (int(info.fastest_frame) if info is not None
                else int(np.argmax(np.linalg.norm(np.diff(seg, axis=0), axis=2).mean(axis=1))) + 1)
    kh = iv.start + kh_local
    kind = iv.curve

    fig, ax = plt.subplots(figsize=(w / dpi, h / dpi), dpi=dpi)
    for j in idx:
        pts = seg[:, j, :]
        ax.plot(pts[:, 0], pts[:, 1], color="#1f77b4", lw=1.2, alpha=0.75, zorder=1)
        if len(local) >= 2:
            t = np.linspace(0.0, float(local[-1]), max(samples * (len(local) - 1), 2))
            curve = Curve(local.astype(np.float64), pts[local], kind)
            c = curve(t)
            ax.plot(c[:, 0], c[:, 1], color="#ff7f0e", lw=1.6, alpha=0.95, zorder=2)
        ax.scatter(pts[local[1:-1], 0], pts[local[1:-1], 1], s=22, color="#ff7f0e", edgecolor="#7a3a00",
                   lw=0.6, zorder=3)
        ax.scatter(pts[[0, -1], 0], pts[[0, -1], 1], s=44, marker="s", color="#ff7f0e", edgecolor="black",
                   lw=0.8, zorder=3)
        ax.scatter([pts[kh_local, 0]], [pts[kh_local, 1]], s=120, facecolor="none", edgecolor="#1f77b4",
                   lw=2.0, zorder=4)
        for o in iv.obake:
            ax.scatter([pts[o - iv.start, 0]], [pts[o - iv.start, 1]], s=60, marker="o", facecolor="white",
                       edgecolor=_rgb(GHOST_COLOUR), lw=1.5, zorder=4)
    for j, r in zip(idx, names):
        end = seg[-1, j]
        ax.annotate(r.replace("_", " "), end, xytext=(4, 4), textcoords="offset points", fontsize=7, color="0.3")
    # the stick figures of the two keys, faint, for orientation
    stick = stick_figure(result.working, roles)
    for f, alpha in ((0, 0.25), (-1, 0.25)):
        p = seg[f]
        for c, q in stick.bones:
            ax.plot([p[c, 0], p[q, 0]], [p[c, 1], p[q, 1]], color="0.5", lw=1.0, alpha=alpha, zorder=0)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [H] (camera right)")
    ax.set_ylabel("y [H] (up)")
    ax.grid(color="0.93")
    handles = [
        Line2D([], [], color="#1f77b4", lw=1.2, label="joint trajectory (capture)"),
        Line2D([], [], color="#ff7f0e", lw=1.6, label=f"curve through chosen frames ({kind})"),
        Line2D([], [], marker="o", ls="", color="#ff7f0e", mec="#7a3a00", label="in-between"),
        Line2D([], [], marker="s", ls="", color="#ff7f0e", mec="black", label="key pose"),
        Line2D([], [], marker="o", ls="", mfc="none", mec="#1f77b4", mew=2, ms=10, label=f"fastest frame k_h = {kh}"),
    ]
    if iv.obake:
        handles.append(Line2D([], [], marker="o", ls="", mfc="white", mec=_rgb(GHOST_COLOUR), label="obake"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=3, fontsize=8,
              frameon=False)
    flags = ""
    if info is not None:
        flags = f", C1 {'ok' if info.c1 else 'broken'}, C2 {'ok' if info.c2 else 'broken'}"
    ax.set_title(title or f"{_clip_name(result)}: interval {i} (frames {iv.start}-{iv.end}), "
                 f"{len(iv.inbetweens)} in-betweens, {iv.spacing}{' (fast)' if iv.fast else ''}{flags}",
                 fontsize=10)
    fig.tight_layout()
    size_px = _save(fig, path, dpi)
    return {"size": size_px, "interval": i, "frames": frames, "fastest_frame": kh, "joints": names}


# --- spacing chart ------------------------------------------------------------------------


def spacing_chart(result: ConversionResult, path: PathLike, interval: Optional[int] = None, *,
                  size: Tuple[int, int] = (1000, 600), title: str = "", dpi: float = 100.0) -> Dict[str, Any]:
    """D per segment of one key interval (default: the one with the most in-betweens).

    Bars: D (the interval's distances, summing to 1), the segment containing the fastest
    frame in orange; grey markers: each segment's share of the interval's frames (even in
    time, as downsampling spaces them). Below: the timing chart (ticks at cumulative D).
    When the analysis has no distances for the interval (``method`` other than monaca), D
    is measured on the chosen frames with :func:`monaca.partition.segment_distances`.

    The title says whether C1, C2 and Eq. (2)'s "not extreme" bound hold (the largest ratio
    of neighbouring segments' D against ``inbetweens.max_adjacent_ratio``).

    Returns ``{"size", "interval", "frames", "distances", "fastest_segment", "c1", "c2",
    "adjacent_ratio", "ratio_ok"}``.
    """
    plt = _pyplot()
    from matplotlib.lines import Line2D
    from .partition import adjacent_ratio
    from matplotlib.patches import Patch

    w, h = _check_size(size)
    i = _interval_index(result, interval)
    iv = result.schedule.intervals[i]
    frames, info = _interval_frames(result, i)
    local = [f - iv.start for f in frames]
    dist = [float(x) for x in info.distances] if info is not None else []
    if len(dist) != len(frames) - 1:
        from .partition import segment_distances, fastest_frame

        seg = np.ascontiguousarray(result.interval_projection(i))
        dist = list(segment_distances(seg, local, iv.curve))
        kh = int(fastest_frame(seg))
    else:
        kh = int(info.fastest_frame) if info is not None else 1
    d = np.asarray(dist, dtype=np.float64)
    m = d.size
    fast_seg = int(next((s for s in range(m) if local[s] < kh <= local[s + 1]), int(np.argmax(d)) if m else 0))
    c1 = bool(m == 0 or d[fast_seg] >= d.max() - 1e-12)
    c2 = bool(all(d[s] <= d[s + 1] + 1e-12 for s in range(fast_seg)) and
              all(d[s + 1] <= d[s] + 1e-12 for s in range(fast_seg, m - 1)))
    time_share = np.diff(local) / float(max(local[-1], 1))
    ratio = adjacent_ratio(d)
    settings = result.schedule.settings if isinstance(result.schedule.settings, dict) else {}
    bound = float(settings.get("inbetweens", {}).get("max_adjacent_ratio", 3.0))
    ratio_ok = ratio <= bound * (1 + 1e-9)

    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)
    grid = fig.add_gridspec(2, 1, height_ratios=[4, 1.1], hspace=0.45, left=0.08, right=0.98, top=0.9, bottom=0.1)
    ax = fig.add_subplot(grid[0])
    axt = fig.add_subplot(grid[1])
    x = np.arange(m)
    colours = ["#ff7f0e" if s == fast_seg else "#4c78a8" for s in range(m)]
    omitted = iv.omitted
    for s in range(m):
        if omitted is not None and frames[s] >= omitted[0] and frames[s + 1] <= omitted[1]:
            colours[s] = "#f2b701"
    ax.bar(x, d, color=colours, width=0.72, zorder=2)
    ax.plot(x, time_share, ls="", marker="_", ms=22, mew=2.2, color="0.35", zorder=3)
    if m:
        ax.axhline(1.0 / m, color="0.6", lw=0.8, ls=":", zorder=1)
    for s in range(m):
        ax.text(s, d[s], f"{d[s]:.2f}", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels([f"{frames[s]}-{frames[s + 1]}" for s in range(m)], rotation=45 if m > 8 else 0,
                       fontsize=7, ha="right" if m > 8 else "center")
    ax.set_xlabel("segment (source frames)", fontsize=8)
    ax.set_ylabel("D (share of the interval's distance)")
    ax.grid(axis="y", color="0.92", zorder=0)
    handles = [Patch(color="#4c78a8", label="D per segment"),
               Patch(color="#ff7f0e", label=f"segment with the fastest frame ({iv.start + kh})"),
               Line2D([], [], ls="", marker="_", ms=14, mew=2.2, color="0.35", label="share of time (even downsampling)"),
               Line2D([], [], color="0.6", ls=":", label="even D (kin-tou-wari)")]
    if omitted is not None:
        handles.append(Patch(color="#f2b701", label=f"omitted span {omitted[0]}-{omitted[1]}"))
    ax.legend(handles=handles, fontsize=7, loc="upper left", framealpha=0.9)

    # timing chart: key ... in-betweens at cumulative D ... key
    cum = np.concatenate([[0.0], np.cumsum(d)])
    axt.plot([0, 1], [0, 0], color="black", lw=1.5)
    for s, c in enumerate(cum):
        is_key = s in (0, m)
        axt.plot([c, c], [-0.5, 0.5] if is_key else [-0.3, 0.3], color="black", lw=2.0 if is_key else 1.2)
        if is_key:
            axt.scatter([c], [0.85], s=120, facecolor="white", edgecolor=_rgb(KEY_COLOUR), lw=2, zorder=3)
            axt.text(c, 0.85, "K", ha="center", va="center", fontsize=7, zorder=4)
        axt.text(c, -0.75, str(frames[s]), ha="center", va="top", fontsize=6)
    if m:
        axt.plot([cum[fast_seg], cum[fast_seg + 1]], [0, 0], color="#ff7f0e", lw=4, solid_capstyle="butt")
    axt.set_xlim(-0.03, 1.03)
    axt.set_ylim(-1.5, 1.3)
    axt.axis("off")
    axt.set_title("timing chart (ticks at cumulative D)", fontsize=8, loc="left")
    ax.set_title(title or f"{_clip_name(result)}: interval {i} (frames {iv.start}-{iv.end}), {m - 1} in-betweens, "
                 f"spacing {iv.spacing}, method {result.schedule.method}:\nC1 {'ok' if c1 else 'broken'}, "
                 f"C2 {'ok' if c2 else 'broken'}, neighbours within {bound:g}× "
                 f"{'ok' if ratio_ok else 'broken'} (largest {ratio:.2f}×)", fontsize=10)
    size_px = _save(fig, path, dpi)
    return {"size": size_px, "interval": i, "frames": frames, "distances": d.tolist(),
            "fastest_segment": fast_seg, "c1": c1, "c2": c2, "adjacent_ratio": float(ratio),
            "ratio_ok": bool(ratio_ok)}


# --- contact sheet ------------------------------------------------------------------------


def _as_rows(results: Results) -> List[Tuple[str, ConversionResult]]:
    if isinstance(results, Mapping):
        return [(str(k), v) for k, v in results.items()]
    if hasattr(results, "schedule"):
        return [(method_label(results.schedule.method), cast("ConversionResult", results))]
    rows: List[Tuple[str, ConversionResult]] = []
    for item in results:
        if isinstance(item, tuple):
            rows.append((str(item[0]), item[1]))
        else:
            rows.append((method_label(item.schedule.method), item))
    return rows


def contact_sheet(results: Results, path: PathLike, *, columns: int = 20, cell: Tuple[int, int] = (72, 112),
                  intervals: Optional[Tuple[int, int]] = None, title: str = "",
                  dpi: float = 100.0) -> Dict[str, Any]:
    """The drawings in order as stick figures, one row per method.

    Args:
        results: one ConversionResult, a list of them (labelled by method), a list of
            ``(label, result)`` or a mapping label -> result. Each row shows one result.
        path: the PNG.
        columns: cells per line before wrapping (each line then has one row per result).
        cell: a cell's size in pixels (width, height).
        intervals: ``(first, last)`` key intervals to show (inclusive); default all.

    Returns ``{"size", "rows" (labels), "columns", "lines", "cells" (per row: list of
    ``(line, column, source_frame, role)``)}``.
    """
    plt = _pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle, Circle

    rows = _as_rows(results)
    if not rows:
        raise SettingsError("results: nothing to draw", "results")
    if columns < 1:
        raise SettingsError(f"columns: expected at least 1, got {columns}", "columns")
    cw_px, ch_px = int(cell[0]), int(cell[1])
    if cw_px < 16 or ch_px < 24:
        raise SettingsError(f"cell: expected at least 16x24 pixels, got {cw_px}x{ch_px}", "cell")
    base = rows[0][1]
    stick = stick_figure(base.working, base.analysis.roles)
    floor = floor_height(base.working)

    # per row: drawings, 2D poses (units of H) relative to (hips x, floor y), ghosts
    n_iv = len(base.schedule.intervals)
    lo, hi = (0, n_iv - 1) if intervals is None else (int(intervals[0]), int(intervals[1]))
    if not (0 <= lo <= hi < n_iv):
        raise SettingsError(f"intervals: expected first <= last in 0..{n_iv - 1}, got {lo}..{hi}", "intervals")
    prepared = []
    for label, res in rows:
        s = res.schedule
        height = float(s.source.height)
        pos = res.drawings.world_positions()
        cut_of = np.array([d.cut for d in s.drawings], dtype=np.int64)
        p2 = project_by_cut(pos, cut_of, s.cuts, height)
        floors = np.array([floor_point_2d(c.camera, floor, height) for c in s.cuts])
        work = res.working.world_positions()
        items = []
        for k, d in enumerate(s.drawings):
            if not lo <= d.interval <= hi:
                continue
            ox = p2[k, stick.hips, 0]
            oy = floors[d.cut][1]
            ghosts = []
            gf = ghost_source_frames(s, d)
            if gf:
                g2 = project_by_cut(work[gf], np.full(len(gf), d.cut), s.cuts, height)
                ghosts = [g - np.array([ox, oy]) for g in g2]
            items.append((d, p2[k] - np.array([ox, oy]), ghosts))
        prepared.append((label, items))

    # columns aligned per key interval: interval i gets the most drawings any row has in it
    width_of: Dict[int, int] = {}
    for _, items in prepared:
        counts: Dict[int, int] = {}
        for d, _, _ in items:
            counts[d.interval] = counts.get(d.interval, 0) + 1
        for iv, c in counts.items():
            width_of[iv] = max(width_of.get(iv, 0), c)
    start_col, col = {}, 0
    for iv in sorted(width_of):
        start_col[iv] = col
        col += width_of[iv]
    total_cols = max(col, 1)
    ncols = min(columns, total_cols)
    nlines = -(-total_cols // ncols)
    nrows = len(prepared)

    # the cell's extent in H: from the poses' spread around the hips and above the floor
    allp = np.concatenate([p[stick.joints] for _, items in prepared for _, p, _ in items] or [np.zeros((1, 2))])
    half_w = float(np.clip(np.percentile(np.abs(allp[:, 0]), 99.5) * 1.08, 0.25, 1.2))
    top = float(np.clip(allp[:, 1].max() + 0.12, 0.6, 2.5))
    bottom = -0.22  # room for the caption
    cw = 2 * half_w
    chh = top - bottom
    # cells in data units: width cw, height chh; scale to pixels through cell=(cw_px, ch_px)
    px_per_h = min(cw_px / cw, ch_px / chh)
    cw, chh = cw_px / px_per_h, ch_px / px_per_h
    label_fs = 8.0
    longest = max(len(lab) for lab, _ in prepared)
    label_w = max(1.2 * cw, (longest * label_fs * 0.62 * dpi / 72 + 14) / px_per_h)  # data units
    line_gap = 0.18 * chh
    head_h = max(0.45 * chh, 34 / px_per_h)
    W = label_w + ncols * cw + 0.1 * cw
    Htot = head_h + nlines * (nrows * chh + line_gap)
    fig_w, fig_h = int(round(W * px_per_h)), int(round(Htot * px_per_h))
    fig = plt.figure(figsize=(fig_w / dpi, fig_h / dpi), dpi=dpi)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_xlim(0, W)
    ax.set_ylim(-Htot, 0)
    ax.axis("off")

    segs, cols, widths = [], [], []
    jx: List[float] = []
    jy: List[float] = []
    jc: List[Tuple[float, float, float, float]] = []
    patches: List[Patch] = []
    cells_meta: List[List[Tuple[int, int, int, str]]] = []
    lw_bone = max(0.8, px_per_h * 0.026 * 72 / dpi)
    counters: List[Dict[int, int]] = [dict() for _ in prepared]
    extremes_of = [{int(k) for k, kind in zip(res.schedule.keyposes, res.schedule.keyposes_kind) if kind == "extreme"}
                   for _, res in rows]
    extremes_of = [{int(k) for k, kind in zip(res.schedule.keyposes, res.schedule.keyposes_kind) if kind == "extreme"}
                   for _, res in rows]
    for r, (label, items) in enumerate(prepared):
        meta = []
        for d, p, ghosts in items:
            c_in = counters[r].get(d.interval, 0)
            counters[r][d.interval] = c_in + 1
            gcol = start_col[d.interval] + c_in
            line, c = divmod(gcol, ncols)
            x0 = label_w + c * cw
            y0 = -head_h - line * (nrows * chh + line_gap) - (r + 1) * chh  # cell bottom
            ox, oy = x0 + cw / 2, y0 - bottom
            alpha = 0.45 if d.role == "obake" else 1.0
            for g in ghosts:
                for (a_, b_) in stick.bones:
                    segs.append([(g[a_, 0] + ox, g[a_, 1] + oy), (g[b_, 0] + ox, g[b_, 1] + oy)])
                    cols.append(_rgb(GHOST_COLOUR, 0.18))
                    widths.append(lw_bone * 1.6)
            for (a_, b_), sd in zip(stick.bones, stick.sides):
                segs.append([(p[a_, 0] + ox, p[a_, 1] + oy), (p[b_, 0] + ox, p[b_, 1] + oy)])
                colour = GHOST_COLOUR if d.role == "obake" else SIDE_COLOURS[sd]
                cols.append(_rgb(colour, alpha))
                widths.append(lw_bone * (1.5 if d.role == "obake" else 1.0))
            # head
            hv = p[stick.head] - p[stick.neck]
            nrm = float(np.hypot(*hv))
            hr = 0.055
            hc = p[stick.head] + (hv / nrm * hr * 0.8 if nrm > 1e-9 else 0)
            patches.append(Circle((hc[0] + ox, hc[1] + oy), hr, facecolor="white",
                                  edgecolor=_rgb(GHOST_COLOUR if d.role == "obake" else SIDE_COLOURS[0], alpha),
                                  lw=lw_bone, zorder=3))
            for j, sd in zip(stick.joints, stick.joint_sides):
                jx.append(p[j, 0] + ox)
                jy.append(p[j, 1] + oy)
                jc.append(_rgb(GHOST_COLOUR if d.role == "obake" else SIDE_COLOURS[sd], alpha))
            # floor
            segs.append([(x0 + 0.08 * cw, oy), (x0 + 0.92 * cw, oy)])
            cols.append((0.7, 0.7, 0.7, 1.0))
            widths.append(0.8)
            extreme = d.role == "key" and d.source_frame in extremes_of[r]
            if d.role == "key":
                patches.append(Rectangle((x0 + 0.03 * cw, y0 + 0.02 * chh), 0.94 * cw, 0.96 * chh, fill=False,
                                         edgecolor=_rgb(KEY_COLOUR), lw=2.2, zorder=4))
            if extreme:  # an extreme key (issue 20): an inner frame and "x" in the caption
                patches.append(Rectangle((x0 + 0.09 * cw, y0 + 0.06 * chh), 0.82 * cw, 0.88 * chh, fill=False,
                                         edgecolor=_rgb(EXTREME_COLOUR_RGB), lw=1.6, zorder=4))
            elif d.role == "obake":
                patches.append(Rectangle((x0 + 0.03 * cw, y0 + 0.02 * chh), 0.94 * cw, 0.96 * chh, fill=False,
                                         edgecolor=_rgb(GHOST_COLOUR), lw=1.2, ls="--", zorder=4))
                patches.append(Circle((x0 + 0.85 * cw, y0 + 0.88 * chh), 0.05 * cw * 1.6, facecolor="white",
                                      edgecolor=_rgb(GHOST_COLOUR), lw=1.5, zorder=5))
            ax.text(x0 + cw / 2, y0 + 0.04 * chh, f"{d.source_frame}·{d.hold}" + ("·x" if extreme else ""),
                    ha="center", va="bottom", fontsize=max(4.5, min(7.0, cw_px / 11)), color="0.25")
            meta.append((line, c, int(d.source_frame), d.role))
        cells_meta.append(meta)
        for line in range(nlines):
            y = -head_h - line * (nrows * chh + line_gap) - (r + 0.5) * chh
            ax.text(7 / px_per_h, y, label, ha="left", va="center", fontsize=label_fs, fontweight="bold")
    ax.add_collection(LineCollection(segs, colors=cols, linewidths=widths, capstyle="round", zorder=2))
    ax.scatter(jx, jy, s=max(2.0, (lw_bone * 1.6) ** 2), c=jc, zorder=3, linewidths=0)
    for patch in patches:
        ax.add_patch(patch)
    for line in range(1, nlines):  # a rule between wrapped lines
        y = -head_h - line * (nrows * chh + line_gap) + line_gap / 2
        ax.plot([0.02 * W, 0.98 * W], [y, y], color="0.85", lw=0.8)
    s0 = base.schedule
    ax.text(0.01 * W, -0.1 * head_h, title or f"{_clip_name(base)}: drawings in order "
            f"({', '.join(f'{lab} {len(items)}' for lab, items in prepared)})",
            ha="left", va="top", fontsize=8.5, color="0.1", fontweight="bold")
    ax.text(0.01 * W, -0.5 * head_h, "orange frame = key pose (inner magenta frame, x = an extreme), "
            "dashed = obake (ghost); "
            f"caption = source frame · output frames held at {s0.fps_out:g} fps",
            ha="left", va="top", fontsize=7, color="0.3")
    size_px = _save(fig, path, dpi)
    return {"size": size_px, "rows": [lab for lab, _ in prepared], "columns": ncols, "lines": nlines,
            "cells": cells_meta}


__all__ = [
    "METHOD_LABELS",
    "MAIN_ROLES",
    "StickFigure",
    "stick_figure",
    "floor_height",
    "project_by_cut",
    "camera_dict",
    "floor_point_2d",
    "view_half_extent",
    "ghost_source_frames",
    "method_label",
    "default_interval",
    "speed_graph",
    "trajectory_plot",
    "spacing_chart",
    "contact_sheet",
]
