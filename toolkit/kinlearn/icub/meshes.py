"""Convert example-robot-data's iCub COLLADA meshes for Drake, once, into a cache folder.

Drake's parser refuses the iCub ``.dae`` files once a SceneGraph is attached and
RenderEngineVtk cannot draw them; trimesh (with pycollada) can read them. Every ``.dae`` a
URDF's ``<visual>`` elements name is split into its coloured parts, each written as a Wavefront
``.obj`` with vertex normals, and the URDF is rewritten so that each original ``<visual>``
becomes one ``<visual>`` per part with the part's colour. COLLADA files declare their up axis;
the URDF's visual origins assume z up, so a ``Y_UP`` file is turned to z up (trimesh does not
do it; without it the iCub's head faces up and backward). ``<collision>`` elements are dropped:
the servoing scene needs no contact.

Cache: ``$KINLEARN_CACHE`` or ``~/.cache/kinlearn``, folder ``icub-meshes-<key>/`` where the
key hashes the source files and this module's format version. The folder is built in a
temporary sibling and renamed into place, so a crashed or concurrent conversion never leaves a
half-written cache; the next run reuses it.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinlearn.errors import KinlearnError
from kinlearn.learning.persistence import atomic_write_bytes, current_umask

FORMAT_VERSION = 2
"""Bump when the conversion output changes, to invalidate old caches."""

_UP_TO_Z = {
    "Z_UP": np.eye(4),
    # COLLADA Y_UP -> Z_UP: a +90 deg turn about x, (x, y, z) -> (x, -z, y).
    "Y_UP": np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]]),
    # X_UP -> Z_UP: (x, y, z) -> (-z, y, x).
    "X_UP": np.array([[0.0, 0, -1, 0], [0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1]]),
}

_INDEX = "parts.json"


@dataclass(frozen=True)
class MeshPart:
    """One coloured part of a converted mesh.

    Attributes:
        file: the ``.obj`` file name, relative to the cache folder.
        rgba: its colour, each channel in [0, 1].

    """

    file: str
    rgba: tuple[float, float, float, float]


def cache_root() -> Path:
    """The kinlearn cache folder: ``$KINLEARN_CACHE`` or ``~/.cache/kinlearn``."""
    env = os.environ.get("KINLEARN_CACHE")
    return Path(env).expanduser() if env else Path.home() / ".cache" / "kinlearn"


def resolve_package_uri(uri: str, package_dirs: tuple[Path, ...]) -> Path:
    """The file a URDF mesh ``filename`` names (``package://``, ``file://`` or a path).

    Args:
        uri: the ``filename`` attribute.
        package_dirs: folders in which ``package://<pkg>/...`` is looked up as ``<dir>/<pkg>/...``
            or, for the package folder itself, ``<dir>/...``.

    Raises:
        KinlearnError: no candidate file exists.

    """
    if uri.startswith("file://"):
        path = Path(uri[len("file://"):])
        if path.is_file():
            return path
        raise KinlearnError(f"mesh file {uri!r} not found")
    if not uri.startswith("package://"):
        path = Path(uri)
        if path.is_file():
            return path
        raise KinlearnError(f"mesh file {uri!r} not found")
    rest = uri[len("package://"):]
    pkg, _, sub = rest.partition("/")
    tried = []
    for d in package_dirs:
        for cand in (d / pkg / sub, d / sub, d / rest):
            tried.append(str(cand))
            if cand.is_file():
                return cand
    raise KinlearnError(f"mesh {uri!r} not found (looked in {', '.join(tried[:6])} ...)")


def _mesh_files(urdf_root: ET.Element) -> list[str]:
    files = []
    for vis in urdf_root.iter("visual"):
        mesh = vis.find("geometry/mesh")
        if mesh is not None and mesh.get("filename", "").lower().endswith(".dae"):
            files.append(mesh.get("filename", ""))
    return sorted(set(files))


def _cache_key(sources: dict[str, Path]) -> str:
    h = hashlib.sha256(f"format={FORMAT_VERSION}".encode())
    for uri in sorted(sources):
        h.update(uri.encode())
        h.update(hashlib.sha256(sources[uri].read_bytes()).digest())
    return h.hexdigest()[:16]


def _up_axis(src: Path) -> str:
    """The COLLADA ``<up_axis>`` (default ``Y_UP`` as the COLLADA spec says)."""
    m = re.search(rb"<up_axis>\s*([XYZ]_UP)\s*</up_axis>", src.read_bytes()[:20000])
    return m.group(1).decode() if m else "Y_UP"


def _convert_one(src: Path, out_dir: Path, stem: str) -> list[MeshPart]:
    """Split one COLLADA file into coloured ``.obj`` parts (scene graph transforms applied)."""
    import trimesh  # optional dependency (kinlearn[vision])

    scene = trimesh.load(str(src), force="scene")
    up = _up_axis(src)
    parts: list[MeshPart] = []
    for i, node in enumerate(scene.graph.nodes_geometry):
        transform, geom_name = scene.graph[node]
        geom = scene.geometry[geom_name]
        if not isinstance(geom, trimesh.Trimesh) or len(geom.faces) == 0:
            continue
        mesh = geom.copy()
        mesh.apply_transform(_UP_TO_Z[up] @ transform)
        rgba = (0.6, 0.6, 0.6, 1.0)
        material = getattr(mesh.visual, "material", None)
        color = getattr(material, "baseColorFactor", None)
        if color is None:
            color = getattr(material, "diffuse", None)
        if color is not None:
            c = np.asarray(color, dtype=float).reshape(-1)
            if c.max() > 1.0:
                c = c / 255.0
            rgba = tuple(float(v) for v in (list(c[:3]) + [1.0])[:4])  # type: ignore[assignment]
        # Geometry only: Drake takes the colour from the URDF <material>.
        plain = trimesh.Trimesh(vertices=mesh.vertices, faces=mesh.faces, process=False)
        plain.fix_normals()
        name = f"{stem}_{i}.obj"
        text = trimesh.exchange.obj.export_obj(plain, include_normals=True, include_color=False,
                                               include_texture=False, write_texture=False)
        (out_dir / name).write_text(text, encoding="utf-8")
        parts.append(MeshPart(file=name, rgba=rgba))  # type: ignore[arg-type]
    if not parts:
        raise KinlearnError(f"{src}: no triangle mesh found in the COLLADA file")
    return parts


def convert_meshes(urdf: Path, package_dirs: tuple[Path, ...]
                   ) -> tuple[Path, dict[str, list[MeshPart]]]:
    """Convert every ``.dae`` visual mesh of ``urdf`` into the cache (reused if present).

    Args:
        urdf: the source URDF file.
        package_dirs: where ``package://`` URIs resolve.

    Returns:
        The cache folder and, per mesh URI of the URDF, its parts.

    Raises:
        KinlearnError: a mesh file is missing or cannot be read.

    """
    root = ET.parse(urdf).getroot()
    sources = {uri: resolve_package_uri(uri, package_dirs) for uri in _mesh_files(root)}
    folder = cache_root() / f"icub-meshes-{_cache_key(sources)}"
    index = folder / _INDEX
    if index.is_file():
        return folder, _read_index(index)
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=folder.name + ".tmp-", dir=folder.parent))
    try:
        os.chmod(tmp, 0o777 & ~current_umask())   # a shared cache, not mkdtemp's 0700
        table: dict[str, list[MeshPart]] = {}
        for uri, src in sources.items():
            table[uri] = _convert_one(src, tmp, Path(src).stem)
        data = {uri: [{"file": p.file, "rgba": list(p.rgba)} for p in parts]
                for uri, parts in table.items()}
        (tmp / _INDEX).write_text(json.dumps(data, indent=1), encoding="utf-8")
        try:
            os.rename(tmp, folder)
        except OSError:  # another process finished first: use its copy
            if not index.is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return folder, _read_index(index)


def _read_index(index: Path) -> dict[str, list[MeshPart]]:
    data = json.loads(index.read_text(encoding="utf-8"))
    return {uri: [MeshPart(file=p["file"], rgba=tuple(p["rgba"])) for p in parts]
            for uri, parts in data.items()}


def rewrite_visuals(root: ET.Element, table: dict[str, list[MeshPart]], mesh_dir: Path) -> None:
    """Replace each ``.dae`` visual by its converted parts and drop every ``<collision>``.

    Args:
        root: the URDF's ``<robot>`` element, changed in place.
        table: parts per mesh URI, from :func:`convert_meshes`.
        mesh_dir: folder of the ``.obj`` files (written as absolute paths).

    """
    for link in root.iter("link"):
        for col in link.findall("collision"):
            link.remove(col)
        for vis in link.findall("visual"):
            mesh = vis.find("geometry/mesh")
            if mesh is None or mesh.get("filename") not in table:
                continue
            scale = mesh.get("scale", "1 1 1")
            origin = vis.find("origin")
            pos = list(link).index(vis)
            link.remove(vis)
            for k, part in enumerate(table[mesh.get("filename", "")]):
                new = ET.Element("visual", name=f"{link.get('name')}_visual_{k}")
                if origin is not None:
                    new.append(ET.Element("origin", dict(origin.attrib)))
                geom = ET.SubElement(new, "geometry")
                ET.SubElement(geom, "mesh", filename=str((mesh_dir / part.file).resolve()),
                              scale=scale)
                mat = ET.SubElement(new, "material", name=f"{link.get('name')}_material_{k}")
                ET.SubElement(mat, "color", rgba=" ".join(f"{v:.4f}" for v in part.rgba))
                link.insert(pos + k, new)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically, with the permissions ``open`` would give."""
    atomic_write_bytes(path, text.encode("utf-8"))
