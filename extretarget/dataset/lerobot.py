"""Episodes written as a LeRobot dataset, format v3.0 (lerobot 0.4.x: `lerobot/datasets/utils.py`,
`lerobot_dataset.py`, `video_utils.py`; the layout checked in tests/test_dataset.py against that
source).

    meta/info.json                          codebase_version v3.0, fps, features (dtype, shape, names)
    meta/stats.json                         per feature min/max/mean/std/count/q01..q99
    meta/tasks.parquet                      task strings (the index) -> task_index, as pandas writes it
    meta/episodes/chunk-000/file-000.parquet  one row per episode: where its rows and video frames are,
                                            plus extretarget/* columns (scene as drawn, seed, success...)
    data/chunk-000/file-000.parquet         the frames of many episodes
    videos/<key>/chunk-000/file-000.mp4     many episodes per file, located by from/to timestamps

Each episode arrives as a directory written by `generate` (an episode's frames, its full-rate trace,
its camera clips); the dataset files are made from all of them at once, so they can be rewritten at
any time from what is kept (a resumed run rewrites them with its new episodes).
"""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..extras import import_extra
from ..trace import arrow_column
from .cameras import feature_stats
from .frames import RELOCATING, RELOCATING_SIGMA, VECTORS

CODEBASE_VERSION = "v3.0"
CHUNK_FILE = "chunk-{chunk_index:03d}/file-{file_index:03d}"
DATA_PATH = "data/" + CHUNK_FILE + ".parquet"
VIDEO_PATH = "videos/{video_key}/" + CHUNK_FILE + ".mp4"
EPISODES_PATH = "meta/episodes/" + CHUNK_FILE + ".parquet"
CHUNKS_SIZE = 1000                 # files per chunk directory (lerobot's DEFAULT_CHUNK_SIZE)
DATA_FILE_MB, VIDEO_FILE_MB = 100, 200   # lerobot's DEFAULT_DATA/VIDEO_FILE_SIZE_IN_MB
DEFAULT_FEATURES = {
    "timestamp": {"dtype": "float32", "shape": [1], "names": None},
    "frame_index": {"dtype": "int64", "shape": [1], "names": None},
    "episode_index": {"dtype": "int64", "shape": [1], "names": None},
    "index": {"dtype": "int64", "shape": [1], "names": None},
    "task_index": {"dtype": "int64", "shape": [1], "names": None},
}
# the full-rate trace as .npz: written in ~5 ms where parquet took ~60 ms, a tenth of a trial
FRAMES_FILE, EPISODE_FILE, TRACE_FILE = "frames.npz", "episode.json", "trace.npz"
LABELS = ("primitive_index", "contact_index")   # categorical features: int indices into `labels`


def video_key(camera: str) -> str:
    return f"observation.images.{camera}"


def task_of(ep: dict) -> str:
    """An episode's task string: the demo and its primitive sequence."""
    return f"{ep['demo']}: {' -> '.join(ep['primitives'])}"


def write_dataset(root: str | Path, episodes: list[tuple[Path, dict]], *, fps: int, cameras=(),
                  image_size: tuple[int, int] = (128, 128), robot_type: str = "panda") -> dict:
    """Write the LeRobot files of `episodes` under `root`, replacing earlier ones; returns
    info.json's content. episodes: in episode order, each an episode directory (`save_episode`)
    and fields to add to its episode.json (the trial's key and index, known to the runner)."""
    pa = import_extra("pyarrow", "dataset", "writing a LeRobot dataset")
    pq = import_extra("pyarrow.parquet", "dataset", "writing a LeRobot dataset")
    root = Path(root)
    if not episodes:
        raise ValueError(f"{root}: no episodes to write")
    eps = [{**json.loads((d / EPISODE_FILE).read_text()), **extra} for d, extra in episodes]
    episodes = [d for d, _ in episodes]
    frames = []
    for d in episodes:
        with np.load(d / FRAMES_FILE, allow_pickle=False) as z:
            frames.append({k: z[k] for k in z.files})
    labels = {"primitive_index": _vocabulary([RELOCATING], (f["primitive"] for f in frames)),
              "contact_index": _vocabulary([RELOCATING_SIGMA], (f["sigma"] for f in frames))}
    tasks = _vocabulary([], ([task_of(e)] for e in eps))
    lengths = [len(f["t"]) for f in frames]
    starts = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)

    # ---- data: one table of every frame, split into files of at most DATA_FILE_MB
    columns = {}
    for k in (*VECTORS, "step_index", "primitive", "sigma"):
        columns[k] = np.concatenate([f[k] for f in frames])
    columns["primitive_index"] = _indices(columns.pop("primitive"), labels["primitive_index"])
    columns["contact_index"] = _indices(columns.pop("sigma"), labels["contact_index"])
    frame_index = np.concatenate([np.arange(n) for n in lengths]).astype(np.int64)
    columns["timestamp"] = (frame_index / fps).astype(np.float32)
    columns["frame_index"] = frame_index
    columns["episode_index"] = np.repeat(np.arange(len(eps)), lengths).astype(np.int64)
    columns["index"] = np.arange(starts[-1], dtype=np.int64)
    columns["task_index"] = np.repeat([tasks.index(task_of(e)) for e in eps], lengths).astype(np.int64)
    features = _features(cameras, image_size)

    tmp = Path(tempfile.mkdtemp(prefix=".writing-", dir=root))
    try:
        table = pa.table({k: arrow_column(pa, columns[k]) for k in features if k in columns})
        per_frame = table.nbytes / max(1, len(table))
        data_files = _split(lengths, per_frame * np.asarray(lengths, float), DATA_FILE_MB)
        for (chunk, file), members in _groups(data_files):
            lo, hi = starts[members[0]], starts[members[-1] + 1]
            _write_parquet(pq, table.slice(lo, hi - lo), tmp / DATA_PATH.format(chunk_index=chunk, file_index=file))
        video_cols, video_info = {}, {}
        for cam in cameras:
            key = video_key(cam)
            clips = [d / f"{cam}.mp4" for d in episodes]
            files = _split(lengths, np.array([c.stat().st_size for c in clips], float), VIDEO_FILE_MB)
            video_cols.update({f"videos/{key}/chunk_index": [c for c, _ in files],
                               f"videos/{key}/file_index": [f for _, f in files]})
            from_ts, to_ts = [], []
            for (chunk, file), members in _groups(files):
                _concatenate([clips[m] for m in members],
                             tmp / VIDEO_PATH.format(video_key=key, chunk_index=chunk, file_index=file))
                t = 0.0
                for m in members:
                    from_ts.append(t)
                    t += lengths[m] / fps
                    to_ts.append(t)
            video_cols[f"videos/{key}/from_timestamp"] = from_ts
            video_cols[f"videos/{key}/to_timestamp"] = to_ts
            video_info[key] = _video_info(tmp / VIDEO_PATH.format(video_key=key, chunk_index=0, file_index=0))
        for key, info in video_info.items():
            features[key]["info"] = info

        # ---- meta
        ep_table = {
            "episode_index": np.arange(len(eps), dtype=np.int64),
            "tasks": [[task_of(e)] for e in eps],
            "length": np.asarray(lengths, dtype=np.int64),
            "data/chunk_index": [c for c, _ in data_files], "data/file_index": [f for _, f in data_files],
            "dataset_from_index": starts[:-1], "dataset_to_index": starts[1:],
            **video_cols,
            "meta/episodes/chunk_index": [0] * len(eps), "meta/episodes/file_index": [0] * len(eps),
        }
        for k in ("key", "object", "seed", "trial_index", "success", "failure_reason", "failed_primitive"):
            ep_table[f"extretarget/{k}"] = [e.get(k) for e in eps]
        for k in ("scene", "perturb", "goals", "contacts"):
            ep_table[f"extretarget/{k}"] = [json.dumps(e.get(k)) for e in eps]
        ep_table["extretarget/trace"] = [str(Path(d).resolve().relative_to(root.resolve()) / TRACE_FILE)
                                         for d in episodes]
        ep_table["extretarget/final_object_pose"] = [list(map(float, e["final_object_pose"])) for e in eps]
        _write_parquet(pq, pa.table({k: _column(pa, v) for k, v in ep_table.items()}),
                       tmp / EPISODES_PATH.format(chunk_index=0, file_index=0))
        _write_tasks(pa, pq, tasks, tmp / "meta/tasks.parquet")
        stats = {k: feature_stats(columns[k]) for k in columns if len(columns[k])}
        for cam in cameras:
            stats[video_key(cam)] = _aggregate_images([json.loads((d / "image_stats.json").read_text())[cam]
                                                       for d in episodes])
        info = {
            "codebase_version": CODEBASE_VERSION, "robot_type": robot_type,
            "total_episodes": len(eps), "total_frames": int(starts[-1]), "total_tasks": len(tasks),
            "chunks_size": CHUNKS_SIZE, "data_files_size_in_mb": DATA_FILE_MB,
            "video_files_size_in_mb": VIDEO_FILE_MB, "fps": fps,
            "splits": {"train": f"0:{len(eps)}"}, "data_path": DATA_PATH,
            "video_path": VIDEO_PATH if cameras else None, "features": features,
            "extretarget": {"labels": {k: labels[k] for k in LABELS},
                            "successes": sum(bool(e["success"]) for e in eps)},
        }
        (tmp / "meta").mkdir(parents=True, exist_ok=True)
        (tmp / "meta/stats.json").write_text(json.dumps(stats, indent=1))
        (tmp / "meta/info.json").write_text(json.dumps(info, indent=1))
        for part in ("meta", "data", "videos"):       # the new files replace the old ones
            shutil.rmtree(root / part, ignore_errors=True)
            if (tmp / part).exists():
                (tmp / part).rename(root / part)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return info


# ----------------------------------------------------------------------------------- pieces
def _features(cameras, image_size) -> dict:
    f = {k: {"dtype": "float32", "shape": [len(n)], "names": list(n)} for k, n in VECTORS.items()}
    f["step_index"] = {"dtype": "int64", "shape": [1], "names": None,
                       "description": "plan step (-1 while relocating to the next step's contact)"}
    f["primitive_index"] = {"dtype": "int64", "shape": [1], "names": None,
                            "description": "index into info.extretarget.labels.primitive_index"}
    f["contact_index"] = {"dtype": "int64", "shape": [1], "names": None,
                          "description": "contact configuration sigma (object-env | robot-object), "
                                         "index into info.extretarget.labels.contact_index"}
    w, h = image_size
    for cam in cameras:
        # its "info" (codec, pix_fmt, fps, size) is read from the written file, as lerobot does
        f[video_key(cam)] = {"dtype": "video", "shape": [h, w, 3], "names": ["height", "width", "channels"]}
    return {**f, **DEFAULT_FEATURES}


def _vocabulary(first: list[str], groups) -> list[str]:
    """`first`, then every further label in order of appearance."""
    out = list(first)
    seen = set(out)
    for g in groups:
        for v in g:
            v = str(v)
            if v not in seen:
                seen.add(v)
                out.append(v)
    return out


def _indices(values: np.ndarray, vocabulary: list[str]) -> np.ndarray:
    lookup = {v: i for i, v in enumerate(vocabulary)}
    return np.array([lookup[str(v)] for v in values], dtype=np.int64)


def _split(lengths, sizes, limit_mb: float) -> list[tuple[int, int]]:
    """(chunk, file) of each episode: episodes fill a file in order until it would pass limit_mb."""
    out, chunk, file, used = [], 0, 0, 0.0
    for size in sizes:
        size_mb = float(size) / 2**20
        if used and used + size_mb > limit_mb:
            used = 0.0
            file += 1
            if file == CHUNKS_SIZE:
                chunk, file = chunk + 1, 0
        out.append((chunk, file))
        used += size_mb
    return out


def _groups(files: list[tuple[int, int]]):
    """(chunk, file) -> the episodes in it, in order."""
    groups: dict[tuple[int, int], list[int]] = {}
    for i, cf in enumerate(files):
        groups.setdefault(cf, []).append(i)
    return groups.items()


def _column(pa, v):
    return pa.array(v.tolist() if isinstance(v, np.ndarray) else v)


def _write_parquet(pq, table, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(table, path, compression="snappy")


def _write_tasks(pa, pq, tasks: list[str], path: Path) -> None:
    """tasks.parquet as lerobot writes it (`pandas.DataFrame({"task_index": ...}, index=tasks)
    .to_parquet`): the task strings are the frame's index, which pandas restores from the schema's
    "pandas" metadata (so pandas is not needed here)."""
    table = pa.table({"task_index": pa.array(np.arange(len(tasks), dtype=np.int64)),
                      "__index_level_0__": pa.array(tasks, type=pa.string())})
    meta = {"index_columns": ["__index_level_0__"],
            "column_indexes": [{"name": None, "field_name": None, "pandas_type": "unicode",
                                "numpy_type": "object", "metadata": {"encoding": "UTF-8"}}],
            "columns": [{"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
                         "numpy_type": "int64", "metadata": None},
                        {"name": None, "field_name": "__index_level_0__", "pandas_type": "unicode",
                         "numpy_type": "object", "metadata": None}],
            "creator": {"library": "pyarrow", "version": pa.__version__}, "pandas_version": "2.2.3"}
    _write_parquet(pq, table.replace_schema_metadata({b"pandas": json.dumps(meta).encode()}), path)


def _concatenate(clips: list[Path], out: Path) -> None:
    """The clips one after the other in one mp4, packets copied (no re-encoding), as lerobot's
    `concatenate_video_files` does: ffmpeg's concat demuxer, then a remux."""
    av = import_extra("av", "dataset", "writing videos")
    out.parent.mkdir(parents=True, exist_ok=True)
    listing = out.with_suffix(".ffconcat")
    listing.write_text("ffconcat version 1.0\n" + "".join(f"file '{c.resolve()}'\n" for c in clips))
    try:
        with av.open(str(listing), "r", format="concat", options={"safe": "0"}) as src, \
                av.open(str(out), "w", options={"movflags": "faststart"}) as dst:
            s_in = src.streams.video[0]
            s_out = dst.add_stream_from_template(template=s_in, opaque=True)
            s_out.time_base = s_in.time_base
            for packet in src.demux(s_in):
                if packet.dts is None:
                    continue
                packet.stream = s_out
                dst.mux(packet)
    finally:
        listing.unlink(missing_ok=True)


def _video_info(path: Path) -> dict:
    """A video feature's `info`, read from the file as lerobot's `get_video_info` does."""
    av = import_extra("av", "dataset", "writing videos")
    with av.open(str(path)) as f:
        s = f.streams.video[0]
        return {"video.height": s.height, "video.width": s.width, "video.codec": s.codec.canonical_name,
                "video.pix_fmt": s.pix_fmt, "video.is_depth_map": False, "video.fps": int(s.base_rate),
                "video.channels": 3, "has_audio": len(f.streams.audio) > 0}


def _aggregate_images(stats: list[dict]) -> dict:
    """Episodes' image stats pooled as lerobot's `aggregate_feature_stats` pools them (means and
    variances weighted by count; quantiles as count-weighted means)."""
    counts = np.array([s["count"][0] for s in stats], dtype=float)
    w = counts[:, None, None, None] / counts.sum()
    mean = np.array([s["mean"] for s in stats])
    var = np.array([s["std"] for s in stats]) ** 2
    total = (w * mean).sum(0)
    out = {"min": np.min([s["min"] for s in stats], 0), "max": np.max([s["max"] for s in stats], 0),
           "mean": total, "std": np.sqrt((w * (var + (mean - total) ** 2)).sum(0)),
           "count": np.array([int(counts.sum())])}
    for q in (k for k in stats[0] if k.startswith("q")):
        out[q] = (w * np.array([s[q] for s in stats])).sum(0)
    return {k: np.asarray(v).tolist() for k, v in out.items()}
