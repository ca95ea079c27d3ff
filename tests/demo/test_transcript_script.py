"""scripts/demo_transcript.py: docs/demo.md's five-minute transcript is regenerated from a
real `cyborg demo --script` run, and `--check` (CI) fails on a stale page without touching it."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]


def load() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "demo_transcript", ROOT / "scripts" / "demo_transcript.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_transcript_goes_between_the_markers_and_nowhere_else() -> None:
    script = load()
    page = f"intro\n{script.BEGIN}\nold text\n{script.END}\noutro\n"
    assert (
        script.with_transcript(page, "new\n")
        == f"intro\n{script.BEGIN}\n```text\nnew\n```\n{script.END}\noutro\n"
    )
    with pytest.raises(SystemExit, match="markers"):
        script.with_transcript("no markers here", "new")


def test_check_fails_on_a_stale_page_and_a_rewrite_makes_it_current(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = load()
    talk = tmp_path / "talk.txt"
    talk.write_text("hello\n/wait 3\nwhat can you do\n/wait 5\n", encoding="utf-8")
    doc = tmp_path / "demo.md"
    stale = f"# page\n{script.BEGIN}\n```text\nan old run\n```\n{script.END}\n"
    doc.write_text(stale, encoding="utf-8")
    args = ["--doc", str(doc), "--script", str(talk)]
    assert script.main([*args, "--check"]) == 1
    assert doc.read_text(encoding="utf-8") == stale
    assert "out of date" in capsys.readouterr().out
    assert script.main(args) == 0
    page = doc.read_text(encoding="utf-8")
    assert 'you said: "hello"' in page and "robot says:" in page and "an old run" not in page
    assert script.main([*args, "--check"]) == 0  # the same seed, the same run


def test_the_page_in_the_repository_has_the_markers() -> None:
    script = load()
    page = (ROOT / "docs" / "demo.md").read_text(encoding="utf-8")
    assert page.count(script.BEGIN) == 1 and page.count(script.END) == 1
