"""The ``monaca`` command line.

Each subcommand is a thin layer over the public Python API; options carry their default and
allowed range in ``--help`` and a bad value exits non-zero with a message naming it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Tuple, TypedDict, TypeVar, Union

import click

from . import errors

if TYPE_CHECKING:
    from ._core import Motion
    from .pipeline import Settings

#: What a setting option holds (None: not given on the command line).
OptionValue = Optional[Union[bool, int, float, str]]
_Command = TypeVar("_Command", bound=Callable[..., Any])


class _SizeArg(TypedDict, total=False):
    size: Tuple[int, int]  # the plots' picture size, when --size is given


def _load(path: Optional[str], convention: str = "auto") -> Tuple[Motion, str]:
    """The motion of ``path`` (BVH, or a skinned glTF animation by its .glb/.gltf extension),
    or the built-in synthetic clip when no path is given."""
    import monaca

    if path is None:
        return monaca.synthetic_clip(), "<synthetic>"
    if Path(path).suffix.lower() in (".glb", ".gltf"):
        return monaca.read_gltf(path), path
    return monaca.read_bvh(path, convention=convention), path


class _Group(click.Group):
    """Turns MonacaError into a one-line message and exit code 2, never a traceback."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except errors.MonacaError as exc:
            click.echo(f"monaca: error: {exc}", err=True)
            ctx.exit(2)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(package_name="monaca")
def main() -> None:
    """MoNACA: convert motion capture into anime-style limited animation (koma-uchi).

    Run a subcommand with --help for its options. Without an input file, commands use the
    built-in synthetic clip.
    """


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("--convention", type=click.Choice(["auto", "replace", "add"]), default="auto", show_default=True,
              help="How BVH position channels combine with OFFSET.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False),
              help="Also write the speed graph (candidates, strengths, key poses, foot contacts) as PNG.")
def inspect(file: Optional[str], convention: str, as_json: bool, plot_path: Optional[str] = None) -> None:
    """Summarize a BVH file: frames, fps, joints, detected roles, height H, root convention."""
    import numpy as np

    import monaca

    motion, name = _load(file, convention)
    positions = motion.world_positions()
    height = monaca.character_height(positions)
    info: Dict[str, Any] = {
        "file": name,
        "frames": motion.num_frames,
        "fps": motion.fps,
        "duration_s": motion.duration,
        "joints": motion.num_joints,
        "root_convention": motion.convention,
        "height": height,
        "floor": float(np.min(positions[:, :, 1])),
    }
    try:
        roles = monaca.detect_roles(motion)
        names = motion.joint_names
        info["roles"] = {k: names[v] for k, v in roles.as_dict().items()}
        info["torso_chain"] = [names[j] for j in roles.torso_chain]
    except errors.RoleError as exc:
        info["roles_error"] = str(exc)
    if plot_path:
        from . import plots

        plots.speed_graph(monaca.convert(motion, source_path=name), plot_path)
        click.echo(f"wrote {plot_path}", err=True)
    if as_json:
        click.echo(json.dumps(info, indent=2))
        return
    click.echo(f"file            {info['file']}")
    click.echo(f"frames          {info['frames']} at {info['fps']:g} fps ({info['duration_s']:.2f} s)")
    click.echo(f"joints          {info['joints']}")
    click.echo(f"root convention {info['root_convention']} (position channels "
               + ("added to OFFSET" if motion.convention == "add" else "replace OFFSET") + ")")
    click.echo(f"height H        {height:.4g} (lowest joint at {info['floor']:.3g})")
    if "roles" in info:
        click.echo("roles")
        for role, joint in info["roles"].items():
            click.echo(f"  {role:<15} {joint}")
        click.echo("torso chain     " + " > ".join(info["torso_chain"]))
    else:
        click.echo(f"roles           not detected: {info['roles_error']}")


# --- convert ------------------------------------------------------------------------------

#: Options named as in spec §6 (and the paper's panel) for the settings used most.
_SHORT = {
    "keyposes.count": "--keyposes",
    "keyposes.filter_sigma": "--filter-strength",
    "timing.koma": "--koma",
    "timing.fps_out": "--fps-out",
    "timing.hold": "--hold",
    "timing.obake_hold": "--obake-hold",
    "inbetweens.count": "--inbetweens",
    "inbetweens.curve": "--curve",
    "inbetweens.spacing": "--spacing",
    "inbetweens.dtw_threshold": "--dtw-threshold",
    "fast.threshold": "--fast-threshold",
    "fast.omission": "--omission",
    "fast.obake": "--obake",
    "method": "--method",
}
_FLAGS = {  # booleans: --cuts/--no-cuts style
    "cuts.enabled": "cuts",
    "fast.enabled": "fast",
    "keyposes.tpose_guard": "tpose-guard",
    "view.orthographic": "orthographic",
    "pose_edit.twist_omission": "twist-omission",
    "pose_edit.hand_pinning": "hand-pinning",
    "pose_edit.foot_pinning": "foot-pinning",
}


def _describe(info: Mapping[str, Any]) -> str:
    default = info["default"]
    if info["type"] == "bool":
        default = "on" if default else "off"
    elif info["type"] == "float":
        default = f"{default:g}"
    unit = f" {info['unit']}" if info.get("unit") else ""
    text = f"{info['help']} [default: {default}{unit}"
    if info["type"] in ("float", "int"):
        lo, hi = info["min"], info["max"]
        def fmt(v: float) -> str:
            return str(int(v)) if info["type"] == "int" else f"{v:g}"

        text += f"; range {fmt(lo)}..{fmt(hi)}"
    if info.get("section"):
        text += f"; {info['section']}"
    return text + "]"


def _setting_options(func: _Command) -> _Command:
    """Adds one option per setting of the core's table, each with its default and range."""
    from .pipeline import setting_infos

    for info in reversed(setting_infos()):
        name = info["name"]
        dest = "s_" + name.replace(".", "__")
        if info["type"] == "bool":
            flag = _FLAGS.get(name, name.replace(".", "-").replace("_", "-"))
            opt = click.option(f"--{flag}/--no-{flag}", dest, default=None, help=_describe(info))
        else:
            long = "--" + name.replace(".", "-").replace("_", "-")
            names = [_SHORT[name], long] if name in _SHORT and _SHORT[name] != long else [long]
            kind: Union[type, click.Choice[str], None] = {"float": float, "int": int}.get(info["type"])
            if info["type"] == "choice":
                kind = click.Choice(info["choices"])
            opt = click.option(*names, dest, type=kind, default=None, help=_describe(info))
        func = opt(func)
    return func


def _frames(text: Optional[str], name: str) -> List[int]:
    if not text:
        return []
    try:
        return [int(v) for v in text.replace(" ", "").split(",") if v]
    except ValueError:
        raise errors.SettingsError(f"{name}: expected comma-separated frame numbers, got {text!r}", name) from None


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="The converted motion at the output rate; its extension picks the format: .bvh, .glb, .gltf, "
                   ".usda, .usdc [default: out/<name>_monaca.bvh].")
@click.option("--schedule", "schedule_path", type=click.Path(dir_okay=False), help="Schedule JSON [default: beside the output, .json].")
@click.option("--convention", type=click.Choice(["auto", "replace", "add"]), default="auto", show_default=True,
              help="How BVH position channels combine with OFFSET.")
@click.option("--fixed-keyposes", help="Key poses to keep, comma-separated working-rate (120 fps) frames.")
@click.option("--keypose-frames", help="The complete key poses, comma-separated working-rate frames (no automatic ones).")
@click.option("--settings", "settings_file", type=click.Path(exists=True, dir_okay=False),
              help="A JSON file of settings (as in a schedule's \"settings\"); options override it.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@click.option("--threads", type=click.IntRange(0, 256), default=0, show_default=True,
              help="Threads for the in-betweens and the other per-interval/per-frame stages (0 = one per CPU); the result is the same for any value.")
@_setting_options
def convert(file: Optional[str], output: Optional[str], schedule_path: Optional[str], convention: str,
            fixed_keyposes: Optional[str], keypose_frames: Optional[str], settings_file: Optional[str], quiet: bool,
            threads: int, **opts: OptionValue) -> None:
    """Convert a BVH file or a skinned glTF animation (.glb, .gltf) into limited animation.

    Without FILE, the built-in synthetic clip is converted.

    Writes the converted motion in the format of the output's extension and the schedule
    JSON of spec §6: .bvh, the stepped BVH (every output frame shows its drawing's pose, so any
    BVH player shows the koma-uchi); .glb/.gltf, glTF 2.0 (STEP keys, one per drawing, a camera
    keyed per cut); .usda/.usdc, OpenUSD (UsdSkel, held samples; needs pip install
    'monaca[usd]'). Frame numbers in options and in the schedule count at the working rate
    (120 fps by default).
    """
    import time

    import monaca
    from . import writers

    settings = monaca.Settings(json.loads(Path(settings_file).read_text()) if settings_file else None)
    for key, value in opts.items():
        if value is not None and key.startswith("s_"):
            settings[key[2:].replace("__", ".")] = value
    if fixed_keyposes:
        settings["fixed_keyposes"] = _frames(fixed_keyposes, "keyposes.fixed")
    if keypose_frames:
        settings["keyposes_frames"] = _frames(keypose_frames, "keyposes.frames")

    motion, name = _load(file, convention)
    stem = "synthetic" if file is None else Path(file).stem
    out = Path(output) if output else Path("out") / f"{stem}_monaca.bvh"
    sched = Path(schedule_path) if schedule_path else out.with_suffix(".json")
    writers.require(writers.format_of(out))  # before converting: a bad extension or a missing package
    start = time.perf_counter()
    result = monaca.convert(motion, settings, source_path=name, threads=threads)
    elapsed = time.perf_counter() - start
    out.parent.mkdir(parents=True, exist_ok=True)
    sched.parent.mkdir(parents=True, exist_ok=True)
    # Both files or neither: the schedule is written first; if the output then fails, it goes.
    monaca.write_schedule(result.schedule, sched)
    try:
        writers.write_result(result, out)
    except BaseException:
        sched.unlink(missing_ok=True)
        raise
    if quiet:
        return
    s = result.schedule
    roles = {"key": 0, "inbetween": 0, "obake": 0}
    for d in s.drawings:
        roles[d.role] += 1
    click.echo(f"{name}: {motion.num_frames} frames at {motion.fps:g} fps -> {s.num_out_frames} frames at "
               f"{s.fps_out:g} fps in {elapsed:.2f} s")
    click.echo(f"  {len(s.keyposes)} key poses, {roles['inbetween']} in-betweens, {roles['obake']} obake, "
               f"{len(s.drawings)} drawings, {len(s.cuts)} cut(s), "
               f"{sum(iv.fast for iv in s.intervals)} fast interval(s)")
    for notice in s.notices:
        click.echo(f"  note: {notice}")
    click.echo(f"  wrote {out} and {sched}")


# --- pictures, videos and batch conversion (issue 9) -----------------------------------------


def _settings_from(opts: Mapping[str, OptionValue], settings_file: Optional[str]) -> Settings:
    """A Settings from a --settings file and the setting options (as ``convert`` builds it)."""
    import monaca

    settings = monaca.Settings(json.loads(Path(settings_file).read_text()) if settings_file else None)
    for key, value in opts.items():
        if value is not None and key.startswith("s_"):
            settings[key[2:].replace("__", ".")] = value
    return settings


def _progress() -> bool:
    """Progress bars only on a terminal: quiet when stderr is piped or redirected."""
    return sys.stderr.isatty()


def _intervals(text: Optional[str]) -> Optional[Tuple[int, int]]:
    if not text:
        return None
    try:
        a, _, b = text.replace(" ", "").partition("-")
        return (int(a), int(b) if b else int(a))
    except ValueError:
        raise errors.SettingsError(f"intervals: expected FIRST-LAST key interval numbers, got {text!r}",
                                   "intervals") from None


_COMPARE_HELP = "Baselines beside MoNACA, comma-separated: ds, morishima, roberts (or all)."


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
              help="The video: .mp4 (H.264, also .mov/.mkv/.m4v) or .gif.")
@click.option("--compare", help=_COMPARE_HELP)
@click.option("--original", is_flag=True, help="Also show the capture itself, every frame (left panel).")
@click.option("--panel-size", default="480x360", show_default=True,
              help="One panel's size in pixels, WIDTHxHEIGHT (even numbers, 64..4096).")
@click.option("--convention", type=click.Choice(["auto", "replace", "add"]), default="auto", show_default=True,
              help="How BVH position channels combine with OFFSET.")
@click.option("--settings", "settings_file", type=click.Path(exists=True, dir_okay=False),
              help="A JSON file of settings (as in a schedule's \"settings\"); options override it.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@_setting_options
def preview(file: Optional[str], output: str, compare: Optional[str], original: bool, panel_size: str, convention: str,
            settings_file: Optional[str], quiet: bool, **opts: OptionValue) -> None:
    """Render the converted motion as a stick-figure video at the output rate (24 fps).

    Each panel is seen through the schedule's cut cameras and cuts where it cuts; obake
    drawings are drawn as translucent ghosts. --compare adds the baselines (converted with
    the same key poses and counts) side by side, each panel labelled; --original adds the
    capture. A progress bar shows on a terminal.
    """
    from . import preview as pv

    settings = _settings_from(opts, settings_file)
    methods = pv.parse_methods(compare)
    size = pv.parse_size(panel_size, "panel-size")
    pv._format(output)
    motion, name = _load(file, convention)
    info = pv.preview(motion, output, compare=methods, original=original, settings=settings, panel_size=size,
                      progress=_progress(), source_path=name)
    if not quiet:
        click.echo(f"wrote {info.path}: {info.frames} frames at {info.fps:g} fps, {info.size[0]}x{info.size[1]}, "
                   f"panels: {', '.join(info.labels)} ({info.seconds:.1f} s)")


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), help="The contact sheet (PNG).")
@click.option("--compare", help=_COMPARE_HELP + " One row per method.")
@click.option("--columns", type=click.IntRange(1, 500), default=20, show_default=True,
              help="Drawings per line before the sheet wraps.")
@click.option("--cell", default="72x112", show_default=True, help="A drawing's cell in pixels, WIDTHxHEIGHT.")
@click.option("--intervals", "interval_range", help="Only these key intervals, FIRST-LAST (e.g. 3-6).")
@click.option("--convention", type=click.Choice(["auto", "replace", "add"]), default="auto", show_default=True,
              help="How BVH position channels combine with OFFSET.")
@click.option("--settings", "settings_file", type=click.Path(exists=True, dir_okay=False),
              help="A JSON file of settings (as in a schedule's \"settings\"); options override it.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@_setting_options
def sheet(file: Optional[str], output: str, compare: Optional[str], columns: int, cell: str,
          interval_range: Optional[str], convention: str, settings_file: Optional[str], quiet: bool,
          **opts: OptionValue) -> None:
    """Draw a contact sheet like the paper's Figures 4 and 6.

    The drawings of the clip in order, seen through their cut's camera: key poses framed,
    obake drawn as ghosts and marked, one row per method when comparing (columns aligned per
    key interval so the keys line up).
    """
    from . import plots
    from . import preview as pv

    settings = _settings_from(opts, settings_file)
    methods = pv.parse_methods(compare)
    try:
        cw, ch = (int(v) for v in cell.lower().split("x"))
    except ValueError:
        raise errors.SettingsError(f"cell: expected WIDTHxHEIGHT in pixels, got {cell!r}", "cell") from None
    intervals = _intervals(interval_range)
    motion, name = _load(file, convention)
    results = pv.convert_methods(motion, methods, settings, source_path=name, progress=_progress())
    info = plots.contact_sheet(results, output, columns=columns, cell=(cw, ch), intervals=intervals)
    if not quiet:
        click.echo(f"wrote {output}: {info['size'][0]}x{info['size'][1]}, rows: {', '.join(info['rows'])}")


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False))
@click.option("--kind", type=click.Choice(["speed", "trajectory", "spacing"]), default="speed", show_default=True,
              help="speed: the speed graph with candidates, key poses and foot contacts; trajectory: Figure 2 "
                   "for one key interval; spacing: D per segment of one key interval (tsume-wari).")
@click.option("--interval", type=click.IntRange(0, None), default=None,
              help="The key interval for trajectory/spacing [default: the one with the most in-betweens whose "
                   "fastest frame is inside].")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), help="The picture (PNG).")
@click.option("--size", "size_text", help="Picture size in pixels, WIDTHxHEIGHT [default: per kind].")
@click.option("--convention", type=click.Choice(["auto", "replace", "add"]), default="auto", show_default=True,
              help="How BVH position channels combine with OFFSET.")
@click.option("--settings", "settings_file", type=click.Path(exists=True, dir_okay=False),
              help="A JSON file of settings (as in a schedule's \"settings\"); options override it.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@_setting_options
def plot(file: Optional[str], kind: str, interval: Optional[int], output: str, size_text: Optional[str],
         convention: str, settings_file: Optional[str], quiet: bool, **opts: OptionValue) -> None:
    """Plot one stage of a conversion for a person to look at (PNG)."""
    import monaca

    from . import plots

    settings = _settings_from(opts, settings_file)
    kwargs: _SizeArg = {}
    if size_text:
        try:
            size = tuple(int(v) for v in size_text.lower().split("x"))
            assert len(size) == 2
            kwargs["size"] = (size[0], size[1])
        except (ValueError, AssertionError):
            raise errors.SettingsError(f"size: expected WIDTHxHEIGHT in pixels, got {size_text!r}", "size") from None
    motion, name = _load(file, convention)
    result = monaca.convert(motion, settings, source_path=name)
    if kind == "speed":
        info = plots.speed_graph(result, output, **kwargs)
        what = f"{len(info['keyposes'])} key poses, {info['candidates']} candidates"
    elif kind == "trajectory":
        info = plots.trajectory_plot(result, output, interval, **kwargs)
        what = f"interval {info['interval']}, fastest frame {info['fastest_frame']}"
    else:
        info = plots.spacing_chart(result, output, interval, **kwargs)
        what = (f"interval {info['interval']}, C1 {'ok' if info['c1'] else 'broken'}, "
                f"C2 {'ok' if info['c2'] else 'broken'}")
    if not quiet:
        click.echo(f"wrote {output}: {info['size'][0]}x{info['size'][1]}, {what}")


@main.command()
@click.argument("in_dir", type=click.Path(file_okay=False))
@click.option("-o", "--output", "out_dir", required=True, type=click.Path(file_okay=False),
              help="Output folder: <clip>.<format> and <clip>.json per input, mirroring the input tree.")
@click.option("--format", "out_format", type=click.Choice(["bvh", "glb", "gltf", "usda", "usdc"]), default="bvh",
              show_default=True, help="The output format (usda/usdc need pip install 'monaca[usd]').")
@click.option("--workers", type=click.IntRange(1, 256), default=None,
              help="Worker processes [default: the CPUs available].")
@click.option("--force", is_flag=True, help="Convert every clip, also those whose outputs are up to date.")
@click.option("--summary", "summary_path", type=click.Path(dir_okay=False),
              help="The summary JSON [default: OUT_DIR/batch_summary.json].")
@click.option("--settings", "settings_file", type=click.Path(exists=True, dir_okay=False),
              help="A JSON file of settings (as in a schedule's \"settings\"); options override it.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors (the failures).")
@_setting_options
def batch(in_dir: str, out_dir: str, out_format: str, workers: Optional[int], force: bool, summary_path: Optional[str],
          settings_file: Optional[str], quiet: bool, **opts: OptionValue) -> None:
    """Convert every BVH below IN_DIR in parallel processes.

    Writes the converted motion (in --format) and the schedule per clip, mirroring the input
    tree, skips clips whose outputs are newer than their input (and made with the same
    settings), never stops for a bad file, and ends with a table and a summary JSON (clips,
    drawings, time, failures with their error). Exits 1 when a clip failed.
    """
    from . import batch as batch_mod

    settings = _settings_from(opts, settings_file)
    summary = batch_mod.convert_tree(in_dir, out_dir, workers=workers, settings=settings, force=force,
                                     progress=_progress(), summary_path=summary_path, format=out_format)
    if not quiet:
        click.echo(summary.table())
        click.echo(f"wrote {summary.summary_path}")
    elif summary.failed:
        for c in summary.failures:
            click.echo(f"monaca: {c.path}: {c.error}", err=True)
    if summary.failed:
        click.get_current_context().exit(1)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
