"""OpenUSD output (spec §6 "Output formats"): ``.usda`` (text) and ``.usdc`` (crate).

An adapter over the neutral result, like the BVH and glTF writers: a conversion's
``schedule`` and ``drawings`` (one frame per drawing, the edited poses) and nothing else.
Written with Pixar's ``usd-core`` (the ``pxr`` package), an optional dependency:
``pip install 'monaca[usd]'``. In Python rather than in the C++ core because USD's own
library is the only complete writer of ``.usdc``, and it is a large C++ build that a game
tool linking ``monaca::monaca`` should not have to take on; the core stays GLM-only.

The stage (time codes are output frames; ``timeCodesPerSecond`` = ``framesPerSecond`` =
``fps_out``; Y up; ``metersPerUnit`` = ``scale``)::

    /MoNACA                      Xform, the default prim
      Character                  UsdSkelRoot
        Skeleton                 UsdSkelSkeleton: joints (paths), restTransforms (the OFFSETs,
                                 rest rotations the identity), bindTransforms (world rest)
        Animation                UsdSkelAnimation: translations and rotations, one time
                                 sample per drawing at its out_frame; the drawing's
                                 monaca:role / sourceFrame / hold / interval / cut as
                                 time-sampled custom attributes, monaca:scheduleId
      Cameras/cut_000 …          UsdGeomCamera per cut, visible over the cut's output frames
                                 only (``visibility`` samples), monaca:outStart / outEnd

**Interpolation.** Koma-uchi needs each sample held until the next drawing. In USD that is
the reading stage's interpolation type (``Usd.InterpolationTypeHeld``): a runtime setting of
a stage, which no layer stores. The writer builds its stage with it and records it in the
layer's ``customLayerData`` (``monaca.interpolation = "held"``) for pipelines to honour.
Everything but the poses is held whatever the reader does: tokens and integers never
interpolate (the roles, the drawing attributes, the cameras' visibility). A reader that keeps
the default linear interpolation (usdview's default; Blender's USD importer keys LINEAR)
blends the poses between drawings: set it held (``stage.SetInterpolationType(
Usd.InterpolationTypeHeld)``, usdview's Interpolation menu, or in Blender the imported keys'
interpolation Constant), as docs/integrators.md says.
"""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import TYPE_CHECKING, Any, List, Set, Tuple, Union

import numpy as np

from . import _core
from ._typing import ArrayLike
from .errors import InputError, MissingPackageError, MonacaIOError, SettingsError

if TYPE_CHECKING:
    from .pipeline import ConversionResult

PathLike = Union[str, "os.PathLike[str]"]

#: The extensions this writer handles and what USD calls their formats.
EXTENSIONS = (".usda", ".usdc")

#: The film back of the cameras (mm): a 3:2 full-frame sensor whose shorter side is the one
#: the core's ``fov_deg`` spans (spec §6), as the Blender add-on fits its cameras.
_APERTURE = (36.0, 24.0)


def _pxr() -> Tuple[Any, Any, Any, Any, Any, Any, Any]:
    # pxr has no type information (pyproject.toml: ignore_missing_imports): its modules are Any.
    try:
        from pxr import Gf, Sdf, Tf, Usd, UsdGeom, UsdSkel, Vt  # noqa: PLC0415
    except ImportError as exc:
        raise MissingPackageError(
            f"writing OpenUSD (.usda, .usdc) needs Pixar's usd-core package (pxr), which is not installed "
            f"({exc}): pip install 'monaca[usd]'") from None
    return Gf, Sdf, Tf, Usd, UsdGeom, UsdSkel, Vt


def joint_paths(names: List[str], parents: List[int]) -> List[str]:
    """UsdSkel joint paths ("Hips/Spine/Head") for the skeleton: each name made a valid USD
    identifier (``mixamorig:Hips`` -> ``mixamorig_Hips``) and unique; the original names
    are kept in the Skeleton's ``monaca:jointNames``."""
    _, _, Tf, _, _, _, _ = _pxr()
    used: Set[str] = set()
    elements: List[str] = []
    for name in names:
        base = Tf.MakeValidIdentifier(name) or "joint"
        element, k = base, 1
        while element in used:
            element, k = f"{base}_{k}", k + 1
        used.add(element)
        elements.append(element)
    paths: List[str] = []
    for j, p in enumerate(parents):
        paths.append(elements[j] if p < 0 else f"{paths[p]}/{elements[j]}")
    return paths


def _look_at(Gf: Any, position: ArrayLike, target: ArrayLike, up: ArrayLike) -> Any:
    """The camera's local-to-parent matrix: USD cameras look down −Z with +Y up, and Gf
    matrices take row vectors (rows: right, up, back, position)."""
    p, t, u = (np.asarray(v, dtype=float) for v in (position, target, up))
    f = t - p
    f /= np.linalg.norm(f)
    r = np.cross(f, u)
    r /= np.linalg.norm(r)
    v = np.cross(r, f)
    rows = [list(r) + [0.0], list(v) + [0.0], list(-f) + [0.0], list(p) + [1.0]]
    return Gf.Matrix4d(*[c for row in rows for c in row])


def build_stage(result: ConversionResult, *, scale: float = 1.0) -> Any:
    """The in-memory ``Usd.Stage`` of a conversion (see the module docstring); the stage's
    interpolation is held."""
    Gf, Sdf, Tf, Usd, UsdGeom, UsdSkel, Vt = _pxr()
    if not (isinstance(scale, (int, float)) and 0.0 < float(scale) <= 1e6):
        raise SettingsError(f"usd.scale: value {scale} is outside the allowed range (0, 1e6]", "usd.scale")
    schedule, drawings = result.schedule, result.drawings
    D = len(schedule.drawings)
    if drawings.num_frames != D:
        raise InputError(f"usd: the drawings motion has {drawings.num_frames} frames but the schedule has {D} "
                         "drawings (one frame per drawing)")
    if not schedule.cuts:
        raise InputError("usd: the schedule has no cut (a camera per cut is written)")
    sid = _core.schedule_id(schedule.to_json())
    fps = float(schedule.fps_out)
    names, parents = list(drawings.joint_names), list(drawings.parents)
    J = len(names)
    offsets = np.asarray(drawings.skeleton.offsets, dtype=np.float64)
    world_rest = np.zeros_like(offsets)
    for j, p in enumerate(parents):
        world_rest[j] = offsets[j] if p < 0 else world_rest[p] + offsets[j]

    stage = Usd.Stage.CreateInMemory()
    stage.SetInterpolationType(Usd.InterpolationTypeHeld)
    stage.SetTimeCodesPerSecond(fps)
    stage.SetFramesPerSecond(fps)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(max(schedule.num_out_frames - 1, 0))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, float(scale))
    layer = stage.GetRootLayer()
    layer.customLayerData = {"monaca": {"scheduleId": sid, "interpolation": "held", "generator": "MoNACA"}}
    layer.documentation = ("MoNACA limited animation (koma-uchi): one time sample per drawing, "
                           "to be read with held interpolation")

    top = UsdGeom.Xform.Define(stage, "/MoNACA")
    stage.SetDefaultPrim(top.GetPrim())
    UsdSkel.Root.Define(stage, "/MoNACA/Character")
    skel = UsdSkel.Skeleton.Define(stage, "/MoNACA/Character/Skeleton")
    anim = UsdSkel.Animation.Define(stage, "/MoNACA/Character/Animation")
    paths = joint_paths(names, parents)
    joints = Vt.TokenArray(paths)
    skel.CreateJointsAttr(joints)
    skel.CreateRestTransformsAttr(Vt.Matrix4dArray([Gf.Matrix4d(1.0).SetTranslate(Gf.Vec3d(*o)) for o in offsets]))
    skel.CreateBindTransformsAttr(Vt.Matrix4dArray([Gf.Matrix4d(1.0).SetTranslate(Gf.Vec3d(*w)) for w in world_rest]))
    skel.GetPrim().CreateAttribute("monaca:jointNames", Sdf.ValueTypeNames.StringArray).Set(names)
    UsdSkel.BindingAPI.Apply(skel.GetPrim()).CreateAnimationSourceRel().SetTargets([anim.GetPath()])

    # One sample per drawing: the local translation of every joint (its OFFSET, or the
    # motion's for the translated joints) and its local rotation (x, y, z, w — the memory
    # order of GfQuatf too).
    anim.CreateJointsAttr(joints)
    rotations = np.ascontiguousarray(np.asarray(drawings.rotations, dtype=np.float32))
    translations = np.repeat(offsets[None].astype(np.float32), D, axis=0)
    moved = list(drawings.translated_joints)
    if moved:
        translations[:, moved] = np.asarray(drawings.translations, dtype=np.float32)
    translations = np.ascontiguousarray(translations)
    anim.CreateScalesAttr(Vt.Vec3hArray([Gf.Vec3h(1.0, 1.0, 1.0)] * J))
    t_attr, r_attr = anim.CreateTranslationsAttr(), anim.CreateRotationsAttr()
    prim = anim.GetPrim()
    role = prim.CreateAttribute("monaca:role", Sdf.ValueTypeNames.Token).GetPath()
    fields = [(prim.CreateAttribute(f"monaca:{name}", Sdf.ValueTypeNames.Int).GetPath(), field)
              for name, field in (("sourceFrame", "source_frame"), ("hold", "hold"), ("interval", "interval"),
                                  ("cut", "cut"))]
    prim.CreateAttribute("monaca:scheduleId", Sdf.ValueTypeNames.String).Set(sid)
    prim.CreateAttribute("monaca:fpsOut", Sdf.ValueTypeNames.Double).Set(fps)
    prim.CreateAttribute("monaca:sourceFps", Sdf.ValueTypeNames.Double).Set(float(schedule.source.fps))
    # Straight into the layer (Sdf), values typed as the attributes are: a quarter of the
    # time of UsdAttribute.Set per sample, which is most of an hour's write (21,916 drawings
    # × 7 attributes).
    t_path, r_path = t_attr.GetPath(), r_attr.GetPath()
    with Sdf.ChangeBlock():
        for i, d in enumerate(schedule.drawings):
            t = float(d.out_frame)
            layer.SetTimeSample(t_path, t, Vt.Vec3fArray.FromNumpy(translations[i]))
            layer.SetTimeSample(r_path, t, Vt.QuatfArray.FromNumpy(rotations[i]))
            layer.SetTimeSample(role, t, Vt.Token(d.role))
            for path, field in fields:
                layer.SetTimeSample(path, t, Vt.Int(getattr(d, field)))

    # One camera per cut, visible only over the cut (visibility is a token: always held).
    height = float(schedule.source.height)
    reach = max(float(np.linalg.norm(np.subtract(c.camera.target, c.camera.position))) for c in schedule.cuts)
    near = max(1e-4 * reach, 0.01 * height)
    far = 4.0 * reach + 4.0 * max(height, 1e-6 * reach)
    UsdGeom.Scope.Define(stage, "/MoNACA/Cameras")
    end = schedule.num_out_frames
    for k, c in enumerate(schedule.cuts):
        cam = UsdGeom.Camera.Define(stage, f"/MoNACA/Cameras/cut_{k:03d}")
        cam.AddTransformOp().Set(_look_at(Gf, c.camera.position, c.camera.target, c.camera.up))
        cam.CreateClippingRangeAttr(Gf.Vec2f(near, far))
        if c.camera.orthographic:
            # Orthographic apertures are in tenths of a scene unit; the shorter side spans ortho_scale.
            short = 10.0 * float(c.camera.ortho_scale)
            cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
            cam.CreateVerticalApertureAttr(short)
            cam.CreateHorizontalApertureAttr(short * _APERTURE[0] / _APERTURE[1])
        else:
            cam.CreateProjectionAttr(UsdGeom.Tokens.perspective)
            cam.CreateHorizontalApertureAttr(_APERTURE[0])
            cam.CreateVerticalApertureAttr(_APERTURE[1])
            cam.CreateFocalLengthAttr(0.5 * _APERTURE[1] / np.tan(np.radians(float(c.camera.fov_deg)) / 2.0))
        vis = cam.CreateVisibilityAttr()
        if c.out_start > 0:
            vis.Set(UsdGeom.Tokens.invisible, Usd.TimeCode(0))
        vis.Set(UsdGeom.Tokens.inherited, Usd.TimeCode(c.out_start))
        if c.out_end < end:
            vis.Set(UsdGeom.Tokens.invisible, Usd.TimeCode(c.out_end))
        p = cam.GetPrim()
        p.CreateAttribute("monaca:cut", Sdf.ValueTypeNames.Int).Set(k)
        p.CreateAttribute("monaca:outStart", Sdf.ValueTypeNames.Int).Set(int(c.out_start))
        p.CreateAttribute("monaca:outEnd", Sdf.ValueTypeNames.Int).Set(int(c.out_end))
        p.CreateAttribute("monaca:fovDeg", Sdf.ValueTypeNames.Double).Set(float(c.camera.fov_deg))
    return stage


def write_usd(result: ConversionResult, path: PathLike, *, scale: float = 1.0) -> None:
    """Writes the OpenUSD stage of a conversion (see the module docstring) atomically: the
    layer is exported to a temporary file beside ``path`` (same extension, so USD picks the
    same format) and renamed over it. The extension chooses the format: ``.usda`` text,
    ``.usdc`` crate.

    Args:
        result: a :class:`monaca.ConversionResult` (anything with ``schedule`` and ``drawings``).
        scale: metres per unit of the motion, written as the stage's ``metersPerUnit``.

    Raises:
        MissingPackageError: usd-core is not installed (``pip install 'monaca[usd]'``).
        SettingsError: another extension, or ``scale`` outside (0, 1e6].
        InputError: a schedule whose drawings do not match ``result.drawings``.
        MonacaIOError: the file cannot be written.
    """
    target = Path(path)
    ext = target.suffix.lower()
    if ext not in EXTENSIONS:
        raise SettingsError(f"path: {target}: an OpenUSD file ends in .usda (text) or .usdc (crate)", "path")
    if not target.parent.is_dir():  # USD's Export would create the folders; the other writers do not
        raise MonacaIOError(f"{target}: cannot write (no such folder: {target.parent})")
    stage = build_stage(result, scale=scale)
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}{ext}")
    try:
        try:
            ok = stage.GetRootLayer().Export(str(tmp))
        except Exception as exc:  # pxr raises Tf.ErrorException for an unwritable place
            raise MonacaIOError(f"{target}: cannot write ({' '.join(str(exc).split())})") from None
        if not ok or not tmp.is_file():
            raise MonacaIOError(f"{target}: cannot write")
        try:
            os.replace(tmp, target)
        except OSError as exc:
            raise MonacaIOError(f"{target}: cannot replace the file ({exc.strerror})") from None
    finally:
        tmp.unlink(missing_ok=True)


__all__ = ["EXTENSIONS", "build_stage", "write_usd", "joint_paths"]
