"""The command line as a user sees it: no PyBullet build banner, a --version."""

import os
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*args):
    return subprocess.run([sys.executable, "-m", "extretarget.cli", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def test_a_command_that_loads_pybullet_prints_no_build_banner(tmp_path):
    r = _run("retarget", "demos/grasping_pivot.yaml", "scenes/grasping_pivot_test.yaml",
             "-o", str(tmp_path / "plan.yaml"))
    assert r.returncode == 0, r.stderr
    assert "build time" not in r.stdout + r.stderr


def test_version():
    r = _run("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"extretarget {version('extretarget')}"


def test_writing_a_plan_to_a_device_writes_through_it(tmp_path):
    import os

    fifo = tmp_path / "plan.fifo"           # stands in for -o /dev/null: not a regular file
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE, text=True)
    r = _run("retarget", "demos/grasping_pivot.yaml", "scenes/grasping_pivot_test.yaml", "-o", str(fifo))
    out = reader.communicate(timeout=60)[0]
    assert r.returncode == 0, r.stderr
    assert "steps:" in out and not fifo.with_name("plan.fifo.tmp").exists()
    assert not fifo.is_file()               # still the fifo, not replaced by a file


def test_a_video_that_cannot_be_written_fails_before_the_trial(tmp_path):
    # before: an .mp4 without imageio's ffmpeg plugin failed with a traceback after the whole
    # rollout had been rendered (a minute); an .avi likewise
    for name in ("rollout.avi", "rollout"):
        out = tmp_path / "sub" / name
        r = _run("execute", "demos/grasping_pivot.yaml", "scenes/grasping_pivot_test.yaml", "--video", str(out))
        assert r.returncode == 2, r.stderr
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and "--video" in lines[0] and ".gif" in lines[0], r.stderr
        assert "Traceback" not in r.stderr and not out.exists() and not out.parent.exists()
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        r = _run("execute", "demos/grasping_pivot.yaml", "scenes/grasping_pivot_test.yaml", "--video",
                 str(tmp_path / "rollout.mp4"))
        assert r.returncode == 2 and "imageio[ffmpeg]" in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_primitives_lists_each_with_its_contact_configuration_and_origin():
    from extretarget.primitives import BUILT_IN

    r = subprocess.run([sys.executable, "-m", "extretarget.cli", "primitives"], cwd=ROOT, capture_output=True,
                       text=True, timeout=120, env={**os.environ, "COLUMNS": "200"})
    assert r.returncode == 0, r.stderr
    rows = {line.split("│")[1].strip(): [c.strip() for c in line.split("│")[2:5]]
            for line in r.stdout.splitlines() if line.startswith("│") and line.split("│")[1].strip()}
    for p in BUILT_IN.values():
        assert rows[p.name][0] == ", ".join(p.object_env)
        assert rows[p.name][1].startswith(p.robot_object or "none")
        assert rows[p.name][2] == "built-in"
