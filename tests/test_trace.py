"""The per-tick trace container (extretarget/trace.py): rows, stacking, .npz / .parquet round trips."""

import numpy as np
import pytest

from conftest import synthetic_trace
from extretarget.trace import COLUMNS, Trace, TraceError, load_trace


def _same(a: Trace, b: Trace) -> None:
    ca, cb = a.columns(), b.columns()
    assert set(ca) == set(cb)
    for k in ca:
        assert ca[k].shape == cb[k].shape, k
        if ca[k].dtype.kind == "f":
            np.testing.assert_array_equal(ca[k], cb[k], err_msg=k)   # NaNs equal too
        else:
            assert (ca[k] == cb[k]).all(), k
    assert a.meta == b.meta


def test_columns_have_the_declared_shapes_and_kinds():
    tr = synthetic_trace(120)
    cols = tr.columns()
    assert len(tr) == 120
    for k, shape in COLUMNS.items():
        assert cols[k].shape == (120, *shape), k
    assert cols["primitive"].dtype.kind == "U" and cols["cmd_kind"].dtype.kind == "U"
    assert cols["step"].dtype == np.int64 and cols["obj_seen"].dtype == np.bool_
    assert set(cols["primitive"]) == {"move_robot_to", "push", "pivot", "grasp"}
    assert (cols["step"][cols["primitive"] == "move_robot_to"] == -1).all()


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_round_trip(tmp_path, suffix):
    tr = synthetic_trace(300, seed=3)
    path = tmp_path / f"trace{suffix}"
    tr.save(path)
    back = load_trace(path)
    _same(tr, back)
    assert np.isnan(back.columns()["f_env"]).all()       # NaN "not offered" survives
    assert back.meta["scene"]["name"] == tr.meta["scene"]["name"]


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_extra_columns_are_kept(tmp_path, suffix):
    tr = Trace({"seed": 1})
    row = {k: (np.zeros(s) if s else 0.0) for k, s in COLUMNS.items()}
    row.update(primitive="push", cmd_kind="hold", step=0, obj_seen=True)
    for _ in range(3):
        tr.record(**row, f_wall=np.ones(2))
    tr.save(tmp_path / f"x{suffix}")
    back = load_trace(tmp_path / f"x{suffix}")
    assert back.columns()["f_wall"].shape == (3, 2)


def test_empty_trace_round_trips(tmp_path):
    Trace({"seed": 0}).save(tmp_path / "e.npz")
    back = load_trace(tmp_path / "e.npz")
    assert len(back) == 0 and back.columns()["q"].shape == (0, 7)


def test_bad_rows_name_the_column():
    tr = Trace()
    row = {k: (np.zeros(s) if s else 0.0) for k, s in COLUMNS.items()}
    row.update(primitive="push", cmd_kind="hold")
    with pytest.raises(TraceError, match="missing column.*cmd_force"):
        tr.record(**{k: v for k, v in row.items() if k != "cmd_force"})
    tr.record(**row)
    with pytest.raises(TraceError, match="differ.*extra"):
        tr.record(**row, extra=1.0)
    tr.record(**{**row, "q": np.zeros(6)})
    with pytest.raises(TraceError, match="column q"):
        tr.columns()


@pytest.mark.parametrize("name, content, message", [
    ("t.csv", b"x", "saved as .npz or .parquet|is a .npz or .parquet"),
    ("missing.npz", None, "not found"),
    ("junk.npz", b"not a zip", "not a readable trace"),
    ("junk.parquet", b"PAR1 nonsense", "not a readable trace"),
])
def test_bad_files_fail_in_one_line(tmp_path, name, content, message):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(TraceError, match=message) as e:
        load_trace(path)
    assert "\n" not in str(e.value) and str(path) in str(e.value)


def test_save_refuses_other_suffixes(tmp_path):
    with pytest.raises(TraceError, match="not '.csv'"):
        synthetic_trace(5).save(tmp_path / "t.csv")


def test_a_file_without_a_column_or_header(tmp_path):
    cols = synthetic_trace(10).columns()
    np.savez(tmp_path / "nometa.npz", **cols)
    with pytest.raises(TraceError, match="no trace header"):
        load_trace(tmp_path / "nometa.npz")
    np.savez(tmp_path / "noq.npz", **{k: v for k, v in cols.items() if k != "q"}, meta=np.array("{}"))
    with pytest.raises(TraceError, match="missing column.*q"):
        load_trace(tmp_path / "noq.npz")
