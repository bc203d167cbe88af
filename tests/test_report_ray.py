"""`report run --ray`: the same trials as Ray tasks on a real local Ray instance give the same records
(and so the same tables) as the process pool. Skipped when Ray is not installed."""

from __future__ import annotations

import os

import pytest

ray = pytest.importorskip("ray")

from extretarget.report.runner import run_suite  # noqa: E402
from extretarget.report.suite import load_suite, plan_trials  # noqa: E402
from extretarget.report.tables import show  # noqa: E402

from test_report import DEMO, FAKE, SCENE, TESTS, comparable, records_of, suite_text  # noqa: E402


@pytest.fixture
def local_ray(monkeypatch):
    # Ray's workers inherit this environment: they must import the fake trial function.
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]))
    # a new instance, whatever cluster the machine has running (or left a current-cluster file of)
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_ray_matches_pool(tmp_path, local_ray):
    (tmp_path / "scene.yaml").write_text(SCENE)
    (tmp_path / "demo.yaml").write_text(DEMO)
    (tmp_path / "suites").mkdir()
    path = tmp_path / "suites" / "test.yaml"
    path.write_text(suite_text(trials=3))
    plan = plan_trials(load_suite(path))
    via_ray = run_suite(plan, tmp_path / "ray", use_ray=True, workers=2, trial_fn=FAKE, progress=False)
    assert via_ray.ran == len(plan.trials) and not via_ray.errors
    assert ray.is_initialized()  # an instance the caller started is left running
    pool = run_suite(plan, tmp_path / "pool", workers=2, trial_fn=FAKE, progress=False)
    assert pool.ran == len(plan.trials)
    assert comparable(records_of(tmp_path / "ray")) == comparable(records_of(tmp_path / "pool"))
    show(tmp_path / "ray")
    show(tmp_path / "pool")
    for f in ("results.md", "results.csv"):
        assert (tmp_path / "ray" / f).read_text() == (tmp_path / "pool" / f).read_text()
    # Resuming under Ray repeats nothing.
    again = run_suite(plan, tmp_path / "ray", use_ray=True, workers=2, trial_fn=FAKE, progress=False)
    assert again.ran == 0 and again.already_done == len(plan.trials)
