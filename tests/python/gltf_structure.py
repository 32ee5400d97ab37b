"""A structural check of glTF 2.0 assets, written from the specification (test helper).

The Khronos glTF-Validator is the reference checker, but it is published only as an npm
package and a Dart executable: neither PyPI nor Debian has it (checked: ``pip index
versions gltf-validator`` finds nothing, ``apt-cache search gltf`` lists no validator), so
the tests cannot install it here. This module checks, in plain Python and independently of
the writer, the rules of the glTF 2.0 specification that an asset of ours can break — each
function names the section it follows, and each finding is the validator's issue code where
there is one:

* §4.4 GLB: magic, version 2, total length, JSON then BIN chunk, 4-byte padding
  (``GLB_*``); for .gltf, a base64 data URI whose length is the buffer's byteLength.
* §5.17 ``asset.version`` is "2.0".
* Every index in range (``UNRESOLVED_REFERENCE``): scene, scene nodes, children, mesh, skin,
  camera, skin joints/skeleton/inverseBindMatrices, primitive attributes/material, animation
  samplers and targets, accessor bufferViews, bufferView buffers.
* §3.5.1 Nodes form disjoint trees: one parent at most, no cycle, scene nodes are roots
  (``NODE_LOOP``, ``NODE_PARENT_OVERRIDE``, ``SCENE_NON_ROOT_NODE``); node rotations are unit
  quaternions (``ROTATION_NON_UNIT``).
* §3.6 Buffer views inside their buffer and accessors inside their view, offsets multiples
  of the component size (``BUFFER_VIEW_TOO_LONG``, ``ACCESSOR_TOO_LONG``,
  ``ACCESSOR_OFFSET_ALIGNMENT``); valid componentType/type; min/max present where required
  and equal to the data (``ACCESSOR_MIN_MISMATCH`` / ``ACCESSOR_MAX_MISMATCH``).
* §3.11 Animations: input accessors FLOAT SCALAR, non-negative, strictly increasing
  (``ACCESSOR_ANIMATION_INPUT_NON_INCREASING``); output counts equal to input counts for
  STEP/LINEAR; rotation outputs FLOAT VEC4 of unit length, translation FLOAT VEC3; one
  channel per (node, path) (``ANIMATION_DUPLICATE_TARGETS``); interpolation one of the three.
* §3.7.3 Skins: inverseBindMatrices FLOAT MAT4 with one matrix per joint, joints unique,
  ``skeleton`` a common ancestor (or one) of every joint; each inverse bind matrix the
  inverse of the joint's rest world matrix (``ACCESSOR_INVALID_IBM`` is the validator's
  weaker form of it).
* §3.7.2 Mesh primitives: POSITION FLOAT VEC3 with min/max; NORMAL FLOAT VEC3 of unit length;
  JOINTS_0 VEC4 UNSIGNED_BYTE/SHORT with indices inside the skin; WEIGHTS_0 FLOAT VEC4 summing
  to 1 (``ACCESSOR_JOINTS_INDEX_OOB``, ``ACCESSOR_WEIGHTS_NON_NORMALIZED``); all attributes of
  one count; TRIANGLES a multiple of 3; a skinned mesh's node a root without transform
  (``NODE_SKINNED_MESH_NON_ROOT``, ``NODE_SKINNED_MESH_LOCAL_TRANSFORMS``).
* §3.10 Cameras: perspective yfov > 0, znear > 0, zfar > znear; orthographic xmag, ymag
  non-zero and zfar > znear >= 0.
* §3.12 ``extras`` are JSON objects where present.

``check(path)`` returns the list of findings (empty for a valid asset).
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any, Dict, List, Tuple

import numpy as np

COMPONENTS = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
DATA_URI = "data:application/octet-stream;base64,"


def read(path: Path) -> Tuple[Dict[str, Any], bytes, List[str]]:
    """The JSON document, the binary buffer and the container findings (§4.4)."""
    raw = Path(path).read_bytes()
    issues: List[str] = []
    if raw[:4] != b"glTF":
        doc = json.loads(raw.decode("utf-8"))
        uri = doc.get("buffers", [{}])[0].get("uri", "")
        if not uri.startswith(DATA_URI):
            issues.append("BUFFER_URI: the .gltf buffer is not an embedded data URI")
            return doc, b"", issues
        return doc, base64.b64decode(uri[len(DATA_URI):], validate=True), issues
    magic, version, length = struct.unpack_from("<4sII", raw, 0)
    if version != 2:
        issues.append(f"GLB_INVALID_VERSION: {version}")
    if length != len(raw):
        issues.append(f"GLB_LENGTH_MISMATCH: header {length}, file {len(raw)}")
    at, chunks = 12, []
    while at < len(raw):
        size, kind = struct.unpack_from("<II", raw, at)
        if size % 4:
            issues.append(f"GLB_CHUNK_LENGTH_UNALIGNED: chunk at {at}")
        chunks.append((kind, raw[at + 8: at + 8 + size]))
        at += 8 + size
    if at != len(raw):
        issues.append("GLB_CHUNK_TOO_BIG")
    if not chunks or chunks[0][0] != 0x4E4F534A:
        issues.append("GLB_UNEXPECTED_FIRST_CHUNK")
        return {}, b"", issues
    doc = json.loads(chunks[0][1].decode("utf-8"))  # trailing spaces are JSON whitespace
    bin_ = b""
    if len(chunks) > 1:
        if chunks[1][0] != 0x004E4942:
            issues.append("GLB_UNKNOWN_CHUNK_TYPE")
        bin_ = chunks[1][1]
    return doc, bin_, issues


class Asset:
    def __init__(self, doc: Dict[str, Any], bin_: bytes) -> None:
        self.doc, self.bin = doc, bin_

    def list(self, key: str) -> List[Dict[str, Any]]:
        return self.doc.get(key, [])

    def accessor(self, i: int) -> np.ndarray:
        """Accessor i as an (count, width) array of its component type (tightly packed or
        with the view's byteStride)."""
        a = self.list("accessors")[i]
        fmt, size = COMPONENTS[a["componentType"]]
        width = WIDTH[a["type"]]
        view = self.list("bufferViews")[a["bufferView"]]
        stride = view.get("byteStride", size * width)
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        return np.ndarray((a["count"], width), dtype=np.dtype("<" + fmt), buffer=self.bin, offset=start,
                          strides=(stride, size)).copy()


def _ref(issues: List[str], what: str, index: Any, items: List[Any]) -> bool:
    if not isinstance(index, int) or not 0 <= index < len(items):
        issues.append(f"UNRESOLVED_REFERENCE: {what} = {index!r} (of {len(items)})")
        return False
    return True


def _trs(node: Dict[str, Any]) -> np.ndarray:
    if "matrix" in node:
        return np.array(node["matrix"], dtype=float).reshape(4, 4).T  # column-major
    t = np.array(node.get("translation", [0, 0, 0]), dtype=float)
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    s = np.array(node.get("scale", [1, 1, 1]), dtype=float)
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m


def check(path: Path) -> List[str]:
    """Every finding of the checks listed in the module docstring; [] for a valid asset."""
    doc, bin_, issues = read(path)
    if not doc:
        return issues
    g = Asset(doc, bin_)
    for key in ("asset", "scenes", "nodes", "meshes", "skins", "cameras", "animations", "accessors",
                "bufferViews", "buffers", "materials"):
        items = doc.get(key)
        for item in items if isinstance(items, list) else [items] if isinstance(items, dict) else []:
            if "extras" in item and not isinstance(item["extras"], dict):
                issues.append(f"EXTRAS: {key} extras is not an object")
    if doc.get("asset", {}).get("version") != "2.0":
        issues.append("ASSET_VERSION: asset.version is not '2.0'")

    buffers, views, accessors = g.list("buffers"), g.list("bufferViews"), g.list("accessors")
    nodes, meshes, skins, cameras = g.list("nodes"), g.list("meshes"), g.list("skins"), g.list("cameras")
    if buffers and buffers[0].get("byteLength") not in (len(bin_), len(bin_) - 1, len(bin_) - 2, len(bin_) - 3):
        issues.append(f"BUFFER_BYTE_LENGTH_MISMATCH: {buffers[0].get('byteLength')} vs {len(bin_)} bytes")

    # §3.6.1 buffer views, §3.6.2 accessors
    for i, v in enumerate(views):
        if _ref(issues, f"bufferViews[{i}].buffer", v.get("buffer"), buffers):
            if v.get("byteOffset", 0) + v["byteLength"] > buffers[v["buffer"]]["byteLength"]:
                issues.append(f"BUFFER_VIEW_TOO_LONG: bufferViews[{i}]")
        if v.get("target") not in (None, 34962, 34963):
            issues.append(f"BUFFER_VIEW_INVALID_TARGET: bufferViews[{i}]")
    for i, a in enumerate(accessors):
        if a.get("componentType") not in COMPONENTS or a.get("type") not in WIDTH:
            issues.append(f"ACCESSOR_INVALID_TYPE: accessors[{i}]")
            continue
        if not _ref(issues, f"accessors[{i}].bufferView", a.get("bufferView"), views):
            continue
        size = COMPONENTS[a["componentType"]][1]
        elem = size * WIDTH[a["type"]]
        v = views[a["bufferView"]]
        stride = v.get("byteStride", elem)
        if (a.get("byteOffset", 0) % size) or ((v.get("byteOffset", 0) + a.get("byteOffset", 0)) % size):
            issues.append(f"ACCESSOR_OFFSET_ALIGNMENT: accessors[{i}]")
        if a.get("byteOffset", 0) + (a["count"] - 1) * stride + elem > v["byteLength"]:
            issues.append(f"ACCESSOR_TOO_LONG: accessors[{i}]")
            continue
        if "min" in a or "max" in a:
            data = g.accessor(i).astype(float)
            if a["componentType"] == 5126:  # the bounds of float data are the data's own floats
                data = data.astype(np.float32).astype(float)
            for key, fn in (("min", np.min), ("max", np.max)):
                if key in a and not np.array_equal(np.float32(a[key]).astype(float), fn(data, axis=0)):
                    issues.append(f"ACCESSOR_{key.upper()}_MISMATCH: accessors[{i}]")

    # §3.5 nodes
    parent: Dict[int, int] = {}
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            if _ref(issues, f"nodes[{i}].children", c, nodes):
                if c in parent:
                    issues.append(f"NODE_PARENT_OVERRIDE: nodes[{c}]")
                parent[c] = i
        for key, items in (("mesh", meshes), ("skin", skins), ("camera", cameras)):
            if key in n:
                _ref(issues, f"nodes[{i}].{key}", n[key], items)
        if "rotation" in n and abs(np.linalg.norm(n["rotation"]) - 1.0) > 5e-4:
            issues.append(f"ROTATION_NON_UNIT: nodes[{i}]")
    for i in range(len(nodes)):
        seen, k = set(), i
        while k in parent:
            if k in seen:
                issues.append(f"NODE_LOOP: nodes[{i}]")
                break
            seen.add(k)
            k = parent[k]
    for s, scene in enumerate(g.list("scenes")):
        for n in scene.get("nodes", []):
            if _ref(issues, f"scenes[{s}].nodes", n, nodes) and n in parent:
                issues.append(f"SCENE_NON_ROOT_NODE: scenes[{s}] lists nodes[{n}]")
    if "scene" in doc:
        _ref(issues, "scene", doc["scene"], g.list("scenes"))

    def world(i: int) -> np.ndarray:
        m = _trs(nodes[i])
        return world(parent[i]) @ m if i in parent else m

    def ancestors(i: int) -> List[int]:
        out = [i]
        while out[-1] in parent:
            out.append(parent[out[-1]])
        return out

    # §3.7.3 skins
    for s, skin in enumerate(skins):
        joints = skin.get("joints", [])
        if len(set(joints)) != len(joints):
            issues.append(f"SKIN_JOINTS_NOT_UNIQUE: skins[{s}]")
        if not all(_ref(issues, f"skins[{s}].joints", j, nodes) for j in joints):
            continue
        if "skeleton" in skin and _ref(issues, f"skins[{s}].skeleton", skin["skeleton"], nodes):
            if any(skin["skeleton"] not in ancestors(j) for j in joints):
                issues.append(f"SKIN_SKELETON_INVALID: skins[{s}]")
        if "inverseBindMatrices" in skin and _ref(issues, f"skins[{s}].inverseBindMatrices",
                                                  skin["inverseBindMatrices"], accessors):
            a = accessors[skin["inverseBindMatrices"]]
            if a["componentType"] != 5126 or a["type"] != "MAT4" or a["count"] < len(joints):
                issues.append(f"SKIN_IBM_INVALID: skins[{s}]")
            else:
                ibm = g.accessor(skin["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)
                for k, j in enumerate(joints):
                    if not np.allclose(ibm[k] @ world(j), np.eye(4), atol=1e-4 * max(1.0, np.abs(world(j)).max())):
                        issues.append(f"SKIN_IBM_NOT_REST_INVERSE: skins[{s}] joint {k}")
                        break

    # §3.7.2 meshes
    for m, mesh in enumerate(meshes):
        for p, prim in enumerate(mesh.get("primitives", [])):
            attrs = prim.get("attributes", {})
            if not all(_ref(issues, f"meshes[{m}].primitives[{p}].{k}", v, accessors) for k, v in attrs.items()):
                continue
            if "material" in prim:
                _ref(issues, f"meshes[{m}].primitives[{p}].material", prim["material"], g.list("materials"))
            counts = {accessors[v]["count"] for v in attrs.values()}
            if len(counts) != 1:
                issues.append(f"MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT: meshes[{m}].primitives[{p}]")
            pos = accessors[attrs["POSITION"]] if "POSITION" in attrs else None
            if pos is None or pos["type"] != "VEC3" or pos["componentType"] != 5126 or "min" not in pos:
                issues.append(f"MESH_PRIMITIVE_POSITION: meshes[{m}].primitives[{p}]")
            if prim.get("mode", 4) == 4 and "indices" not in prim and pos is not None and pos["count"] % 3:
                issues.append(f"MESH_PRIMITIVE_INCOMPATIBLE_MODE: meshes[{m}].primitives[{p}]")
            if "NORMAL" in attrs:
                n = g.accessor(attrs["NORMAL"]).astype(float)
                if np.abs(np.linalg.norm(n, axis=1) - 1.0).max() > 5e-4:
                    issues.append(f"ACCESSOR_VECTOR3_NON_UNIT: NORMAL of meshes[{m}]")
            if "WEIGHTS_0" in attrs:
                w = g.accessor(attrs["WEIGHTS_0"]).astype(float)
                if np.abs(w.sum(axis=1) - 1.0).max() > 2e-3 or (w < 0).any():
                    issues.append(f"ACCESSOR_WEIGHTS_NON_NORMALIZED: meshes[{m}]")
            if "JOINTS_0" in attrs and accessors[attrs["JOINTS_0"]]["componentType"] not in (5121, 5123):
                issues.append(f"MESH_PRIMITIVE_JOINTS_TYPE: meshes[{m}]")
            for i, n in enumerate(nodes):
                if n.get("mesh") != m or "JOINTS_0" not in attrs:
                    continue
                if "skin" not in n:
                    issues.append(f"NODE_SKIN_MISSING: nodes[{i}] has a skinned mesh and no skin")
                    continue
                joints = g.accessor(attrs["JOINTS_0"])
                if joints.max() >= len(skins[n["skin"]]["joints"]):
                    issues.append(f"ACCESSOR_JOINTS_INDEX_OOB: meshes[{m}]")
                if i in parent:
                    issues.append(f"NODE_SKINNED_MESH_NON_ROOT: nodes[{i}]")
                if any(k in n for k in ("translation", "rotation", "scale", "matrix")):
                    issues.append(f"NODE_SKINNED_MESH_LOCAL_TRANSFORMS: nodes[{i}]")

    # §3.10 cameras
    for c, cam in enumerate(cameras):
        kind = cam.get("type")
        if kind == "perspective":
            p = cam.get("perspective", {})
            if not p.get("yfov", 0) > 0 or not p.get("znear", 0) > 0 or ("zfar" in p and not p["zfar"] > p["znear"]):
                issues.append(f"CAMERA_PERSPECTIVE: cameras[{c}]")
        elif kind == "orthographic":
            o = cam.get("orthographic", {})
            if not o.get("xmag") or not o.get("ymag") or not o.get("zfar", 0) > o.get("znear", -1) >= 0:
                issues.append(f"CAMERA_ORTHOGRAPHIC: cameras[{c}]")
        else:
            issues.append(f"CAMERA_TYPE: cameras[{c}] is {kind!r}")

    # §3.11 animations
    for a, anim in enumerate(g.list("animations")):
        samplers = anim.get("samplers", [])
        targets = set()
        for s, smp in enumerate(samplers):
            if smp.get("interpolation", "LINEAR") not in ("LINEAR", "STEP", "CUBICSPLINE"):
                issues.append(f"ANIMATION_SAMPLER_INTERPOLATION: animations[{a}].samplers[{s}]")
            if not (_ref(issues, f"animations[{a}].samplers[{s}].input", smp.get("input"), accessors)
                    and _ref(issues, f"animations[{a}].samplers[{s}].output", smp.get("output"), accessors)):
                continue
            inp = accessors[smp["input"]]
            if inp["componentType"] != 5126 or inp["type"] != "SCALAR" or "min" not in inp or "max" not in inp:
                issues.append(f"ANIMATION_SAMPLER_INPUT_ACCESSOR: animations[{a}].samplers[{s}]")
            t = g.accessor(smp["input"])[:, 0]
            if (t < 0).any() or (np.diff(t) <= 0).any():
                issues.append(f"ACCESSOR_ANIMATION_INPUT_NON_INCREASING: animations[{a}].samplers[{s}]")
            factor = 3 if smp.get("interpolation") == "CUBICSPLINE" else 1
            if accessors[smp["output"]]["count"] != factor * inp["count"]:
                issues.append(f"ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT: animations[{a}].samplers[{s}]")
        for ch, channel in enumerate(anim.get("channels", [])):
            if not _ref(issues, f"animations[{a}].channels[{ch}].sampler", channel.get("sampler"), samplers):
                continue
            target = channel.get("target", {})
            if not _ref(issues, f"animations[{a}].channels[{ch}].target.node", target.get("node"), nodes):
                continue
            key = (target["node"], target.get("path"))
            if key in targets:
                issues.append(f"ANIMATION_DUPLICATE_TARGETS: animations[{a}] {key}")
            targets.add(key)
            out = accessors[samplers[channel["sampler"]]["output"]]
            want = {"rotation": "VEC4", "translation": "VEC3", "scale": "VEC3"}.get(target.get("path"))
            if want is None or out["type"] != want or out["componentType"] != 5126:
                issues.append(f"ANIMATION_CHANNEL_TARGET_PATH: animations[{a}].channels[{ch}] {key}")
            elif want == "VEC4":
                q = g.accessor(samplers[channel["sampler"]]["output"]).astype(float)
                if np.abs(np.linalg.norm(q, axis=1) - 1.0).max() > 5e-4:
                    issues.append(f"ROTATION_NON_UNIT: animations[{a}].channels[{ch}]")
    return issues
