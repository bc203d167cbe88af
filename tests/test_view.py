"""`extretarget view --save`: the .rrd of a trace (a real trial's and a dataset episode's) read back
with rerun's dataframe API (a local catalog server over the file, queried by timeline `t`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import DEMOS, SCENES, synthetic_trace

rr = pytest.importorskip("rerun")
pytest.importorskip("datafusion")       # rerun's dataframe queries (rerun-sdk[catalog])
pytest.importorskip("pyarrow")

from extretarget.view import view  # noqa: E402


def read_back(rrd: Path, contents: list[str]):
    server = rr.server.Server(datasets={"trial": [str(rrd)]})
    try:
        ds = rr.catalog.CatalogClient(server.url()).get_dataset("trial")
        return ds.filter_contents(contents).reader(index="t").to_arrow_table(), ds.schema()
    finally:
        server.shutdown()      # else its threads hold the interpreter's exit for half a minute


def _check(rrd: Path, trace) -> None:
    c = trace.columns()
    # not the robot links: their static mesh blobs would be repeated in every row of the table
    table, schema = read_back(rrd, ["/forces/**", "/world/object", "/plan/**"])
    assert table.num_rows == len(trace)
    got_t = np.array([t.total_seconds() if hasattr(t, "total_seconds") else t / 1e9
                      for t in table.column("t").to_pylist()])
    order = np.argsort(got_t)
    np.testing.assert_allclose(got_t[order], c["t"], atol=1e-6)
    f = np.array([v[0] for v in table.column("/forces/f_object:Scalars:scalars").to_pylist()])[order]
    np.testing.assert_allclose(f, c["f_object"], rtol=1e-6)
    xyz = np.array([v[0] for v in table.column("/world/object:Transform3D:translation").to_pylist()])[order]
    np.testing.assert_allclose(xyz, c["true_obj_xyz"], atol=1e-5)
    texts = [v for v in table.column("/plan/primitive:TextLog:text").to_pylist() if v]
    changes = 1 + int(np.sum((c["step"][1:] != c["step"][:-1]) | (c["primitive"][1:] != c["primitive"][:-1])))
    assert len(texts) == changes
    paths = set(schema.entity_paths())
    assert {f"/world/goals/G{i + 1}" for i in range(len(trace.meta["goals"]))} <= paths
    assert "/world/wall" in paths
    links = [p for p in paths if p.startswith("/world/robot/")]
    assert len(links) >= 8, links           # the arm's links, hand and fingers


def test_view_of_a_trial_trace(tmp_path):
    from extretarget.execute import run_trial
    from extretarget.trace import Trace

    trace = Trace()
    result = run_trial(DEMOS / "grasping_pivot.yaml", SCENES / "grasping_pivot_test.yaml", trace=trace)
    assert result.success and len(trace) > 500
    trace.save(tmp_path / "trace.npz")
    view(tmp_path / "trace.npz", save=tmp_path / "trial.rrd")
    _check(tmp_path / "trial.rrd", trace)


def test_view_of_a_dataset_episode(tmp_path):
    from extretarget.dataset.generate import save_episode
    from extretarget.dataset.lerobot import write_dataset
    from extretarget.formats import TrialResult

    traces = [synthetic_trace(240, seed=s) for s in (0, 1)]
    kept = []
    for i, tr in enumerate(traces):
        d = tmp_path / "ds" / "episodes" / f"o-{i}"
        save_episode(d, tr, TrialResult(scene="s", demo="d", task="grasping", object="o", seed=i, success=True), 10, None)
        kept.append((d, {"key": str(i), "trial_index": i}))
    write_dataset(tmp_path / "ds", kept, fps=10)
    view(tmp_path / "ds", episode=1, save=tmp_path / "ep.rrd")
    _check(tmp_path / "ep.rrd", traces[1])


def test_view_bad_inputs(tmp_path):
    from typer.testing import CliRunner

    from extretarget.cli import app

    runner = CliRunner()
    for args, message in ((["view", str(tmp_path / "none.npz")], "not found"),
                          (["view", str(tmp_path), "--save", str(tmp_path / "x.rrd")], "not a dataset"),
                          (["view", str(tmp_path / "t.npz"), "--save", str(tmp_path / "x.txt")], ".rrd")):
        r = runner.invoke(app, args)
        assert r.exit_code == 2 and message in r.output and "Traceback" not in r.output, r.output
