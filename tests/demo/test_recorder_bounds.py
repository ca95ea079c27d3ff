"""The recorder's in-memory lists stay bounded in a long run (issue 19): records older
than `keep_s` go (a tenth of the window at a time), listeners still see every record,
and the lists are edited in place (scenario handles share them)."""

from __future__ import annotations

from typing import Any

from cyborg import names
from cyborg.launch.recorder import Recorder
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.std_msgs import String


def test_records_older_than_the_window_are_dropped_and_listeners_see_all() -> None:
    with EmbeddedSystem(seed=0) as system:
        recorder = Recorder(system.node("cyborg_recorder"), keep_s=100.0)
        seen: list[dict[str, Any]] = []
        recorder.listen(seen.append)
        shared = recorder.heard
        say = system.node("user").publisher(names.TEXT_FROM_SPEECH, String)
        for i in range(300):  # one line a second for 300 s
            say.publish(String(f"line {i}"))
            system.run_for(1.0)
        assert recorder.heard is shared
        assert len(seen) == 300
        kept = recorder.heard
        assert kept[-1] == "line 299"
        assert 100 <= len(kept) <= 111  # the window, plus at most a tenth before a cut
        assert kept == [f"line {i}" for i in range(300 - len(kept), 300)]


def test_a_list_emptied_from_outside_keeps_its_window_right() -> None:
    with EmbeddedSystem(seed=0) as system:
        recorder = Recorder(system.node("cyborg_recorder"), keep_s=100.0)
        say = system.node("user").publisher(names.TEXT_FROM_SPEECH, String)
        for i in range(150):
            if i == 50:
                recorder.heard.clear()  # as the soak's log does after writing them
            say.publish(String(f"line {i}"))
            system.run_for(1.0)
        assert recorder.heard == [f"line {i}" for i in range(150 - len(recorder.heard), 150)]
        assert 100 <= len(recorder.heard) <= 111
