"""Stick-figure preview videos of a conversion (MP4 through imageio-ffmpeg, GIF through Pillow).

An animator judges limited animation by watching it. :func:`preview` converts a motion
(MoNACA and, side by side, any of the baselines ``ds``, ``morishima``, ``roberts`` with the
same key poses and counts, as the paper compares them) and plays the result at the output
rate (24 fps): every output frame shows its drawing's pose, so holds and koma-uchi are what
one sees. Each panel is seen through the schedule's cut cameras, cutting where the schedule
cuts; ``original=True`` adds the capture itself (sampled at the output rate, every frame
different) on the left, seen through MoNACA's cameras.

Drawing: a clean stick figure (:func:`monaca.plots.stick_figure`: bones on the paths from
the hips to head, wrists and ankles; left limbs blue, right red; joints as dots; a head
circle) above a floor line (the floor below the cut camera's target), drawn with Pillow at
twice the size and reduced (anti-aliasing at a fraction of matplotlib's cost: a 10 s clip
renders in seconds). Obake drawings are ghosts: the obake pose translucent in violet, over
fainter afterimages of the omitted span it stands for (paper §5.3 (b)). Each panel carries
its label (top left, the strings are in :attr:`PreviewInfo.labels` and their boxes in
:attr:`PreviewInfo.label_boxes`), the current drawing's number and role (bottom left) and
the cut (bottom right).

GIF: frame delays are kept on the 24 fps clock in GIF's centiseconds (4, 4, 4, 4, 4, 5 …),
and Pillow stores a held drawing once with the summed delay, so a MoNACA-only GIF has one
GIF frame per drawing and plays at the right speed.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._typing import FloatArray, IntArray
from . import plots
from .errors import SettingsError

if TYPE_CHECKING:
    from PIL import Image, ImageDraw, ImageFont
    from tqdm import tqdm

    from ._core import Motion, RoleMap
    from .pipeline import ConversionResult, Settings
    from .schedule import Cut

PathLike = Union[str, "os.PathLike[str]"]

#: The methods a preview can compare (``convert(method=...)``).
METHODS: Tuple[str, ...] = ("monaca", "ds", "morishima", "roberts")
#: Output formats by file suffix.
VIDEO_SUFFIXES: Tuple[str, ...] = (".mp4", ".m4v", ".mov", ".mkv")
GIF_SUFFIXES: Tuple[str, ...] = (".gif",)
#: The label of the capture's panel.
ORIGINAL_LABEL = "original capture"

_SS = 2  # supersampling factor
_BG = (255, 255, 255)
_FLOOR = (175, 175, 175)
_TEXT = (30, 30, 30)
_ROLE_COLOURS = {"key": plots.KEY_COLOUR, "inbetween": (90, 150, 90), "obake": plots.GHOST_COLOUR,
                 "original": (150, 150, 150)}
_ROLE_TEXT = {"key": "key", "inbetween": "in-between", "obake": "obake", "original": "every frame"}


@dataclass
class Panel:
    """One panel's content, precomputed for every output frame (pixel coordinates at the
    panel's own size, y down).

    Attributes:
        label: the text drawn at the top left.
        method: ``"monaca"``, ``"ds"``, ``"morishima"``, ``"roberts"`` or ``"original"``.
        points: ``(N, J, 2)`` joint positions in pixels per output frame.
        floor_y: ``(N,)`` the floor line's y per frame.
        scale: ``(N,)`` pixels per H per frame (the cut camera's framing).
        role: per frame the role of the drawing shown (``"original"`` for the capture).
        drawing: per frame the drawing's index (-1 for the capture).
        cut: per frame the cut's index.
        ghosts: for frames showing an obake, the afterimages ``(G, J, 2)`` in pixels.
        num_drawings, num_cuts: totals, for the captions.
    """

    label: str
    method: str
    points: FloatArray
    floor_y: FloatArray
    scale: FloatArray
    role: List[str]
    drawing: IntArray
    cut: IntArray
    ghosts: Dict[int, FloatArray] = field(default_factory=dict)
    num_drawings: int = 0
    num_cuts: int = 1
    stick: Optional[plots.StickFigure] = None


@dataclass(frozen=True)
class PreviewInfo:
    """What :func:`preview` wrote.

    Attributes:
        path: the file.
        frames: output frames rendered (the longest schedule's ``num_out_frames``).
        fps: the frame rate.
        size: ``(width, height)`` of the video in pixels.
        panel_size: ``(width, height)`` of one panel.
        labels: the panel labels, left to right.
        methods: the panels' methods, left to right (``"original"`` for the capture).
        label_boxes: ``(x0, y0, x1, y1)`` pixel box of each label in the video frame.
        drawings: drawings per panel (frames for the capture).
        seconds: wall time of the rendering and encoding.
    """

    path: str
    frames: int
    fps: float
    size: Tuple[int, int]
    panel_size: Tuple[int, int]
    labels: Tuple[str, ...]
    methods: Tuple[str, ...]
    label_boxes: Tuple[Tuple[float, float, float, float], ...]
    drawings: Tuple[int, ...]
    seconds: float


# --- arguments ----------------------------------------------------------------------------


def parse_methods(compare: Union[None, str, Iterable[str]]) -> List[str]:
    """The baselines to compare: a comma-separated string or a list of method names;
    ``"all"`` means every baseline. MoNACA itself is always the first panel and is not
    repeated. Raises SettingsError naming an unknown method."""
    if compare is None:
        return []
    names = compare.split(",") if isinstance(compare, str) else list(compare)
    out: List[str] = []
    for raw in names:
        name = raw.strip().lower()
        if not name:
            continue
        if name == "all":
            for m in METHODS[1:]:
                if m not in out:
                    out.append(m)
            continue
        if name not in METHODS:
            raise SettingsError(f"compare: unknown method {raw.strip()!r}; expected a comma-separated list of "
                                f"{', '.join(METHODS[1:])} (or all)", "compare")
        if name != "monaca" and name not in out:
            out.append(name)
    return out


def parse_size(text: Union[str, Sequence[int]], name: str = "panel_size") -> Tuple[int, int]:
    """``"480x360"`` or ``(480, 360)``: a panel's size, even numbers in 64..4096."""
    if isinstance(text, str):
        parts = text.lower().replace(" ", "").split("x")
        try:
            w, h = (int(v) for v in parts)
        except ValueError:
            raise SettingsError(f"{name}: expected WIDTHxHEIGHT in pixels (e.g. 480x360), got {text!r}", name) from None
    else:
        w, h = (int(v) for v in text)
    if not (64 <= w <= 4096 and 64 <= h <= 4096) or w % 2 or h % 2:
        raise SettingsError(f"{name}: expected even width and height in 64..4096 pixels, got {w}x{h}", name)
    return w, h


def _format(path: PathLike) -> str:
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix in VIDEO_SUFFIXES:
        return "video"
    if suffix in GIF_SUFFIXES:
        return "gif"
    raise SettingsError(f"output: {os.fspath(path)}: expected a file ending in "
                        f"{', '.join(VIDEO_SUFFIXES + GIF_SUFFIXES)}", "output")


# --- panels -------------------------------------------------------------------------------


def _to_pixels(p2: FloatArray, cut_of: IntArray, cuts: Sequence[Cut], height: float,
               size: Tuple[int, int]) -> Tuple[FloatArray, FloatArray]:
    """Units of H on each cut camera's target plane -> pixels of a panel of ``size``."""
    w, h = size
    ext = np.array([plots.view_half_extent(c.camera, height) for c in cuts])
    scale = (min(w, h) / 2.0) / np.maximum(ext[cut_of], 1e-9)
    px = np.empty_like(p2)
    px[..., 0] = w / 2.0 + p2[..., 0] * scale[:, None]
    px[..., 1] = h / 2.0 - p2[..., 1] * scale[:, None]
    return px, scale


def _floor_pixels(cuts: Sequence[Cut], cut_of: IntArray, floor: float, height: float, size: Tuple[int, int],
                  scale: FloatArray) -> FloatArray:
    h = size[1]
    fy = np.array([plots.floor_point_2d(c.camera, floor, height)[1] for c in cuts])
    out: FloatArray = h / 2.0 - fy[cut_of] * scale
    return out


def build_panels(results: Sequence[Tuple[str, ConversionResult]], *, original: bool = False,
                 panel_size: Tuple[int, int] = (480, 360), roles: Optional[RoleMap] = None) -> List[Panel]:
    """The panels for ``results`` (``(label, ConversionResult)`` pairs, the first one's
    cameras also show the capture when ``original``)."""
    if not results:
        raise SettingsError("results: nothing to preview", "results")
    base = results[0][1]
    stick = plots.stick_figure(base.working, roles if roles is not None else base.analysis.roles)
    floor = plots.floor_height(base.working)
    n_out = max(r.schedule.num_out_frames for _, r in results)
    panels: List[Panel] = []

    def frames_of(res: ConversionResult) -> IntArray:
        t = np.arange(n_out)
        return np.minimum(t, res.schedule.num_out_frames - 1)

    if original:
        s = base.schedule
        t = frames_of(base)
        cut_of = np.array([s.drawing_at(int(k)).cut for k in t], dtype=np.int64)
        first, last = int(s.keyposes[0]), int(s.keyposes[-1])
        src = np.clip(np.rint(np.arange(n_out) * s.source.fps / s.fps_out).astype(np.int64) + 0, first, last)
        work = base.working.world_positions()
        p2 = plots.project_by_cut(work[src], cut_of, s.cuts, float(s.source.height))
        px, scale = _to_pixels(p2, cut_of, s.cuts, float(s.source.height), panel_size)
        panels.append(Panel(
            label=ORIGINAL_LABEL, method="original", points=px,
            floor_y=_floor_pixels(s.cuts, cut_of, floor, float(s.source.height), panel_size, scale),
            scale=scale, role=["original"] * n_out, drawing=np.full(n_out, -1, dtype=np.int64),
            cut=cut_of, num_drawings=n_out, num_cuts=len(s.cuts), stick=stick))

    for label, res in results:
        s = res.schedule
        height = float(s.source.height)
        t = frames_of(res)
        dr = np.empty(s.num_out_frames, dtype=np.int64)
        for i, d in enumerate(s.drawings):
            dr[d.out_frame: d.out_end] = i
        drawing = dr[t]
        cut_of = np.array([s.drawings[int(i)].cut for i in drawing], dtype=np.int64)
        pos = res.motion.world_positions()[t]
        p2 = plots.project_by_cut(pos, cut_of, s.cuts, height)
        px, scale = _to_pixels(p2, cut_of, s.cuts, height, panel_size)
        ghosts: Dict[int, FloatArray] = {}
        work = None
        for k in range(n_out):
            d = s.drawings[int(drawing[k])]
            gf = plots.ghost_source_frames(s, d)
            if gf:
                if work is None:
                    work = res.working.world_positions()
                g2 = plots.project_by_cut(work[gf], np.full(len(gf), d.cut), s.cuts, height)
                ghosts[k] = _to_pixels(g2, np.full(len(gf), d.cut), s.cuts, height, panel_size)[0]
        panels.append(Panel(
            label=label, method=s.method, points=px,
            floor_y=_floor_pixels(s.cuts, cut_of, floor, height, panel_size, scale), scale=scale,
            role=[s.drawings[int(i)].role for i in drawing], drawing=drawing, cut=cut_of, ghosts=ghosts,
            num_drawings=len(s.drawings), num_cuts=len(s.cuts), stick=stick))
    return panels


# --- drawing ------------------------------------------------------------------------------


def _font(size: int) -> Union[ImageFont.FreeTypeFont, ImageFont.ImageFont]:
    from PIL import ImageFont

    try:
        from matplotlib import font_manager

        path = font_manager.findfont(font_manager.FontProperties(family="DejaVu Sans"), fallback_to_default=True)
        return ImageFont.truetype(path, size)
    except Exception:  # pragma: no cover - matplotlib always ships DejaVu Sans
        return ImageFont.load_default()


class _Renderer:
    """Draws the frames of a list of panels side by side."""

    def __init__(self, panels: List[Panel], panel_size: Tuple[int, int]) -> None:
        self.panels = panels
        self.pw, self.ph = panel_size
        self.size = (self.pw * len(panels), self.ph)
        assert panels[0].stick is not None
        self.stick: plots.StickFigure = panels[0].stick
        fs = max(10, int(round(self.ph / 24)))
        self.font = _font(fs)
        self.small = _font(max(9, int(round(fs * 0.8))))
        # Pillow types text boxes as float (its layout allows fractions); FreeType gives ints.
        self.label_boxes: List[Tuple[float, float, float, float]] = []
        pad = max(4, fs // 3)
        self._ascent_top: float
        _, self._ascent_top, _, bottom = self.font.getbbox("Ag|")
        text_h = bottom - self._ascent_top
        for i, p in enumerate(panels):
            x0 = i * self.pw + pad
            l, _, r, _ = self.font.getbbox(p.label)
            self.label_boxes.append((x0, pad, min(x0 + (r - l) + 2 * pad, (i + 1) * self.pw - pad),
                                     pad + text_h + 2 * pad))
        self._pad = pad

    def _figure(self, draw: ImageDraw.ImageDraw, pts: FloatArray, scale: float, ox: float,
                colours: Sequence[Union[int, Tuple[int, ...]]], width_factor: float = 1.0,
                background: Any = _BG) -> None:
        ss = _SS
        st = self.stick
        w = max(2.0, 0.022 * scale * ss * width_factor)
        q = pts * ss
        q[:, 0] += ox * ss
        for (c, p), side in zip(st.bones, st.sides):
            draw.line([tuple(q[p]), tuple(q[c])], fill=colours[side], width=int(round(w)))
        r = w * 0.62
        for j, side in zip(st.joints, st.joint_sides):
            x, y = q[j]
            draw.ellipse([x - r, y - r, x + r, y + r], fill=colours[side])
        hv = q[st.head] - q[st.neck]
        n = float(np.hypot(*hv))
        hr = 0.055 * scale * ss
        hc = q[st.head] + (hv / n * hr * 0.8 if n > 1e-9 else 0.0)
        draw.ellipse([hc[0] - hr, hc[1] - hr, hc[0] + hr, hc[1] + hr], fill=background, outline=colours[0],
                     width=int(round(w)))

    def frame(self, t: int) -> Image.Image:
        from PIL import Image, ImageDraw

        ss = _SS
        W, H = self.size
        canvas = Image.new("RGB", (W * ss, H * ss), _BG)
        draw = ImageDraw.Draw(canvas)
        for i, p in enumerate(self.panels):
            ox = i * self.pw
            fy = float(p.floor_y[t]) * ss
            draw.line([((ox + 0.04 * self.pw) * ss, fy), ((ox + 0.96 * self.pw) * ss, fy)], fill=_FLOOR,
                      width=max(2, ss * 2))
            scale = float(p.scale[t])
            if p.role[t] == "obake":
                mask = Image.new("L", canvas.size, 0)
                mdraw = ImageDraw.Draw(mask)
                for g in p.ghosts.get(t, []):
                    self._figure(mdraw, g, scale, ox, (255, 255, 255), 1.6, background=0)
                canvas.paste(plots.GHOST_COLOUR, (0, 0), mask.point(lambda v: v * 22 // 100))
                mask = Image.new("L", canvas.size, 0)
                self._figure(ImageDraw.Draw(mask), p.points[t], scale, ox, (255, 255, 255), 1.6, background=0)
                canvas.paste(plots.GHOST_COLOUR, (0, 0), mask.point(lambda v: v * 55 // 100))
            else:
                self._figure(draw, p.points[t], scale, ox, plots.SIDE_COLOURS)
        img = canvas.reduce(ss)
        draw = ImageDraw.Draw(img)
        pad = self._pad
        for i, p in enumerate(self.panels):
            ox = i * self.pw
            if i:
                draw.line([(ox, 0), (ox, H)], fill=(200, 200, 200), width=2)
            box = self.label_boxes[i]
            draw.rectangle(box, fill=(245, 245, 245), outline=(205, 205, 205))
            l, _, _, _ = self.font.getbbox(p.label)
            draw.text((box[0] + pad - l, box[1] + pad - self._ascent_top), p.label, fill=_TEXT, font=self.font)
            role = p.role[t]
            if p.method == "original":
                tag = "every output frame"
            else:
                tag = f"drawing {int(p.drawing[t]) + 1}/{p.num_drawings} · {_ROLE_TEXT[role]}"
            _, tt, _, tb = self.small.getbbox(tag)
            y = H - pad - (tb - tt)
            chip = tb - tt
            draw.rectangle([ox + pad, y, ox + pad + chip, y + chip], fill=_ROLE_COLOURS[role])
            draw.text((ox + 2 * pad + chip, y - tt), tag, fill=_TEXT, font=self.small)
            if p.num_cuts > 1:
                ctext = f"cut {int(p.cut[t]) + 1}/{p.num_cuts}"
                cl, _, cr, _ = self.small.getbbox(ctext)
                draw.text((ox + self.pw - pad - (cr - cl), y - tt), ctext, fill=(110, 110, 110), font=self.small)
        return img


def render_frame(panels: List[Panel], t: int, panel_size: Tuple[int, int] = (480, 360)) -> Image.Image:
    """Output frame ``t`` of ``panels`` as a PIL RGB image (what the video shows, before
    encoding)."""
    return _Renderer(panels, panel_size).frame(int(t))


def _gif_palette() -> Image.Image:
    """A fixed palette (white, greys, and white-to-colour ramps of every colour drawn), so
    frames quantize identically and a held drawing is stored once."""
    from PIL import Image

    colours: List[Tuple[int, ...]] = [(255, 255, 255)]
    for g in range(0, 256, 8):
        colours.append((g, g, g))
    bases = list(plots.SIDE_COLOURS) + [plots.GHOST_COLOUR, plots.KEY_COLOUR, _ROLE_COLOURS["inbetween"]]
    for c in bases:
        for a in np.linspace(0.08, 1.0, 28):
            colours.append(tuple(int(round(255 + (v - 255) * a)) for v in c))
    colours = list(dict.fromkeys(colours))[:256]
    flat = [v for c in colours for v in c]
    flat += [0] * (768 - len(flat))
    pal = Image.new("P", (1, 1))
    pal.putpalette(flat)
    return pal


def _gif_durations(n: int, fps: float) -> List[int]:
    """Per-frame delays in ms that keep a GIF (centisecond delays) on the ``fps`` clock."""
    cs = np.rint(np.arange(n + 1) * 100.0 / fps).astype(np.int64)
    return [int(v) * 10 for v in np.diff(cs)]


def _progress(total: int, enabled: Optional[bool], desc: str) -> tqdm[Any]:
    from tqdm import tqdm

    if enabled is None:
        enabled = sys.stderr.isatty()
    return tqdm(total=total, desc=desc, unit="frame", disable=not enabled, leave=False, file=sys.stderr)


def write_video(panels: List[Panel], path: PathLike, *, panel_size: Tuple[int, int] = (480, 360),
                fps: float = 24.0, progress: Optional[bool] = None, frames: Optional[int] = None) -> PreviewInfo:
    """Renders ``panels`` into ``path`` (MP4/MOV/MKV through ffmpeg, or GIF), atomically.
    ``progress``: a progress bar on stderr (None: only when stderr is a terminal)."""
    kind = _format(path)
    path = os.fspath(path)
    start = time.perf_counter()
    renderer = _Renderer(panels, panel_size)
    n = int(frames if frames is not None else panels[0].points.shape[0])
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    stem, suffix = os.path.splitext(path)
    tmp = f"{stem}.tmp{os.getpid()}{suffix}"
    bar = _progress(n, progress, os.path.basename(path))
    try:
        if kind == "video":
            import imageio.v2 as imageio

            writer = imageio.get_writer(tmp, format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                        pixelformat="yuv420p", macro_block_size=1, quality=8,
                                        ffmpeg_log_level="error")
            try:
                for t in range(n):
                    writer.append_data(np.asarray(renderer.frame(t)))
                    bar.update(1)
            finally:
                writer.close()
        else:
            from PIL import Image

            pal = _gif_palette()

            def gen() -> Iterator[Any]:
                for t in range(1, n):
                    bar.update(1)
                    yield renderer.frame(t).quantize(palette=pal, dither=Image.Dither.NONE)
                bar.update(1)

            first = renderer.frame(0).quantize(palette=pal, dither=Image.Dither.NONE)
            first.save(tmp, format="GIF", save_all=True, append_images=gen(), duration=_gif_durations(n, fps),
                       loop=0, optimize=False, disposal=1)
        os.replace(tmp, path)
    finally:
        bar.close()
        if os.path.exists(tmp):
            os.unlink(tmp)
    return PreviewInfo(
        path=path, frames=n, fps=float(fps), size=renderer.size, panel_size=(renderer.pw, renderer.ph),
        labels=tuple(p.label for p in panels), methods=tuple(p.method for p in panels),
        label_boxes=tuple(renderer.label_boxes), drawings=tuple(p.num_drawings for p in panels),
        seconds=time.perf_counter() - start)


def convert_methods(motion: Motion, methods: Sequence[str], settings: Optional[Settings] = None, *,
                    source_path: str = "", progress: Optional[bool] = False,
                    **overrides: Any) -> List[Tuple[str, ConversionResult]]:
    """``(label, ConversionResult)`` for MoNACA followed by each of ``methods`` (the same
    settings, only ``method`` differs). ``progress``: a bar over the methods on stderr
    (None: when stderr is a terminal)."""
    import monaca

    s = (settings or monaca.Settings()).copy(**overrides)
    names = ["monaca", *[m for m in methods if m != "monaca"]]
    out: List[Tuple[str, ConversionResult]] = []
    from tqdm import tqdm

    enabled = sys.stderr.isatty() if progress is None else bool(progress)
    with tqdm(names, desc="converting", unit="method", disable=not enabled or len(names) < 2, leave=False,
              file=sys.stderr) as bar:
        for m in bar:
            bar.set_postfix_str(m)
            out.append((plots.method_label(m), monaca.convert(motion, s.copy(method=m), source_path=source_path)))
    return out


def preview(motion: Motion, path: PathLike, *, compare: Union[None, str, Iterable[str]] = None, original: bool = False,
            settings: Optional[Settings] = None, panel_size: Union[str, Tuple[int, int]] = (480, 360), progress: Optional[bool] = None,
            source_path: str = "", results: Optional[Sequence[Tuple[str, ConversionResult]]] = None,
            **overrides: Any) -> PreviewInfo:
    """Converts ``motion`` and writes the stick-figure video ``path`` (``.mp4`` or ``.gif``).

    Args:
        motion: a :class:`monaca.Motion`.
        path: the output; the suffix chooses the format.
        compare: baselines to show beside MoNACA (``"ds,morishima,roberts"`` or a list).
        original: also show the capture itself (left panel).
        settings: :class:`monaca.Settings` (keyword ``overrides`` on top), shared by every
            method (the paper compares them on MoNACA's key poses and counts).
        panel_size: one panel's ``(width, height)`` or ``"WxH"``, even numbers.
        progress: progress bar on stderr; None: when stderr is a terminal.
        results: already converted ``(label, result)`` pairs instead of converting.

    Returns:
        :class:`PreviewInfo` (frame count, size, labels and their boxes).

    Raises:
        SettingsError: an unknown method, a bad size or suffix, a bad setting.
    """
    size = parse_size(panel_size) if isinstance(panel_size, str) else parse_size(tuple(panel_size))
    _format(path)
    if results is None:
        results = convert_methods(motion, parse_methods(compare), settings, source_path=source_path,
                                  progress=progress, **overrides)
    panels = build_panels(list(results), original=original, panel_size=size)
    fps = float(results[0][1].schedule.fps_out)
    return write_video(panels, path, panel_size=size, fps=fps, progress=progress)


__all__ = [
    "METHODS",
    "ORIGINAL_LABEL",
    "Panel",
    "PreviewInfo",
    "parse_methods",
    "parse_size",
    "build_panels",
    "render_frame",
    "convert_methods",
    "write_video",
    "preview",
]
