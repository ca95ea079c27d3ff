"""Scripted test modules for controller tests: action servers with a chosen behaviour.

Fakes for unit tests of the controller only; the real modules live in cyborg.modules.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field
from typing import Any

from cyborg.behaviour.model import Behaviour, Limits, StateSpec
from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineResult
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node


@dataclass
class Script:
    """What a scripted module does with each goal."""

    mode: str = "run"  # run | succeed | abort | ignore_cancel | raise
    after: float = 1.0
    cancel_delay: float = 0.0


@dataclass
class ScriptedModule:
    node: Node
    action: str
    script: Script = field(default_factory=Script)
    goals: list[Any] = field(default_factory=list)
    cancelled: int = 0
    running: int = 0

    def __post_init__(self) -> None:
        self.server = self.node.action_server(self.action, StateMachineAction, self.execute)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        self.goals.append(goal.goal)
        self.running += 1
        script = self.script
        try:
            if script.mode == "run":
                await asyncio.sleep(1e9)
            await asyncio.sleep(script.after)
            if script.mode == "abort":
                goal.abort(StateMachineResult("aborted", "scripted abort"), "scripted abort")
                return None
            if script.mode == "raise":
                raise RuntimeError("scripted crash")
            if script.mode == "ignore_cancel":
                while True:
                    try:
                        await asyncio.sleep(1e9)
                    except asyncio.CancelledError:
                        self.cancelled += 1  # and carry on regardless
            return StateMachineResult("succeeded", "scripted success")
        except asyncio.CancelledError:
            self.cancelled += 1
            if script.cancel_delay:
                await asyncio.shield(asyncio.sleep(script.cancel_delay))
            raise
        finally:
            self.running -= 1


def build(spec: dict[str, Any], initial: str) -> Behaviour:
    """A Behaviour from a nested dict (tests only; files go through the loader).

    `{"idle": {"action": "m/idle", "transitions": {...}, "resources": {...}},
      "nav": {"initial": "a", "states": {...}}, "par": {"parallel": True, "states": {...}}}`
    """
    states: dict[str, StateSpec] = {}

    def add(name: str, raw: dict[str, Any], parent: str | None) -> None:
        children = raw.get("states", {})
        kind = "parallel" if raw.get("parallel") else ("compound" if children else "leaf")
        states[name] = StateSpec(
            name=name,
            kind=kind,  # type: ignore[arg-type]
            action=raw.get("action"),
            transitions=dict(raw.get("transitions", {})),
            resources={
                k: tuple([v] if isinstance(v, str) else v)
                for k, v in raw.get("resources", {}).items()
            },
            limits=Limits(**raw.get("limits", {})),
            parent=parent,
            children=tuple(children),
            initial=raw.get("initial"),
        )
        for child, child_raw in children.items():
            add(child, child_raw, name)

    for name, raw in spec.items():
        add(name, raw, None)
    return Behaviour(initial=initial, states=states)
