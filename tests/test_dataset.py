"""The LeRobot v3.0 writer, checked against lerobot's own source, and `generate` on a suite cell.

lerobot 0.4.4 (the last for Python 3.11) cannot be imported beside this machine's CPU torch: its
`lerobot.datasets.utils` imports torchvision at module level, and the registry's torchvision wheels
need the CUDA torch build (shared/reference/lerobot-notes.md). So the layout is checked against the
schema in lerobot's installed source files, read as text and never imported (`pip install --no-deps
lerobot==0.4.4`; or a wheel named by $LEROBOT_WHEEL): its DEFAULT_FEATURES, path templates, info
keys, the episode columns its reader indexes, and its pyav decoding of video frames at timestamps
(nearest frame within its tolerance), done here with pyarrow and av. Where lerobot does import,
`test_lerobot_dataset_loads` opens the dataset with `LeRobotDataset` itself.
"""

from __future__ import annotations

import ast
import importlib.util
import json
import os
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, synthetic_trace

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")
av = pytest.importorskip("av")

from extretarget.dataset.cameras import Cameras  # noqa: E402
from extretarget.dataset.generate import generate, replay, save_episode  # noqa: E402
from extretarget.dataset.lerobot import write_dataset  # noqa: E402
from extretarget.formats import TrialResult  # noqa: E402

LEROBOT_FILES = ("lerobot/datasets/utils.py", "lerobot/datasets/lerobot_dataset.py",
                 "lerobot/datasets/video_utils.py")


def lerobot_source() -> dict[str, str] | None:
    """lerobot's dataset modules as text: from the installed package (not imported) or a wheel."""
    wheel = os.environ.get("LEROBOT_WHEEL")
    if wheel:
        with zipfile.ZipFile(wheel) as z:
            return {f: z.read(f).decode() for f in LEROBOT_FILES}
    spec = importlib.util.find_spec("lerobot")
    if spec is None or not spec.submodule_search_locations:
        return None
    base = Path(list(spec.submodule_search_locations)[0]).parent
    return {f: (base / f).read_text() for f in LEROBOT_FILES}


SOURCE = lerobot_source()
needs_lerobot = pytest.mark.skipif(SOURCE is None, reason="lerobot's source not installed: "
                                   "pip install --no-deps lerobot==0.4.4 (or set LEROBOT_WHEEL)")


def module_constants(text: str) -> dict:
    """The module-level constants of a source file that are literals or sums of earlier ones."""
    env: dict = {}
    for node in ast.parse(text).body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            try:
                env[node.targets[0].id] = eval(compile(ast.Expression(node.value), "<lerobot>", "eval"),
                                               {"__builtins__": {}}, dict(env))
            except Exception:
                pass        # computed from imports: not a schema constant
    return env


def info_keys(text: str) -> set[str]:
    """The keys of the info dict lerobot's create_empty_dataset_info returns."""
    fn = next(n for n in ast.parse(text).body if isinstance(n, ast.FunctionDef) and n.name == "create_empty_dataset_info")
    ret = next(n for n in ast.walk(fn) if isinstance(n, ast.Return))
    return {k.value for k in ret.value.keys}


def episode_columns_read(text: str) -> set[str]:
    """Every episode-table column lerobot's reader indexes (ep["..."], ep[f"videos/{vid_key}/..."])."""
    return set(re.findall(r'\bep\[f?"([^"]+)"\]', text))


# ----------------------------------------------------------------------------------- fixtures
def _frames_for(n: int, size=(32, 24), shade=0) -> list[np.ndarray]:
    """Frames whose brightness tells them apart (frame k: level 40 + 3k + shade)."""
    w, h = size
    return [np.full((h, w, 3), (40 + 3 * k + shade) % 256, dtype=np.uint8) for k in range(n)]


@pytest.fixture(scope="module")
def synthetic_dataset(tmp_path_factory):
    """Three episodes from synthetic traces (no physics), one of them failed, with a camera."""
    root = tmp_path_factory.mktemp("ds")
    kept = []
    for i, n in enumerate((301, 240, 180)):
        trace = synthetic_trace(n, seed=i)
        cams = Cameras(("front",), 10, (32, 24))
        n_frames = len(range(0, n, 6))
        cams.frames["front"] = _frames_for(n_frames, shade=i)
        result = TrialResult(scene="s", demo="d", task="grasping", object=f"obj{i}", seed=i, success=i != 1,
                             failure_reason=None if i != 1 else "grasp: slipped")
        d = root / "episodes" / f"obj{i}-{i}"
        save_episode(d, trace, result, 10, cams)
        kept.append((d, {"key": f"k{i}", "trial_index": i}))
    info = write_dataset(root, kept, fps=10, cameras=("front",), image_size=(32, 24))
    return root, info, [len(range(0, n, 6)) for n in (301, 240, 180)]   # frames: every 6th tick


@pytest.fixture(scope="module")
def dataset(synthetic_dataset):
    """The dataset the layout tests check: $EXTRETARGET_DATASET (e.g. a `generate` run's directory)
    if set, else the synthetic one."""
    other = os.environ.get("EXTRETARGET_DATASET")
    if not other:
        return synthetic_dataset
    root = Path(other)
    info = json.loads((root / "meta/info.json").read_text())
    return root, info, _episodes(root)["length"]


def _episodes(root: Path) -> dict:
    return pq.read_table(root / "meta/episodes/chunk-000/file-000.parquet").to_pydict()


# ----------------------------------------------------------------------------------- layout
@needs_lerobot
def test_layout_matches_lerobot_source(dataset):
    root, info, _ = dataset
    utils = module_constants(SOURCE["lerobot/datasets/utils.py"])
    version = module_constants(SOURCE["lerobot/datasets/lerobot_dataset.py"])["CODEBASE_VERSION"]
    assert info["codebase_version"] == version == "v3.0"
    assert set(info) >= info_keys(SOURCE["lerobot/datasets/utils.py"])
    videos = [k for k, f in info["features"].items() if f["dtype"] == "video"]
    # lerobot's create_empty_dataset_info: the video template, or None without videos
    assert info["data_path"] == utils["DEFAULT_DATA_PATH"]
    assert info["video_path"] == (utils["DEFAULT_VIDEO_PATH"] if videos else None)
    for name, ft in utils["DEFAULT_FEATURES"].items():
        assert info["features"][name]["dtype"] == ft["dtype"] and tuple(info["features"][name]["shape"]) == ft["shape"]
    for path in (utils["INFO_PATH"], utils["STATS_PATH"], utils["DEFAULT_TASKS_PATH"],
                 utils["DEFAULT_EPISODES_PATH"].format(chunk_index=0, file_index=0),
                 utils["DEFAULT_DATA_PATH"].format(chunk_index=0, file_index=0),
                 *(utils["DEFAULT_VIDEO_PATH"].format(video_key=k, chunk_index=0, file_index=0) for k in videos)):
        assert (root / path).is_file(), path
    assert json.loads((root / utils["INFO_PATH"]).read_text()) == info


@needs_lerobot
def test_episode_table_has_every_column_lerobot_reads(synthetic_dataset):
    root, info, lengths = synthetic_dataset
    eps = _episodes(root)
    wanted = episode_columns_read(SOURCE["lerobot/datasets/lerobot_dataset.py"])
    assert "dataset_from_index" in wanted and "data/chunk_index" in wanted   # the regex found the reader
    video_keys = [k for k, f in info["features"].items() if f["dtype"] == "video"]
    for col in wanted:
        for key in video_keys if "{" in col else [None]:
            name = re.sub(r"\{\w+\}", key, col) if key else col
            assert name in eps, name
    assert eps["length"] == lengths and eps["episode_index"] == [0, 1, 2]
    assert eps["tasks"] == [["grasping: push -> pivot -> grasp"]] * 3
    assert eps["extretarget/success"] == [True, False, True]
    assert eps["extretarget/failure_reason"][1] == "grasp: slipped"
    assert json.loads(eps["extretarget/scene"][0])["name"]
    assert (root / eps["extretarget/trace"][2]).is_file()


@needs_lerobot
def test_data_rows_follow_lerobot_features(dataset):
    """Column types as lerobot's get_hf_features_from_features maps the declared shapes (a shape
    (1,) a plain value, (n,) a sequence of length n), indices consistent, timestamps k / fps."""
    root, info, lengths = dataset
    table = pq.read_table(root / info["data_path"].format(chunk_index=0, file_index=0))
    feats = {k: f for k, f in info["features"].items() if f["dtype"] != "video"}
    assert set(table.column_names) == set(feats)
    for k, f in feats.items():
        t = table.schema.field(k).type
        if f["shape"] == [1]:
            assert str(t) == {"float32": "float", "int64": "int64"}[f["dtype"]], k
        else:
            assert pa.types.is_fixed_size_list(t) and t.list_size == f["shape"][0], k
            assert len(f["names"]) == f["shape"][0]
    d = table.to_pydict()
    n = sum(lengths)
    assert info["total_frames"] == n == len(d["index"]) and d["index"] == list(range(n))
    eps = _episodes(root)
    for e, m in enumerate(lengths):
        lo, hi = eps["dataset_from_index"][e], eps["dataset_to_index"][e]
        assert hi - lo == m == eps["length"][e]
        assert d["frame_index"][lo:hi] == list(range(m)) and set(d["episode_index"][lo:hi]) == {e}
        np.testing.assert_allclose(d["timestamp"][lo:hi], np.arange(m) / info["fps"], atol=1e-6)
    labels = info["extretarget"]["labels"]
    assert labels["primitive_index"][0] == "move_robot_to"
    assert max(d["primitive_index"]) < len(labels["primitive_index"])
    assert labels["contact_index"][0] == "relocating" and max(d["contact_index"]) < len(labels["contact_index"])
    # the σ of a frame is its plan step's: relocating exactly while step_index is -1
    assert [c == 0 for c in d["contact_index"]] == [s < 0 for s in d["step_index"]]


@needs_lerobot
def test_video_frames_decode_where_lerobot_looks(dataset, synthetic_dataset):
    """Each episode's frames decoded at from_timestamp + k / fps, the nearest frame within
    lerobot's tolerance as its pyav path picks them, with the declared shape (and, in the
    synthetic dataset, the images that were written)."""
    root, info, lengths = dataset
    src = SOURCE["lerobot/datasets/lerobot_dataset.py"]
    tolerance = float(re.search(r"tolerance_s: float = ([0-9.e-]+)", src).group(1))
    eps = _episodes(root)
    keys = [k for k, f in info["features"].items() if f["dtype"] == "video"]
    assert keys or dataset is not synthetic_dataset
    for key in keys:
        shape = tuple(info["features"][key]["shape"])
        decoded: dict = {}
        for e in range(len(lengths)):
            file = (eps[f"videos/{key}/chunk_index"][e], eps[f"videos/{key}/file_index"][e])
            if file not in decoded:
                path = root / info["video_path"].format(video_key=key, chunk_index=file[0], file_index=file[1])
                with av.open(str(path)) as f:
                    stream = f.streams.video[0]
                    frames = [(float(fr.pts * stream.time_base), fr.to_ndarray(format="rgb24"))
                              for fr in f.decode(stream)]
                decoded[file] = (np.array([t for t, _ in frames]), [img for _, img in frames])
            ts, imgs = decoded[file]
            m = eps["length"][e]
            query = eps[f"videos/{key}/from_timestamp"][e] + np.arange(m) / info["fps"]
            assert query[-1] < eps[f"videos/{key}/to_timestamp"][e] <= ts[-1] + 1.5 / info["fps"]
            nearest = np.abs(ts[None, :] - query[:, None]).argmin(1)
            assert np.abs(ts[nearest] - query).max() < tolerance, (key, e)
            assert all(imgs[j].shape == shape for j in nearest)
            if dataset is synthetic_dataset:
                want = _frames_for(m, shade=e)
                for k, j in enumerate(nearest):
                    assert abs(float(imgs[j].mean()) - float(want[k].mean())) < 4.0, (e, k)


@needs_lerobot
def test_stats_and_tasks(dataset):
    root, info, _ = dataset
    stats = json.loads((root / "meta/stats.json").read_text())
    for k, f in info["features"].items():
        s = stats[k]
        assert {"min", "max", "mean", "std", "count", "q01", "q50", "q99"} <= set(s), k
        want = (3, 1, 1) if f["dtype"] == "video" else tuple(f["shape"])
        assert np.shape(s["mean"]) == want and np.shape(s["count"]) == (1,), k
        assert np.all(np.asarray(s["min"]) <= np.asarray(s["max"]))
    assert stats["index"]["count"] == [info["total_frames"]]
    table = pq.read_table(root / "meta/tasks.parquet")
    meta = json.loads(table.schema.metadata[b"pandas"])
    index = meta["index_columns"][0]
    tasks = table.column(index).to_pylist()
    assert set(tasks) == {t for ts in _episodes(root)["tasks"] for t in ts}
    assert table.column("task_index").to_pylist() == list(range(len(tasks)))
    if importlib.util.find_spec("pandas"):       # what lerobot's load_tasks does
        import pandas as pd
        assert int(pd.read_parquet(root / "meta/tasks.parquet").loc[tasks[-1]].task_index) == len(tasks) - 1


def test_lerobot_dataset_loads(synthetic_dataset):
    try:
        from lerobot.datasets.lerobot_dataset import LeRobotDataset
    except Exception as e:  # noqa: BLE001 - an ImportError, or torchvision's RuntimeError at import
        pytest.skip(f"lerobot does not import here ({type(e).__name__}: {str(e).splitlines()[0][:120]})")
    root, info, _ = synthetic_dataset
    ds = LeRobotDataset("local/extretarget", root=root, video_backend="pyav")
    item = ds[0]
    assert tuple(item["observation.images.front"].shape) == (3, 24, 32)
    assert len(ds) == info["total_frames"]


# ----------------------------------------------------------------------------------- generate
SUITE = ROOT / "scenes/suites/generalization.yaml"


def test_generate_resumes_and_replays(tmp_path):
    """Two episodes of the held-out grasping cell, then a rerun asking for three: only the new
    trials run, no key twice; an episode replayed open loop ends where it was recorded."""
    out = tmp_path / "ds"
    s1 = generate(SUITE, "grasping", 2, out, workers=1, progress=False)
    assert s1.complete and s1.episodes == 2 and s1.ran == s1.trials
    first = _episodes(out)["extretarget/key"]
    s2 = generate(SUITE, "grasping", 3, out, workers=1, progress=False)
    keys = [json.loads(line)["key"] for line in (out / "trials.jsonl").read_text().splitlines()]
    assert len(keys) == len(set(keys)) == s2.trials == s1.trials + s2.ran
    assert s2.episodes == 3 and _episodes(out)["extretarget/key"][:2] == first
    info = json.loads((out / "meta/info.json").read_text())
    assert info["total_episodes"] == 3 and info["video_path"] is None
    (r,) = replay(out, [1])
    assert r.ticks > 1000 and r.pos_err < 1e-6, r          # the same physics, command by command


def test_generate_refuses_other_options_in_the_same_directory(tmp_path):
    out = tmp_path / "ds"
    (out).mkdir()
    (out / "generate.json").write_text(json.dumps({"suite": "generalization", "cell": "grasping", "seed": 17,
                                                   "fps": 5, "cameras": [], "image_size": [128, 128]}))
    with pytest.raises(ValueError, match="fps=5"):
        generate(SUITE, "grasping", 1, out, workers=1, progress=False)


def test_kept_episodes_in_plan_order(tmp_path):
    """The first N successes in plan order, failures among them only with keep_failed, trials
    without an episode directory (infeasible plans) left out."""
    from types import SimpleNamespace

    from extretarget.dataset.generate import _kept, episode_dir

    trials = [SimpleNamespace(key=f"k{i}", object="o", seed=i, index=i) for i in range(6)]
    done = {f"k{i}": {"success": ok} for i, ok in enumerate([False, True, True, False, True, True])}
    for i in range(6):
        if i != 3:                                   # trial 3: no frames (an infeasible plan)
            d = episode_dir(tmp_path, "o", i)
            d.mkdir(parents=True)
            (d / "episode.json").write_text("{}")
    plan = SimpleNamespace(trials=trials)
    assert [e["key"] for _, e in _kept(plan, done, 3, False, tmp_path)] == ["k1", "k2", "k4"]
    assert [e["key"] for _, e in _kept(plan, done, 3, True, tmp_path)] == ["k0", "k1", "k2", "k4"]
    assert [e["key"] for _, e in _kept(plan, {"k5": {"success": True}}, 3, True, tmp_path)] == ["k5"]


@pytest.mark.parametrize("args, message", [
    (["--cell", "nope"], "not a cell of suite generalization"),
    (["--cell", "grasping", "--fps", "7"], "--fps 7: must divide the control rate 60 Hz"),
    (["--cell", "grasping", "--cameras", "front,top"], "--cameras 'front,top'"),
    (["--cell", "grasping", "--image-size", "127x128"], "--image-size '127x128'"),
    (["--cell", "grasping", "--episodes", "5", "--max-trials", "3"], "fewer than the 5 episodes"),
    (["--cell", "grasping", "--episode", "1"], "--episode needs --replay"),
])
def test_generate_bad_inputs_fail_in_one_line(tmp_path, args, message):
    from typer.testing import CliRunner

    from extretarget.cli import app

    r = CliRunner().invoke(app, ["generate", str(SUITE), "--out", str(tmp_path / "ds"), *args])
    assert r.exit_code == 2 and message in " ".join(r.output.split()) and "Traceback" not in r.output, r.output
