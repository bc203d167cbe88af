"""The per-tick trace of a trial (FORMATS.md "Trace"): one row per control tick of the executor.

Frames and units: poses are X_WE (TCP) and X_WO (object) in the world (robot base) frame W, metres,
quaternions xyzw; joints rad and rad/s; gripper width m, force N; t s of the backend's clock.

`record` only appends to Python lists (it runs at the control rate, 60 Hz, inside the loop); the
rows are stacked into arrays once, by `columns`. `.npz` needs nothing beyond numpy (one array per
column plus a JSON `meta` entry); `.parquet` needs pyarrow (the dataset extra) and keeps `meta` in
the schema metadata. Columns beyond COLUMNS (FORMATS.md: new optional ones may be added) are kept
as given, fixed by the first row.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

#: column -> per-row shape (() a scalar), in FORMATS.md's order.
COLUMNS: dict[str, tuple] = {
    "t": (), "step": (), "primitive": (),
    "q": (7,), "dq": (7,), "width": (),
    "tcp_xyz": (3,), "tcp_quat_xyzw": (4,),
    "obj_xyz": (3,), "obj_quat_xyzw": (4,), "obj_seen": (), "obj_age": (),
    "true_obj_xyz": (3,), "true_obj_quat_xyzw": (4,),
    "cmd_kind": (), "cmd_xyz": (3,), "cmd_quat_xyzw": (4,), "cmd_q": (7,),
    "cmd_width": (), "cmd_force": (),
    "f_object": (), "f_env": (),
}
#: the columns that are not float64
STRINGS = ("primitive", "cmd_kind")
DTYPES = {"step": np.int64, "obj_seen": np.bool_}
CMD_KINDS = ("cartesian", "joint", "hold")
META_KEY = "meta"                       # the npz entry holding the header
PARQUET_META = b"extretarget.trace"     # the parquet schema-metadata key holding it


class TraceError(ValueError):
    """A bad trace row or file; the message is one line naming it."""


class Trace:
    """Rows of one trial; `meta` is its JSON-able header (scene as drawn, goals, robot model, seed)."""

    def __init__(self, meta: dict | None = None):
        self.meta: dict = dict(meta or {})
        self._rows: dict[str, list] | None = None
        self._keys: frozenset | None = None
        self._stacked: dict[str, np.ndarray] | None = None

    def record(self, **row) -> None:
        """One tick; every COLUMNS key given (arrays, floats, bools, str)."""
        if self._rows is None:
            missing = [k for k in COLUMNS if k not in row]
            if missing:
                raise TraceError(f"trace row: missing column(s) {', '.join(missing)}")
            self._keys = frozenset(row)
            self._rows = {k: [] for k in (*COLUMNS, *(k for k in row if k not in COLUMNS))}
        elif row.keys() != self._keys:
            diff = sorted(self._keys.symmetric_difference(row))
            raise TraceError(f"trace row {len(self)}: columns differ from the first row's: {', '.join(diff)}")
        rows = self._rows
        for k, v in row.items():
            rows[k].append(v)
        self._stacked = None

    def __len__(self) -> int:
        return 0 if self._rows is None else len(self._rows["t"])

    def columns(self) -> dict[str, np.ndarray]:
        """The rows stacked: one array per column, (n, *shape); strings as numpy str arrays."""
        if self._stacked is None:
            if self._rows is None:
                self._stacked = {k: _empty(k) for k in COLUMNS}
            else:
                self._stacked = {k: _stack(k, v) for k, v in self._rows.items()}
        return self._stacked

    def save(self, path) -> None:
        path = Path(path)
        suffix = check_trace_path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        cols = self.columns()
        meta = json.dumps(self.meta)
        if suffix == ".npz":
            if META_KEY in cols:
                raise TraceError(f"{path}: a column may not be named {META_KEY!r}")
            with open(path, "wb") as f:      # np.savez would append .npz to another name
                np.savez(f, **cols, **{META_KEY: np.array(meta)})
            return
        pa, pq = _pyarrow("saving a trace as .parquet")
        table = pa.table({k: arrow_column(pa, v) for k, v in cols.items()})
        pq.write_table(table.replace_schema_metadata({PARQUET_META: meta.encode()}), path)

    @classmethod
    def from_columns(cls, columns: dict[str, np.ndarray], meta: dict | None = None,
                     source: str = "trace") -> "Trace":
        """A trace of stacked columns (what `columns` returns), checked against COLUMNS."""
        missing = [k for k in COLUMNS if k not in columns]
        if missing:
            raise TraceError(f"{source}: missing column(s) {', '.join(missing)}")
        n = len(columns["t"])
        for k, shape in COLUMNS.items():
            a = columns[k]
            if a.shape != (n, *shape):
                raise TraceError(f"{source}: column {k} has shape {a.shape}, expected {(n, *shape)}")
        trace = cls(meta)
        trace._rows = {k: list(v) for k, v in columns.items()}
        trace._keys = frozenset(columns)
        trace._stacked = {k: np.asarray(v) for k, v in columns.items()}
        return trace


def load_trace(path) -> Trace:
    """The trace `Trace.save` wrote to `path`; a bad file raises TraceError naming it."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npz", ".parquet"):
        raise TraceError(f"{path}: a trace is a .npz or .parquet file, not {suffix or 'no suffix'!r}")
    if not path.is_file():
        raise TraceError(f"{path}: trace file not found")
    try:
        if suffix == ".npz":
            with np.load(path, allow_pickle=False) as z:
                cols = {k: z[k] for k in z.files}
            meta_text = str(cols.pop(META_KEY)) if META_KEY in cols else None
        else:
            pa, pq = _pyarrow("reading a .parquet trace")
            table = pq.read_table(path)
            meta_text = (table.schema.metadata or {}).get(PARQUET_META)
            cols = {name: _numpy(table.column(name)) for name in table.column_names}
    except TraceError:
        raise
    except Exception as e:   # a truncated or foreign file: numpy, zipfile and arrow raise many kinds
        raise TraceError(f"{path}: not a readable trace ({type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''})") from None
    if meta_text is None:
        raise TraceError(f"{path}: no trace header (the {META_KEY!r} entry)")
    try:
        meta = json.loads(meta_text)
    except ValueError as e:
        raise TraceError(f"{path}: trace header is not JSON ({e})") from None
    return Trace.from_columns(cols, meta, source=str(path))


# ----------------------------------------------------------------------------------- helpers
def _dtype(k: str):
    return str if k in STRINGS else DTYPES.get(k, np.float64)


def _empty(k: str) -> np.ndarray:
    return np.zeros((0, *COLUMNS[k]), dtype=np.str_ if k in STRINGS else _dtype(k))


def _stack(k: str, values: list) -> np.ndarray:
    shape = COLUMNS.get(k)
    try:
        a = np.array(values, dtype=_dtype(k)) if k in COLUMNS else np.asarray(values)
    except (ValueError, TypeError) as e:
        raise TraceError(f"trace column {k}: rows of different shapes or types ({e})") from None
    if shape is not None and a.shape[1:] != shape:
        raise TraceError(f"trace column {k}: rows of shape {a.shape[1:]}, expected {shape}")
    return a


def _pyarrow(purpose: str):
    from .extras import import_extra

    pa = import_extra("pyarrow", "dataset", purpose)
    return pa, import_extra("pyarrow.parquet", "dataset", purpose)


def arrow_column(pa, a: np.ndarray):
    """A column as arrow: scalars as they are, (n, k) as fixed-size lists of k (what lerobot's
    `get_hf_features_from_features` maps a shape [k] to)."""
    if a.ndim == 1:
        return pa.array(a.tolist() if a.dtype.kind == "U" else a)
    flat = np.ascontiguousarray(a).reshape(len(a), -1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat.ravel()), flat.shape[1])


def _numpy(col) -> np.ndarray:
    col = col.combine_chunks()
    if hasattr(col.type, "list_size"):
        return col.flatten().to_numpy(zero_copy_only=False).reshape(len(col), col.type.list_size)
    a = col.to_numpy(zero_copy_only=False)
    return a.astype(np.str_) if a.dtype == object else a


def check_trace_path(path) -> str:
    """The suffix of a trace file to be written (".npz" | ".parquet"), or a one-line TraceError: a
    command checks it before the trial, not after minutes of running it."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".npz", ".parquet"):
        raise TraceError(f"{path}: a trace is saved as .npz or .parquet, not {suffix or 'no suffix'!r}")
    if suffix == ".parquet":
        _pyarrow("saving a trace as .parquet")
    return suffix
