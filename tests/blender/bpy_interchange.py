"""Blender's own importers as oracles for the glTF and OpenUSD writers (test helper).

* `import_gltf(path)`: ``bpy.ops.import_scene.gltf`` (the io_scene_gltf2 add-on Blender
  ships) into a factory-fresh scene at 24 fps; returns the armature. The importer puts a key
  at time × scene fps and turns STEP samplers into CONSTANT keys.
* `import_usd(path)`: ``bpy.ops.wm.usd_import`` (Blender's built-in USD importer, its own
  USD library); returns the armature. It keys the SkelAnimation's time samples LINEAR.
* `joint_heads(armature, frames, bones)`: the evaluated world heads of the pose bones at
  Blender frames, in the core's axes. Both importers turn Y up into Blender's Z up, so
  core (x, y, z) = Blender (X, Z, −Y), the BVH oracle's mapping (bpy_bvh_oracle.py).

Run as a script (``python bpy_interchange.py usd MANIFEST.json``) it imports each USD file
of the manifest in this fresh process and writes the heads to an .npz: Blender's USD library
and usd-core's ``pxr``, which the pytest process imports for tests/python/test_usd.py, are
two builds of USD, kept apart so neither can disturb the other.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
from typing import List, Sequence

import numpy as np


def _bpy():
    import bpy  # noqa: PLC0415  (heavy; imported on first use)

    return bpy


@contextlib.contextmanager
def _quiet():
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def _fresh_scene(fps: int = 24):
    bpy = _bpy()
    with _quiet():
        bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = fps, 1.0
    return scene


def _armature(path):
    bpy = _bpy()
    arms = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    if len(arms) != 1:
        raise RuntimeError(f"expected one armature after importing {path}, got {len(arms)}")
    return arms[0]


def import_gltf(path, fps: int = 24):
    """Factory-fresh scene at `fps`, then File › Import › glTF 2.0 with its defaults."""
    bpy = _bpy()
    _fresh_scene(fps)
    with _quiet():
        result = bpy.ops.import_scene.gltf(filepath=str(path))
    if result != {"FINISHED"}:
        raise RuntimeError(f"Blender's glTF importer returned {result} for {path}")
    return _armature(path)


def import_usd(path):
    """Factory-fresh scene, then File › Import › Universal Scene Description with its defaults."""
    bpy = _bpy()
    _fresh_scene()
    with _quiet():
        result = bpy.ops.wm.usd_import(filepath=str(path))
    if result != {"FINISHED"}:
        raise RuntimeError(f"Blender's USD importer returned {result} for {path}")
    return _armature(path)


def fcurves(obj) -> list:
    """The F-curves animating an object: in Blender's layered actions (4.4 on) those of the
    object's slot only (the glTF importer gives the armature and the camera one action with
    a slot each); else the action's list."""
    ad = obj.animation_data
    action = ad.action
    if hasattr(action, "layers") and action.layers:
        bags = [strip.channelbag(ad.action_slot) for layer in action.layers for strip in layer.strips]
        return [fc for bag in bags if bag is not None for fc in bag.fcurves]
    return list(action.fcurves)


def joint_heads(armature, frames: Sequence[int], bones: Sequence[str]) -> np.ndarray:
    """(len(frames), len(bones), 3): the evaluated world heads, core axes (Y up)."""
    scene = _bpy().context.scene
    pose = {pb.name: pb for pb in armature.pose.bones}
    missing = [b for b in bones if b not in pose]
    if missing:
        raise RuntimeError(f"bones not found after import: {missing[:5]} (have {list(pose)[:5]} …)")
    out = np.empty((len(frames), len(bones), 3))
    for i, f in enumerate(frames):
        scene.frame_set(int(f))
        mw = armature.matrix_world
        for j, b in enumerate(bones):
            p = mw @ pose[b].head
            out[i, j] = (p.x, p.z, -p.y)
    return out


def make_constant(armature) -> None:
    """What docs/integrators.md tells a Blender user to do after a USD import: every key of
    the armature's action CONSTANT, so the drawings hold."""
    for fc in fcurves(armature):
        for k in fc.keyframe_points:
            k.interpolation = "CONSTANT"


def _usd_main(manifest_path: str) -> None:
    """For each entry {usd, bones, frames, hold_frames, out}: import, evaluate at `frames`
    as imported (LINEAR keys), then at `hold_frames` after make_constant; save an .npz."""
    manifest: List[dict] = json.loads(open(manifest_path).read())
    for entry in manifest:
        arm = import_usd(entry["usd"])
        scene = _bpy().context.scene
        interpolations = sorted({k.interpolation for fc in fcurves(arm) for k in fc.keyframe_points})
        drawn = joint_heads(arm, entry["frames"], entry["bones"])
        make_constant(arm)
        held = joint_heads(arm, entry["hold_frames"], entry["bones"])
        np.savez(entry["out"], drawn=drawn, held=held, interpolations=np.array(interpolations),
                 fps=scene.render.fps / scene.render.fps_base)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] != "usd":
        sys.exit("usage: bpy_interchange.py usd MANIFEST.json")
    _usd_main(sys.argv[2])
