"""The embedded launcher and its recorder."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher, ordered_modules


def test_every_module_starts_and_the_recorder_samples_poses(tmp_path: Path) -> None:
    config = SystemConfig(home=tmp_path, options={"music": {"duration": 5.0}})
    with EmbeddedLauncher(config) as launcher:
        assert set(launcher.modules) == {n for n, spec in MODULES.items() if spec.default}
        assert launcher.modules["music"].duration == 5.0
        launcher.run_for(120)
        recorder = launcher.recorder
        assert recorder.transitions[0].to_state == "idle"
        assert len(recorder.poses) >= 5  # the robot wandered
        gaps = [b.stamp - a.stamp for a, b in itertools.pairwise(recorder.poses)]
        assert min(gaps) >= 1.0 - 1e-6  # at most one pose per second
        assert recorder.decisions and recorder.emotions


def test_unknown_modules_are_refused() -> None:
    with pytest.raises(CyborgError, match="unknown module"):
        ordered_modules(["idle", "teleporter"])
    names = [spec.name for spec in ordered_modules()]
    assert names[-1] == "controller" and names.index("text_to_speech") < names.index("joke")


def test_the_base_logs_what_its_map_reader_skipped(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    far = tmp_path / "far.map"
    far.write_text('2D-Map\nCairn: Goal 1e30 0 0 "" ICON "moon"\nDATA\n0 0\n5000 5000\n')
    config = SystemConfig(home=tmp_path, map_path=far)
    with caplog.at_level("WARNING"), EmbeddedLauncher(config, modules=["base"]):
        pass
    assert any(f"map {far}: {far}:2:" in r.getMessage() for r in caplog.records), [
        r.getMessage() for r in caplog.records
    ]
