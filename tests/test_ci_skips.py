"""`CI=true` turns a skip for a missing optional system part into a failure (tests/conftest.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

CONFTEST = (Path(__file__).parent / "conftest.py").read_text()
SKIPS = """
import pytest

pytest.importorskip("no_such_module_here", reason="needs Chromium driven by playwright")
"""
TESTS = """
import pytest

@pytest.mark.skipif(True, reason="needs espeak-ng")
def test_marker():
    pass

def test_call():
    pytest.skip("needs ROS 2 (rclpy)")

def test_other_reason():
    pytest.skip("not run from a checkout")

@pytest.mark.xfail(reason="needs graphviz", run=False)
def test_xfail():
    pass
"""


@pytest.fixture
def suite(pytester: pytest.Pytester) -> pytest.Pytester:
    pytester.makeconftest(CONFTEST)
    pytester.makepyfile(test_parts=TESTS, test_module_skip=SKIPS)
    return pytester


def test_outside_ci_a_missing_part_is_a_skip(
    suite: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("CI", raising=False)
    result = suite.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(skipped=4, xfailed=1)


def test_in_ci_a_missing_part_fails_and_other_skips_stay(
    suite: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CI", "true")
    result = suite.runpytest("-p", "no:cacheprovider", "--continue-on-collection-errors")
    result.assert_outcomes(failed=1, errors=2, skipped=1, xfailed=1)
    result.stdout.fnmatch_lines(
        [
            "*CI=true, so a missing optional part fails: needs espeak-ng*",
            "*CI=true, so a missing optional part fails: needs ROS 2 (rclpy)*",
            "*CI=true, so a missing optional part fails: needs Chromium driven by playwright*",
        ]
    )
