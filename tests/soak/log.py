"""The soak's log on disk: every recorder record as one JSON line, as the demo writes it.

The recorder also keeps every record in memory (scenario checks read them);
over a day that is a growing heap (mostly motivator decisions), so the soak
writes each record here and empties the recorder's lists now and then: what
is measured is the system's memory, and the log checked is this file.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from cyborg.launch.recorder import Recorder

_IN_MEMORY = ("transitions", "utterances", "emotions", "poses", "decisions", "heard", "cut")


@dataclass(frozen=True, slots=True)
class LoggedTransition:
    event: str
    from_state: str
    to_state: str


class JsonLog:
    def __init__(self, recorder: Recorder, path: Path) -> None:
        self.recorder = recorder
        self.path = path
        self._file: IO[str] = path.open("w", encoding="utf-8")
        for old in recorder.transitions:  # recorded before the log was opened
            self._write(
                {
                    "kind": "state",
                    "event": old.event,
                    "from_state": old.from_state,
                    "to_state": old.to_state,
                    "time": old.time,
                }
            )
        recorder.listen(self._write)

    def _write(self, record: dict[str, Any]) -> None:
        self._file.write(json.dumps(record) + "\n")

    def flush_memory(self) -> None:
        """Empty the recorder's in-memory copies (everything is in the file)."""
        for name in _IN_MEMORY:
            getattr(self.recorder, name).clear()

    def transitions(self) -> list[LoggedTransition]:
        self._file.flush()
        found = []
        with self.path.open(encoding="utf-8") as handle:
            for text in handle:
                record = json.loads(text)
                if record["kind"] == "state":
                    found.append(
                        LoggedTransition(record["event"], record["from_state"], record["to_state"])
                    )
        return found

    def close(self) -> None:
        self._file.close()
