"""Time-series records: the one format febeam writes and reads (``simulate --out``, ``run``, ``qeff``).

A :class:`Record` is a sampled time grid ``t`` [s], named channels on it
(each with a unit), and what produced them: the decay exponent omega_i
[rad/s], the signal kind, what was applied and where, and free metadata.

File layouts (every file febeam writes, :func:`read_records` reads back):

``.npz`` (numpy's npz, a zip of ``.npy`` arrays, each deflated where that pays; read with ``allow_pickle=False``)
    One record: the key ``format`` (``"febeam.record/1"``), the 1-D arrays
    ``t`` and one per channel, the metadata as 0-d arrays (``omega_i``,
    ``signal``, ``excitation``, ``where`` and the free entries) and the
    units as 0-d strings ``unit.<channel>``.  Several records (``febeam run``,
    one per omega_i): the same keys under the prefixes ``run0/``,
    ``run1/``, ... in the order run, beside the root key ``format``.
    A plain npz of 1-D arrays (with ``t``) and 0-d metadata is read too.
``.csv`` (one record)
    ``# key = value`` lines (``format``, the metadata, ``unit.<channel>``),
    then a header row of channel names (``t`` first) and one row per sample.
    Text values that would read as a number are written in JSON quotes.

By convention a channel ``target_<name>`` holds the target signal
e^(omega_i t) of channel ``<name>`` (section 2.2), computed without the
underflow of the physical one.
"""

from __future__ import annotations

import io
import json
import math
import re
import time
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..errors import RecordError
from .atomic import atomic_path, write_text

#: Written into every file as ``format``; a file naming another version is refused.
FORMAT = "febeam.record/1"
#: Prefix of a channel holding the target signal e^(omega_i t) of another channel.
TARGET_PREFIX = "target_"
#: Prefix of the keys holding the units of the channels.
UNIT_PREFIX = "unit."
#: Prefix (followed by 0, 1, ...) of the records of a file holding several.
RECORD_PREFIX = "run"
#: Relative distance within which :func:`read_record` takes a record's omega_i for the one asked for.
OMEGA_I_MATCH = 1e-3

_FIELDS = ("omega_i", "signal", "excitation", "where")
_RESERVED = ("format", "t", *_FIELDS)
_BAD_NAME = re.compile(r"[/,=\n\r#]|^\s|\s$")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-]?(inf|nan)$", re.IGNORECASE)


def _check_name(what: str, name) -> str:
    if not isinstance(name, str) or not name or _BAD_NAME.search(name):
        raise RecordError(f"{what} name must be a non-empty string without '/', ',', '=', '#', line breaks or "
                          f"surrounding blanks, got {name!r}")
    return name


def _column(name: str, values, n: int | None) -> np.ndarray:
    """``values`` as a read-only 1-D float array, or a RecordError naming the column."""
    a = np.asarray(values)
    if a.ndim != 1:
        raise RecordError(f"column {name!r} must be 1-D (one value per sample), got shape {a.shape}")
    if np.iscomplexobj(a):
        raise RecordError(f"column {name!r} is complex; a record holds real signals")
    if a.dtype.kind not in "biuf":
        raise RecordError(f"column {name!r} must hold numbers, got dtype {a.dtype}")
    a = np.array(a, dtype=float)
    if n is not None and a.size != n:
        raise RecordError(f"column {name!r} has {a.size} values for {n} times")
    bad = ~np.isfinite(a)
    if bad.any():
        k = int(np.argmax(bad))
        raise RecordError(f"column {name!r} holds {int(bad.sum())} non-finite values (first {a[k]} at sample {k})")
    a.setflags(write=False)
    return a


def _meta_value(key: str, v):
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, bool) or isinstance(v, (int, str)):
        return v
    if isinstance(v, float):
        if not math.isfinite(v):
            raise RecordError(f"metadata {key!r} must be finite, got {v!r}")
        return v
    raise RecordError(f"metadata {key!r} must be a string, integer, float or bool, got {v!r} ({type(v).__name__})")


@dataclass(frozen=True, eq=False)
class Record:
    """A sampled time series: times, named channels with units, and what produced them.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Sample times [s], strictly increasing (read-only).
    channels : mapping of str to ndarray, shape (n_t,)
        The signals by name, in order (read-only), e.g. ``"load"`` [N] and
        ``"tip_displacement"`` [m].
    units : mapping of str to str
        Unit of each channel (``""`` when unknown); ``t`` is always in s.
    omega_i : float or None
        Decay exponent of the applied excitation F = e^(-omega_i t) f [rad/s].
    signal : str or None
        ``"burst"`` or ``"cf"`` (continuous drive), when known.
    excitation : str or None
        What was applied: ``"force"`` or ``"base"`` (support acceleration).
    where : str or None
        Where it was applied (``"tip"``, a position [m], a DOF label).
    meta : mapping of str to str, int, float or bool
        Everything else (model, omega0 [rad/s], cycles, amplitude, method...).
    """

    t: np.ndarray
    channels: Mapping[str, np.ndarray]
    units: Mapping[str, str] = field(default_factory=dict)
    omega_i: float | None = None
    signal: str | None = None
    excitation: str | None = None
    where: str | None = None
    meta: Mapping[str, str | int | float | bool] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = _column("t", self.t, None)
        if t.size < 2:
            raise RecordError(f"column 't' needs at least 2 samples, got {t.size}")
        if not np.all(np.diff(t) > 0):
            raise RecordError("column 't' must be strictly increasing")
        if not isinstance(self.channels, Mapping) or not self.channels:
            raise RecordError("a record needs at least one channel besides t")
        chans = {}
        for name, v in self.channels.items():
            _check_name("channel", name)
            if name in _RESERVED or name.startswith(UNIT_PREFIX):
                raise RecordError(f"channel name {name!r} is reserved ({', '.join(_RESERVED)}, {UNIT_PREFIX}*)")
            chans[name] = _column(name, v, t.size)
        units = {}
        for name, u in dict(self.units).items():
            if name != "t" and name not in chans:
                raise RecordError(f"unit given for {name!r}, which is not a channel ({', '.join(chans)})")
            if not isinstance(u, str) or "\n" in u:
                raise RecordError(f"unit of {name!r} must be a one-line string, got {u!r}")
            if name == "t" and u != "s":
                raise RecordError(f"t is in s, got unit {u!r}")
            if name != "t":
                units[name] = u
        omega_i = None if self.omega_i is None else _meta_value("omega_i", self.omega_i)
        if omega_i is not None and (isinstance(omega_i, (bool, str))):
            raise RecordError(f"omega_i must be a number [rad/s], got {self.omega_i!r}")
        for key in ("signal", "excitation", "where"):
            v = getattr(self, key)
            if v is not None and not isinstance(v, str):
                raise RecordError(f"{key} must be a string, got {v!r}")
        meta = {}
        for key, v in dict(self.meta).items():
            _check_name("metadata", key)
            if key in _RESERVED or key in chans or key.startswith(UNIT_PREFIX):
                raise RecordError(f"metadata key {key!r} clashes with a field or a channel")
            meta[key] = _meta_value(key, v)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "channels", MappingProxyType(chans))
        object.__setattr__(self, "units", MappingProxyType(units))
        object.__setattr__(self, "omega_i", None if omega_i is None else float(omega_i))
        object.__setattr__(self, "meta", MappingProxyType(meta))

    @property
    def names(self) -> tuple[str, ...]:
        """Channel names, in order."""
        return tuple(self.channels)

    @property
    def dt(self) -> float:
        """First sampling interval t[1] - t[0] [s]."""
        return float(self.t[1] - self.t[0])

    @property
    def duration(self) -> float:
        """t[-1] - t[0] [s]."""
        return float(self.t[-1] - self.t[0])

    def unit(self, name: str) -> str:
        """Unit of channel ``name`` (``"s"`` for ``t``, ``""`` when not recorded)."""
        if name == "t":
            return "s"
        self[name]
        return self.units.get(name, "")

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.t
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel {name!r}; channels are {', '.join(self.channels)}") from None

    def __repr__(self) -> str:
        chans = ", ".join(f"{k} [{self.units.get(k) or '?'}]" for k in self.channels)
        wi = "" if self.omega_i is None else f", omega_i={self.omega_i:.6g} rad/s"
        sig = "" if self.signal is None else f", signal={self.signal!r}"
        return f"Record({self.t.size} samples at dt={self.dt:.4g} s{wi}{sig}; {chans})"


# ---------------------------------------------------------------- writing
def _entries(record: Record) -> dict:
    """The metadata of ``record`` as one flat dict (fields, free entries, units), None left out."""
    out = {"format": FORMAT}
    for key in _FIELDS:
        v = getattr(record, key)
        if v is not None:
            out[key] = v
    out.update(record.meta)
    out[UNIT_PREFIX + "t"] = "s"
    out.update({UNIT_PREFIX + k: u for k, u in record.units.items()})
    return out


def write_records(path: str | Path, records: Sequence[Record]) -> Path:
    """Write one or several records to ``path`` atomically (see the module docstring); return the path.

    Parameters
    ----------
    path : str or Path
        ``.npz`` (any number of records) or ``.csv`` (exactly one).
    records : sequence of Record

    Returns
    -------
    Path
    """
    path = Path(path)
    records = list(records)
    if not records or not all(isinstance(r, Record) for r in records):
        raise RecordError(f"{path}: write_records needs a non-empty sequence of Record, got {records!r}")
    if path.suffix == ".csv":
        if len(records) != 1:
            raise RecordError(f"{path}: a .csv file holds one record, got {len(records)}; write .npz")
        write_text(path, _csv_text(records[0]))
        return path
    if path.suffix != ".npz":
        raise RecordError(f"{path}: a record file must end in .npz or .csv, got {path.suffix!r}")
    arrays: dict[str, np.ndarray] = {"format": np.array(FORMAT)}
    for k, rec in enumerate(records):
        prefix = "" if len(records) == 1 else f"{RECORD_PREFIX}{k}/"
        arrays[prefix + "t"] = rec.t
        arrays.update({prefix + name: v for name, v in rec.channels.items()})
        arrays.update({prefix + key: np.array(v) for key, v in _entries(rec).items() if key != "format"})
    with atomic_path(path, suffix=".npz") as tmp:
        _write_npz(tmp, arrays)
    return path


#: A column is deflated in the npz when a sample of it deflates to at most this fraction of its size.
DEFLATE_WORTH = 0.8


def _deflates(a: np.ndarray) -> bool:
    """Whether deflating ``a`` pays: tried on up to 8 evenly spread 4 KiB pieces of its bytes.

    A simulated response (float64 whose low mantissa bits are noise) deflates to about 96 % at three
    times the cost of writing it; a load that is zero after its burst, or a time grid, to 2-40 %.
    """
    raw = memoryview(np.ascontiguousarray(a)).cast("B")
    piece, n = 4096, 8
    if len(raw) > piece * n:
        starts = np.linspace(0, len(raw) - piece, n).astype(int)
        raw = b"".join(raw[s:s + piece] for s in starts)
    return len(raw) > 0 and len(zlib.compress(raw, 1)) <= DEFLATE_WORTH * len(raw)


def _write_npz(path, arrays: Mapping[str, np.ndarray]) -> None:
    """An npz archive as ``numpy.savez`` writes it (a zip of ``<key>.npy``), each member deflated only if it pays.

    ``numpy.savez_compressed`` deflates every member; most of a record's bytes are incompressible
    samples, whose deflating took most of the time of writing a run's record (0.4 s for 12 MB)
    and saved 4 %; the rest deflate at level 1 (zlib's fastest: 3 % larger than its default level,
    several times faster on a time grid).  Any npz reader reads both kinds of member.
    """
    import zipfile  # here, not at import: a run starts without it

    with zipfile.ZipFile(path, "w", allowZip64=True) as zf:
        for key, value in arrays.items():
            value = np.asanyarray(value)
            buf = io.BytesIO()
            np.lib.format.write_array(buf, value, allow_pickle=False)
            deflate = value.size > 1 and _deflates(value)
            info = zipfile.ZipInfo(key + ".npy", date_time=time.localtime()[:6])
            zf.writestr(info, buf.getbuffer(), compress_type=zipfile.ZIP_DEFLATED if deflate else zipfile.ZIP_STORED,
                        compresslevel=1 if deflate else None)


def write_record(path: str | Path, record: Record) -> Path:
    """Write ``record`` to ``path`` (``.npz`` or ``.csv``) atomically; return the path.

    Parameters
    ----------
    path : str or Path
        Destination; its folder must exist.
    record : Record

    Returns
    -------
    Path
    """
    return write_records(path, [record])


def _encode(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    plain = "\n" not in v and "\r" not in v and v == v.strip() and _decode(v) == v
    return v if plain else json.dumps(v)


def _decode(text: str):
    if text.startswith('"'):
        try:
            return json.loads(text)
        except json.JSONDecodeError:
            return text
    if text in ("true", "false"):
        return text == "true"
    if re.fullmatch(r"[+-]?\d+", text):
        return int(text)
    if _NUMBER.match(text):
        return float(text)
    return text


def _csv_text(record: Record) -> str:
    buf = io.StringIO()
    for key, v in _entries(record).items():
        buf.write(f"# {key} = {_encode(v)}\n")
    buf.write(",".join(("t", *record.channels)) + "\n")
    np.savetxt(buf, np.column_stack([record.t, *record.channels.values()]), delimiter=",", fmt="%.17g")
    return buf.getvalue()


# ---------------------------------------------------------------- reading
def read_records(path: str | Path) -> tuple[Record, ...]:
    """Every record in a ``.npz`` or ``.csv`` file (see the module docstring).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    tuple of Record
        In file order (one for a CSV file).

    Raises
    ------
    RecordError
        On a file that is not a record: missing ``t``, a 2-D, complex or
        non-finite column, a truncated or pickled npz, a malformed CSV row;
        the message names the file and the column.
    FileNotFoundError
        If ``path`` does not exist.
    """
    path = Path(path)
    if path.suffix == ".npz":
        groups = _read_npz(path)
    elif path.suffix == ".csv":
        groups = {"": _read_csv(path)}
    else:
        raise RecordError(f"{path}: a record file must be .npz or .csv, got {path.suffix!r}")
    out = []
    for prefix, (cols, meta) in groups.items():
        where = f"{path}" + (f" ({prefix.rstrip('/')})" if prefix else "")
        fmt = meta.pop("format", FORMAT)
        if fmt != FORMAT:
            raise RecordError(f"{where}: format {fmt!r} is not {FORMAT!r} (written by another febeam version?)")
        try:
            out.append(_record(cols, meta))
        except RecordError as exc:
            raise RecordError(f"{where}: {exc}") from None
    return tuple(out)


def read_record(path: str | Path, omega_i: float | None = None) -> Record:
    """The record in ``path``, or the one at decay exponent ``omega_i`` of a file holding several.

    Parameters
    ----------
    path : str or Path
        ``.npz`` or ``.csv`` file.
    omega_i : float, optional
        Decay exponent [rad/s] of the record wanted: the record whose
        recorded omega_i lies within :data:`OMEGA_I_MATCH` (relative) of it.
        A file whose records state no omega_i must then hold one record.

    Returns
    -------
    Record

    Raises
    ------
    RecordError
        As :func:`read_records`, or when no record (or more than one, without
        ``omega_i``) fits.
    """
    recs = read_records(path)
    known = [r.omega_i for r in recs if r.omega_i is not None]
    listed = ", ".join(f"{w:.6g}" for w in known)
    if omega_i is None:
        if len(recs) == 1:
            return recs[0]
        raise RecordError(f"{path} holds {len(recs)} records (omega_i = {listed} rad/s): choose one by its omega_i")
    if not known:
        if len(recs) == 1:
            return recs[0]
        raise RecordError(f"{path} holds {len(recs)} records that state no omega_i: cannot choose one")
    best = min((r for r in recs if r.omega_i is not None), key=lambda r: abs(r.omega_i - omega_i))
    if abs(best.omega_i - omega_i) > OMEGA_I_MATCH * max(abs(omega_i), abs(best.omega_i)) + 1e-12:
        raise RecordError(f"{path} holds no record at omega_i = {omega_i:g} rad/s; it holds omega_i = {listed} rad/s")
    return best


def _record(cols: dict, meta: dict) -> Record:
    if "t" not in cols:
        raise RecordError(f"no column 't' (the sample times [s]); columns are {', '.join(cols) or 'none'}")
    units = {k[len(UNIT_PREFIX):]: str(meta.pop(k)) for k in list(meta) if k.startswith(UNIT_PREFIX)}
    units.pop("t", None)
    units = {k: u for k, u in units.items() if k in cols}
    fields = {k: meta.pop(k) for k in _FIELDS if k in meta}
    for k in ("signal", "excitation", "where"):
        if k in fields:
            fields[k] = str(fields[k])
    if "omega_i" in fields and (isinstance(fields["omega_i"], (bool, str))):
        raise RecordError(f"omega_i = {fields['omega_i']!r} is not a number")
    t = cols.pop("t")
    return Record(t=t, channels=cols, units=units, meta=meta, **fields)


def _read_npz(path: Path) -> dict[str, tuple[dict, dict]]:
    import zipfile

    try:
        data = np.load(path, allow_pickle=False)
    except (FileNotFoundError, IsADirectoryError, PermissionError):
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise RecordError(f"{path}: not a readable npz file ({exc})") from None
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise RecordError(f"{path}: holds a single array, not a record (an npz archive of named columns)")
    groups: dict[str, tuple[dict, dict]] = {}
    root_meta: dict = {}
    with data:
        for key in data.files:
            try:
                v = data[key]
            except ValueError as exc:
                if "allow_pickle" in str(exc):
                    raise RecordError(f"{path}: {key!r} holds pickled Python objects; a record holds numeric and "
                                      "text arrays only (not loaded, for safety)") from None
                raise RecordError(f"{path}: {key!r} cannot be read ({exc})") from None
            except (OSError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
                raise RecordError(f"{path}: {key!r} cannot be read, the file is damaged or truncated ({exc})") from None
            prefix, _, name = key.rpartition("/")
            prefix = f"{prefix}/" if prefix else ""
            if v.ndim == 0:
                if np.iscomplexobj(v) or v.dtype.kind not in "biufU":
                    raise RecordError(f"{path}: metadata {key!r} must be a number or text, got dtype {v.dtype}")
                (groups.setdefault(prefix, ({}, {}))[1] if prefix else root_meta)[name] = v.item()
            elif v.ndim == 1:
                groups.setdefault(prefix, ({}, {}))[0][name] = v
            else:
                raise RecordError(f"{path}: column {key!r} must be 1-D (one value per sample), got shape {v.shape}")
    if "" in groups and len(groups) > 1:
        stray = ", ".join(groups[""][0])
        raise RecordError(f"{path}: columns {stray} lie outside the records {', '.join(p for p in groups if p)}")
    if not groups:
        if root_meta:
            groups[""] = ({}, {})
        else:
            raise RecordError(f"{path}: an empty npz archive is not a record")
    if "" in groups:
        groups[""][1].update(root_meta)
    else:
        for _, meta in groups.values():
            meta.update({k: v for k, v in root_meta.items() if k == "format"})
    return groups


def _read_csv(path: Path) -> tuple[dict, dict]:
    meta, header, rows = {}, None, []
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line_no = raw.count(b"\n", 0, exc.start) + 1
        raise RecordError(f"{path}:{line_no}: not UTF-8 text (byte {raw[exc.start]:#04x} at offset {exc.start}); "
                          "save the record as UTF-8") from None
    for lineno, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if line.startswith("#"):
            body = line.lstrip("#").strip()
            if "=" in body:
                k, v = body.split("=", 1)
                meta[k.strip()] = _decode(v.strip())
            continue
        cells = [c.strip() for c in line.split(",")]
        if header is None:
            header = cells
            if len(set(header)) != len(header):
                raise RecordError(f"{path}:{lineno}: repeated column names in the header {line[:80]!r}")
            continue
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise RecordError(f"{path}:{lineno}: not a row of numbers: {line[:60]!r}") from None
        if len(rows[-1]) != len(header):
            raise RecordError(f"{path}:{lineno}: {len(rows[-1])} values for {len(header)} columns")
    if header is None or not rows:
        raise RecordError(f"{path}: no header row and data found")
    data = np.array(rows)
    return {h: data[:, j] for j, h in enumerate(header)}, meta
