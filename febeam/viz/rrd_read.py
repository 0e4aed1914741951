"""Read a febeam .rrd recording back into numpy (for tests and scripts).

Uses only ``rerun.chunk.RrdReader`` and pyarrow (no viewer, no DataFusion).
The file must be finalised (the writer disconnected), which
:func:`febeam.viz.rerun_log.open_recording` guarantees.
"""

from __future__ import annotations

import math
import os

import numpy as np


def _reader(path: str | os.PathLike):
    from rerun.chunk import RrdReader

    return RrdReader(str(path))


def entity_paths(path: str | os.PathLike) -> list[str]:
    """Every entity path in the recording, e.g. ``['/beam/undeformed', ...]``."""
    return list(_reader(path).store().schema().entity_paths())


def timelines(path: str | os.PathLike) -> list[str]:
    """Names of the timelines (index columns) of the recording."""
    return [str(ix).removeprefix("Index(timeline:").removesuffix(")") for ix in _reader(path).store().schema().index_columns()]


def n_blueprints(path: str | os.PathLike) -> int:
    """Number of blueprints stored in the file (a febeam recording holds one)."""
    return len(_reader(path).blueprints())


def component_table(path: str | os.PathLike, entity: str, component: str, *,
                    timeline: str | None = None, static: bool = False):
    """Rows of one component of one entity, as a pyarrow Table.

    Parameters
    ----------
    path : str or path-like
        The .rrd file.
    entity : str
        Exact entity path, e.g. ``"/response/x/omega_i_0"``.
    component : str
        Component column, e.g. ``"Scalars:scalars"``.
    timeline : str, optional
        Sort the rows by this timeline and keep its column.
    static : bool
        Read the static rows instead of the temporal ones.

    Returns
    -------
    pyarrow.Table
        Columns ``component`` (and ``timeline``); every cell is a list (a batch).
    """
    import pyarrow as pa

    chunks = (_reader(path).stream()
              .filter(content=entity, is_static=static, components=component)
              .to_chunks())
    cols = [component] if timeline is None else [timeline, component]
    tables = []
    for c in chunks:
        if c.entity_path != entity:
            continue
        tbl = pa.Table.from_batches([c.to_record_batch()])
        if all(col in tbl.column_names for col in cols):
            tables.append(tbl.select(cols))
    if not tables:
        raise KeyError(f"no {'static' if static else 'temporal'} {component!r} rows for entity {entity!r} in {path}")
    out = pa.concat_tables(tables)
    return out.sort_by(timeline) if timeline is not None else out


def _index_values(column) -> np.ndarray:
    import pyarrow as pa

    col = column.combine_chunks()
    if pa.types.is_duration(col.type):
        return col.cast(pa.int64()).to_numpy() * 1e-9
    return col.to_numpy()


def scalars(path: str | os.PathLike, entity: str, timeline: str = "time") -> tuple[np.ndarray, np.ndarray]:
    """A scalar series: (index, values).

    Returns
    -------
    index : ndarray, shape (n,)
        Times [s] for a duration timeline such as ``time``; integers for a sequence.
    values : ndarray, shape (n,) or (n, k)
        The logged values (float64, exact); k > 1 when rows hold several scalars.
    """
    tbl = component_table(path, entity, "Scalars:scalars", timeline=timeline)
    cells = tbl["Scalars:scalars"].combine_chunks()
    lengths = cells.value_lengths().to_numpy()
    values = cells.flatten().to_numpy()
    if len(lengths) and np.all(lengths == lengths[0]) and lengths[0] > 1:
        values = values.reshape(len(lengths), int(lengths[0]))
    return _index_values(tbl[timeline]), values


def _strip_component(path, entity: str, static: bool) -> str:
    for comp in ("LineStrips2D:strips", "LineStrips3D:strips"):
        try:
            component_table(path, entity, comp, static=static)
            return comp
        except KeyError:
            continue
    raise KeyError(f"no {'static' if static else 'temporal'} line strips for entity {entity!r} in {path}")


def line_strips(path: str | os.PathLike, entity: str, timeline: str | None = "frame") -> tuple[np.ndarray | None, np.ndarray]:
    """Line strips of an entity (2-D or 3-D): (index, points) with one strip per row.

    Parameters
    ----------
    timeline : str or None
        Timeline of an animated entity; ``None`` reads the static rows.
    path : str or PathLike
        The .rrd file.
    entity : str
        Entity path of the line strips.

    Returns
    -------
    index : ndarray, shape (n_rows,) or None
        Timeline values (None for static rows).
    points : ndarray, shape (n_rows, n_points, 2 or 3)
        Coordinates (float32 in the file) of the first strip of each row.
    """
    static = timeline is None
    comp = _strip_component(path, entity, static)
    tbl = component_table(path, entity, comp, timeline=timeline, static=static)
    rows = tbl[comp].to_pylist()
    pts = np.array([row[0] for row in rows], dtype=float)
    return (None if static else _index_values(tbl[timeline])), pts


def deflection(path: str | os.PathLike, key: str, timeline: str = "frame",
               origin: str = "/beam") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The animated deflection of one simulation as drawn, undone from its 2-D lane.

    Parameters
    ----------
    path : str or PathLike
        The .rrd file.
    key : str
        Simulation key, e.g. ``"omega_i_0"``.
    timeline : str
        ``"frame"`` or ``"time"``.
    origin : str
        Entity path of the beam.

    Returns
    -------
    index : ndarray, shape (n_frames,)
        Frame numbers or times [s].
    x : ndarray, shape (n_points,)
        Positions along the structure [m].
    w : ndarray, shape (n_frames, n_points)
        Drawn (scaled) deflection [m]: ``lane - y`` (the 2-D view's y axis points down).
    """
    index, pts = line_strips(path, f"{origin}/deflection/{key}", timeline=timeline)
    _, rest = line_strips(path, f"{origin}/undeformed/{key}", timeline=None)
    return index, pts[0, :, 0], rest[0, 0, 1] - pts[:, :, 1]


def blueprint(path: str | os.PathLike) -> dict[str, dict]:
    """The stored blueprint: {blueprint entity path: {component: value}} (last value of each).

    Views are ``/view/<id>`` (``ViewBlueprint:class_identifier``, ``...:display_name``,
    ``...:space_origin``) with properties below them (``/view/<id>/TimeAxis``,
    ``/view/<id>/VisualBounds2D``, ...); the time panel is ``/time_panel``.
    """
    import pyarrow as pa

    reader = _reader(path)
    stores = reader.blueprints()
    if not stores:
        raise KeyError(f"{path} holds no blueprint")
    out: dict[str, dict] = {}
    for c in reader.stream(store=stores[0]).to_chunks():
        tbl = pa.Table.from_batches([c.to_record_batch()])
        comps = out.setdefault(c.entity_path, {})
        for name in tbl.column_names:
            if ":" in name and not name.startswith("rerun."):
                cells = [v for v in tbl[name].to_pylist() if v is not None]
                if cells:
                    comps[name] = cells[-1][0] if isinstance(cells[-1], list) and len(cells[-1]) == 1 else cells[-1]
    return out


def blueprint_views(path: str | os.PathLike) -> list[dict]:
    """The views of the stored blueprint, each a dict: ``kind``, ``name``, ``origin`` and its properties.

    Properties are keyed by component, e.g. ``"TimeAxis:view_range"`` (a dict
    ``{"start": ns, "end": ns}`` on a duration timeline, a sequence number
    otherwise) or ``"VisualBounds2D:range"``.
    """
    views = _views_with_ids(blueprint(path))
    for v in views:
        del v["id"]
    return views


def view_rects(path: str | os.PathLike, width: float, height: float, *, top: float = 0.0,
               bottom: float = 0.0) -> list[dict]:
    """Where the stored blueprint puts each view in a window, from its containers' kinds and shares.

    Horizontal and vertical containers split their rectangle by their shares
    (equal without); a grid fills ``grid_columns`` columns row by row, in equal
    cells; every tab of a tab container gets the container's rectangle.  The
    few pixels between panels are left out.

    Parameters
    ----------
    path : str or path-like
        The .rrd file.
    width, height : float
        Size of the viewer's window [px].
    top, bottom : float
        Rows of the window not given to the views [px]: the viewer's top bar,
        its time panel.

    Returns
    -------
    list of dict
        The views of :func:`blueprint_views`, each with ``rect`` = (x, y, w, h) [px].
    """
    import uuid

    bp = blueprint(path)
    views = {v.pop("id"): v for v in _views_with_ids(bp)}
    root = "container/" + str(uuid.UUID(bytes=bytes(bp["/viewport"]["ViewportBlueprint:root_container"])))
    out = []

    def place(item: str, x: float, y: float, w: float, h: float) -> None:
        if item.startswith("view/"):
            out.append({**views[item], "rect": (x, y, w, h)})
            return
        comps = bp["/" + item]
        kids = list(comps.get("ContainerBlueprint:contents", []))
        kind = comps["ContainerBlueprint:container_kind"]
        if not kids:
            return
        if kind == 1:  # tabs
            for k in kids:
                place(k, x, y, w, h)
        elif kind in (2, 3):  # horizontal, vertical
            shares = comps.get("ContainerBlueprint:col_shares" if kind == 2 else "ContainerBlueprint:row_shares")
            shares = np.asarray(shares if shares else [1.0] * len(kids), dtype=float)[:len(kids)]
            edges = np.concatenate([[0.0], np.cumsum(shares) / shares.sum()])
            for k, a, b in zip(kids, edges[:-1], edges[1:]):
                if kind == 2:
                    place(k, x + a * w, y, (b - a) * w, h)
                else:
                    place(k, x, y + a * h, w, (b - a) * h)
        elif kind == 4:  # grid
            cols = int(comps.get("ContainerBlueprint:grid_columns") or math.ceil(math.sqrt(len(kids))))
            rows = math.ceil(len(kids) / cols)
            for i, k in enumerate(kids):
                r, c = divmod(i, cols)
                place(k, x + c * w / cols, y + r * h / rows, w / cols, h / rows)
        else:
            raise KeyError(f"container {item} of unknown kind {kind}")

    place(root, 0.0, float(top), float(width), float(height) - top - bottom)
    return out


def _views_with_ids(bp: dict[str, dict]) -> list[dict]:
    views = []
    for ent, comps in bp.items():
        if ent.startswith("/view/") and ent.count("/") == 2 and "ViewBlueprint:class_identifier" in comps:
            view = {"id": ent[1:], "kind": comps["ViewBlueprint:class_identifier"],
                    "name": comps.get("ViewBlueprint:display_name"), "origin": comps.get("ViewBlueprint:space_origin")}
            for sub, props in bp.items():
                if sub.startswith(ent + "/"):
                    view.update(props)
            views.append(view)
    return views


def static_text(path: str | os.PathLike, entity: str) -> str:
    """The text of a static ``TextDocument``."""
    tbl = component_table(path, entity, "TextDocument:text", static=True)
    return tbl["TextDocument:text"].to_pylist()[-1][0]


def static_values(path: str | os.PathLike, entity: str, component: str) -> list:
    """The last static value of an arbitrary component (e.g. ``"deflection_scale"``), as a list."""
    tbl = component_table(path, entity, component, static=True)
    return tbl[component].to_pylist()[-1]


def bar_chart(path: str | os.PathLike, entity: str) -> tuple[np.ndarray, np.ndarray]:
    """A static ``BarChart``: (abscissa, values)."""
    vals = component_table(path, entity, "BarChart:values", static=True)["BarChart:values"].to_pylist()[-1][0]
    absc = component_table(path, entity, "BarChart:abscissa", static=True)["BarChart:abscissa"].to_pylist()[-1][0]
    return np.asarray(absc["buffer"], dtype=float), np.asarray(vals["buffer"], dtype=float)


def verify(path: str | os.PathLike, name: str | os.PathLike | None = None, *, decode: bool = True) -> None:
    """Check that the .rrd file at ``path`` is complete and every chunk in it decodes; raise otherwise.

    Reads the file back with ``RrdReader``: its footer and manifest must be
    there (a truncated file has none) and, with ``decode``, the whole stream
    must decode.  A
    file sink only logs a write error (a full disk), so a recording is checked
    this way before it is published under its final name.  (``rerun rrd
    verify`` checks the same and more, but takes seconds of CPU for a few MB;
    this takes tens of milliseconds.)

    Parameters
    ----------
    path : str or path-like
        The .rrd file.
    name : str or path-like, optional
        The name the caller shows for it in the error (default ``path``).
    decode : bool
        Also decode every chunk (tens of milliseconds for a few MB); without
        it only the footer and manifest are read (a few milliseconds), which
        is enough for bytes written by one call that raises on a short write.

    Raises
    ------
    febeam.errors.RecordError
        If the file is truncated, damaged or cannot be loaded.
    """
    import warnings

    from ..errors import RecordError

    shown = str(path if name is None else name)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the reader's own warning about a missing footer: we raise instead
            reader = _reader(path)
            reader.store()  # needs the footer and manifest
            if decode:
                reader.stream().collect()  # decodes every chunk
    except Exception as exc:  # any failure to read it back means the file is not a complete recording
        why = " ".join(str(exc).split()).replace(str(path), shown)
        raise RecordError(f"{shown}: the Rerun recording is incomplete or damaged (a full disk?), not written: "
                          f"{why}") from None
