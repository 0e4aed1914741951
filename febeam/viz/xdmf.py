"""XDMF 3 time series of a line structure, written for ParaView's default (Xdmf3) reader.

One file holds one or more *series* (one per decay exponent of a run, say), each a
temporal collection named for what it holds; every time step is a uniform grid with its
own ``Geometry`` and ``Topology`` (the layout ParaView's Xdmf3 reader requires: a line
topology states ``NodesPerElement="2"``), and the point data of that step. Heavy data go
to an HDF5 file beside the ``.xdmf`` (``NAME.h5``, written with h5py; one dataset per
array of a series, each step a slice of it) or, where h5py is missing or asked
for, inline as XML text. Both files are published atomically, the HDF5 file first.

:func:`read_xdmf_series` reads such a file back (for tests and scripts); it
understands exactly what :func:`write_xdmf_series` writes.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from ..io.atomic import atomic_path

#: How heavy data may be stored.
HEAVY_FORMATS = ("auto", "hdf5", "xml")


@dataclass(frozen=True, eq=False)
class XdmfSeries:
    """One time series of point data on the structure.

    Attributes
    ----------
    name : str
        Name shown by ParaView for this block (e.g. ``"omega_i = 15.58 rad/s"``).
    t : ndarray, shape (n_t,)
        Times [s], increasing.
    point_data : dict of str to ndarray
        Arrays of shape (n_t, n_points) (scalars) or (n_t, n_points, 3) (vectors).
    info : dict of str to str
        Written as ``Information`` elements of the series (e.g. ``omega_i``).
    """

    name: str
    t: np.ndarray
    point_data: Mapping[str, np.ndarray]
    info: Mapping[str, str] = field(default_factory=dict)


def _has_h5py() -> bool:
    try:
        import h5py  # noqa: F401
    except ImportError:
        return False
    return True


def _check(points: np.ndarray, lines: np.ndarray, series: Sequence[XdmfSeries]) -> None:
    if points.ndim != 2 or points.shape[1] != 3 or len(points) < 1:
        raise AnalysisError(f"points must have shape (n_points >= 1, 3), got {points.shape}")
    if lines.ndim != 2 or lines.shape[1] != 2 or (lines.size and (lines.min() < 0 or lines.max() >= len(points))):
        raise AnalysisError(f"lines must be (n_lines, 2) indices into the {len(points)} points")
    if not series:
        raise AnalysisError("series must hold at least one XdmfSeries")
    names = [s.name for s in series]
    if len(set(names)) != len(names):
        raise AnalysisError(f"series names must be unique, got {names}")
    for what, text in [("series name", n) for n in names] + [("point data key", k) for s in series
                                                              for k in s.point_data]:
        if not isinstance(text, str) or _CONTROL.search(text):
            raise AnalysisError(f"{what} {text!r} must be text without control characters (XML cannot hold them)")
    for s in series:
        t = np.asarray(s.t, dtype=float)
        if t.ndim != 1 or len(t) < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise AnalysisError(f"series {s.name!r}: t must be a 1-D array of increasing, finite times")
        if not s.point_data:
            raise AnalysisError(f"series {s.name!r} has no point data")
        for key, a in s.point_data.items():
            a = np.asarray(a)
            if a.shape[:2] != (len(t), len(points)) or a.ndim not in (2, 3) or (a.ndim == 3 and a.shape[2] != 3):
                raise AnalysisError(f"series {s.name!r}: point data {key!r} must have shape (n_t, n_points) or "
                                    f"(n_t, n_points, 3) = ({len(t)}, {len(points)}[, 3]), got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise AnalysisError(f"series {s.name!r}: point data {key!r} must be finite")


def _xml_text(a: np.ndarray) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(a)) if a.dtype.kind == "f" else " ".join(
        str(int(v)) for v in np.ravel(a))


def _item(parent, a: np.ndarray, *, h5ref: str | None, text: str | None = None) -> ET.Element:
    kind = "Float" if a.dtype.kind == "f" else "Int"
    d = ET.SubElement(parent, "DataItem", DataType=kind, Precision="8",
                      Dimensions=" ".join(str(n) for n in a.shape), Format="HDF" if h5ref else "XML")
    d.text = h5ref if h5ref else (_xml_text(a) if text is None else text)
    return d


def _slab(parent, full_shape: tuple[int, ...], k: int, h5ref: str) -> None:
    """An HDF DataItem selecting step ``k`` of an (n_t, ...) dataset.

    The selection is written as Xdmf 3's own HDF5 controller does,
    ``file.h5:/path|start:stride:count:dataspace`` (each a space-separated list): the form
    ParaView's Xdmf3 reader reads. (It skips the ``ItemType="HyperSlab"`` form of the XDMF 2
    documentation: "Skipping unrecognized array type".)
    """
    rest = full_shape[1:]
    fields = ([k] + [0] * len(rest), [1] * len(full_shape), [1, *rest], list(full_shape))
    d = ET.SubElement(parent, "DataItem", DataType="Float", Precision="8", Dimensions=" ".join(map(str, rest)),
                      Format="HDF")
    d.text = h5ref + "|" + ":".join(" ".join(map(str, f)) for f in fields)


def _step_content(grid, k, tk, data: Mapping[str, np.ndarray], h5name: str | None, j: int) -> None:
    """The ``Time`` and ``Attribute`` children of step ``k`` (time ``tk`` [s]) of series ``j``.

    ``k`` and ``tk`` may be the stand-ins of :func:`_later_steps` (strings); the inline data of
    such a step is then the stand-in :data:`_FIELD`.
    """
    ET.SubElement(grid, "Time", Value=tk if isinstance(tk, str) else repr(float(tk)))
    for key, a in data.items():
        att = ET.SubElement(grid, "Attribute", Name=key, AttributeType="Vector" if a.ndim == 3 else "Scalar",
                            Center="Node")
        if h5name is not None:
            _slab(att, a.shape, k, f"{h5name}:/series_{j}/{key}")
        else:
            _item(att, a[0], h5ref=None, text=_FIELD if isinstance(k, str) else _xml_text(a[k]))


#: Stand-ins of a step's index, time and inline data in the template of :func:`_later_steps`: control
#: characters, which XML text cannot hold (:func:`_check` refuses them in names and keys).
_STEP, _TIME, _FIELD = "\x01k\x01", "\x01t\x01", "\x01data\x01"
_CONTROL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f]")


def _later_steps(t: np.ndarray, data: Mapping[str, np.ndarray], h5name: str | None, j: int) -> str:
    """The text of steps 1..n-1 of series ``j``, as ElementTree writes them (one element per line).

    One step is built and serialised once, with stand-ins for its index, time and inline data, and
    every step is that template filled in: the same text, byte for byte, as serialising each step
    (3000 steps: milliseconds instead of about a second).
    """
    g = ET.Element("Grid", Name=f"series_{j}_step_{_STEP}", GridType="Uniform")
    # an absolute path: a descendant search (//Grid[@Name=...]) makes ParaView quadratic in the steps
    ET.SubElement(g, "xi:include", xpointer=f"xpointer(/Xdmf/Domain/Grid[{j + 1}]/Grid[1]"
                                            "/*[self::Topology or self::Geometry])")
    _step_content(g, _STEP, _TIME, data, h5name, j)
    ET.indent(g, space="")
    parts = (ET.tostring(g, encoding="unicode") + "\n").split("\x01")
    fmt = "%s".join(p.replace("%", "%%") for p in parts[0::2])
    slots = parts[1::2]
    steps = range(1, len(t))
    inline = iter([[_xml_text(a[k]) for k in steps] for a in data.values()] if h5name is None else [])
    columns = {"k": [str(k) for k in steps], "t": [repr(x) for x in np.asarray(t[1:], dtype=float).tolist()]}
    # the data stand-ins come in the order of the keys, one per attribute
    out = [fmt % values for values in zip(*(columns[slot] if slot != "data" else next(inline) for slot in slots))]
    return "".join(out)[:-1]


def write_xdmf_series(path: str | os.PathLike, points: np.ndarray, lines: np.ndarray,
                      series: Sequence[XdmfSeries], *, heavy: str = "auto",
                      info: Mapping[str, str] | None = None) -> Path:
    """Write line-structure time series as one XDMF 3 file (and its HDF5 heavy data).

    Parameters
    ----------
    path : str or path-like
        The ``.xdmf`` file; with HDF5 heavy data, ``<stem>.h5`` is written beside it.
    points : array_like, shape (n_points, 3)
        Point coordinates [m].
    lines : array_like of int, shape (n_lines, 2)
        Two-node line cells (indices into ``points``); none (shape (0, 2)) writes the
        points as vertices (a single mass).
    series : sequence of XdmfSeries
        One temporal collection each, in the order given.
    heavy : {"auto", "hdf5", "xml"}
        Where the arrays go: ``"hdf5"`` (needs h5py), ``"xml"`` (inline text, one
        self-contained file), ``"auto"`` (HDF5 when h5py is installed).
    info : dict of str to str, optional
        ``Information`` elements of the domain (what made the file, units).

    Returns
    -------
    Path
        The ``.xdmf`` file written.
    """
    path = Path(path)
    if path.suffix != ".xdmf":
        raise AnalysisError(f"path must end in .xdmf, got {str(path)!r}")
    if heavy not in HEAVY_FORMATS:
        raise AnalysisError(f"heavy must be one of {HEAVY_FORMATS}, got {heavy!r}")
    use_h5 = heavy == "hdf5" or (heavy == "auto" and _has_h5py())
    if use_h5 and not _has_h5py():
        raise AnalysisError("heavy='hdf5' needs h5py (pip install h5py); use heavy='xml' for inline data")
    points = np.asarray(points, dtype=float)
    lines = np.asarray(lines, dtype=np.int64)
    _check(points, lines, series)
    h5name = path.with_suffix(".h5").name
    if _CONTROL.search(h5name):
        raise AnalysisError(f"path {str(path)!r} must not hold control characters (XML cannot hold them)")
    if len(lines):
        cells, topo_type, per = lines, "Polyline", "2"
    else:  # a single mass: its points as vertices
        cells, topo_type, per = np.arange(len(points), dtype=np.int64)[:, None], "Polyvertex", "1"

    root = ET.Element("Xdmf", {"Version": "3.0", "xmlns:xi": "http://www.w3.org/2001/XInclude"})
    domain = ET.SubElement(root, "Domain")
    for key, value in (info or {}).items():
        ET.SubElement(domain, "Information", Name=str(key), Value=str(value))
    arrays: dict[str, np.ndarray] = {"/geometry": points, "/topology": cells}
    steps: dict[str, str] = {}  # the placeholder element of each collection -> the text of its steps 1..n-1
    for j, s in enumerate(series):
        for key, value in s.info.items():  # in the domain: readers count a collection's children as its steps
            ET.SubElement(domain, "Information", Name=f"series_{j}.{key}", Value=str(value))
        coll = ET.SubElement(domain, "Grid", Name=s.name, GridType="Collection", CollectionType="Temporal")
        t = np.asarray(s.t, dtype=float)
        data = {key: np.asarray(a, dtype=float) for key, a in s.point_data.items()}
        for key, a in data.items():
            arrays[f"/series_{j}/{key}"] = a
        # the first step holds the mesh; the others include it (XInclude, as ParaView reads it)
        g = ET.SubElement(coll, "Grid", Name=f"series_{j}_mesh", GridType="Uniform")
        topo = ET.SubElement(g, "Topology", TopologyType=topo_type, NodesPerElement=per,
                             NumberOfElements=str(len(cells)))
        _item(topo, cells, h5ref=f"{h5name}:/topology" if use_h5 else None)
        geo = ET.SubElement(g, "Geometry", GeometryType="XYZ")
        _item(geo, points, h5ref=f"{h5name}:/geometry" if use_h5 else None)
        _step_content(g, 0, t[0], data, h5name if use_h5 else None, j)
        if len(t) > 1:
            tag = f"febeam-steps-{j}"
            ET.SubElement(coll, tag)
            steps[f"<{tag} />"] = _later_steps(t, data, h5name if use_h5 else None, j)
    ET.indent(root, space="")  # one element per line, no indentation (files of thousands of steps)
    text = ET.tostring(root, encoding="unicode")
    for placeholder, body in steps.items():
        text = text.replace(placeholder, body, 1)
    text = '<?xml version="1.0"?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n' + text

    if use_h5:
        import h5py

        # the .h5 is published first: a reader never meets an .xdmf whose heavy data are missing
        with atomic_path(path.with_suffix(".h5"), suffix=".h5") as h5tmp:
            with h5py.File(h5tmp, "w") as f:
                for key, a in arrays.items():
                    f.create_dataset(key, data=a)
    with atomic_path(path, suffix=".xdmf") as tmp:
        Path(tmp).write_text(text, encoding="utf-8")
    return path


def _read_item(item: ET.Element, folder: Path) -> np.ndarray:
    dims = [int(n) for n in item.get("Dimensions").split()]
    dtype = float if item.get("DataType", "Float") == "Float" else np.int64
    if item.get("Format") == "HDF":
        import h5py

        ref, _, sel = item.text.strip().partition("|")
        name, key = ref.split(":", 1)
        with h5py.File(folder / name, "r") as f:
            a = np.asarray(f[key], dtype=dtype)
        if sel:
            start, stride, count, _ = (np.array(v.split(), dtype=int) for v in sel.split(":"))
            a = a[tuple(slice(s0, s0 + st * c, st) for s0, st, c in zip(start, stride, count))]
        return a.reshape(dims)
    return np.array(item.text.split(), dtype=dtype).reshape(dims)


def read_xdmf_series(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray, list[XdmfSeries], dict]:
    """Read a file written by :func:`write_xdmf_series`.

    Parameters
    ----------
    path : str or path-like
        The ``.xdmf`` file.

    Returns
    -------
    points : ndarray, shape (n_points, 3)
    lines : ndarray, shape (n_lines, 2)
    series : list of XdmfSeries
    info : dict
        The domain's ``Information`` elements.
    """
    path = Path(path)
    root = ET.parse(path).getroot()
    domain = root.find("Domain")
    info_all = {e.get("Name"): e.get("Value") for e in domain.findall("Information")}
    info = {k: v for k, v in info_all.items() if not k.startswith("series_")}
    points = lines = None
    out = []
    for j, coll in enumerate(domain.findall("Grid")):
        prefix = f"series_{j}."
        s_info = {k[len(prefix):]: v for k, v in info_all.items() if k.startswith(prefix)}
        t, data = [], {}
        for g in coll.findall("Grid"):
            t.append(float(g.find("Time").get("Value")))
            if points is None:
                points = _read_item(g.find("Geometry").find("DataItem"), path.parent)
                lines = _read_item(g.find("Topology").find("DataItem"), path.parent)
            for att in g.findall("Attribute"):
                data.setdefault(att.get("Name"), []).append(_read_item(att.find("DataItem"), path.parent))
        out.append(XdmfSeries(coll.get("Name"), np.array(t), {k: np.array(v) for k, v in data.items()}, s_info))
    return points, lines, out, info
