"""Property test: random valid behaviours, random modules, random event streams.

At every transition and at the end: exactly one active state per region, no
resource held by two active states, every published transition allowed by the
file; and a module only runs while its state is active (or being preempted).
"""

from __future__ import annotations

from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cyborg.controller.invariants import (
    configuration_problems,
    resource_problems,
    transition_problems,
)
from cyborg.controller.node import ControllerNode
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import Transition
from cyborg.msgs.std_msgs import String
from tests.controller.scripted import Script, ScriptedModule, build

EVENTS = ["e0", "e1", "e2", "e3", "e4"]
RESOURCES = ["speaker", "base", "face"]


@st.composite
def behaviours(draw: st.DrawFn) -> dict[str, Any]:
    """A valid behaviour: flat states, a compound state, and maybe a parallel state."""
    counter = iter(range(1000))
    names: list[str] = []

    def leaf(resource_pool: list[str]) -> tuple[str, dict[str, Any]]:
        name = f"s{next(counter)}"
        names.append(name)
        resources = draw(st.lists(st.sampled_from(resource_pool), max_size=2, unique=True))
        return name, {"action": f"mod{name}/act", "resources": {r: f"mod{name}" for r in resources}}

    spec: dict[str, Any] = {}
    leaves: list[dict[str, Any]] = []
    for _ in range(draw(st.integers(1, 4))):
        name, raw = leaf(RESOURCES)
        spec[name] = raw
        leaves.append(raw)
    if draw(st.booleans()):
        children = dict(leaf(RESOURCES) for _ in range(draw(st.integers(2, 3))))
        leaves.extend(children.values())
        spec["group"] = {"initial": next(iter(children)), "states": children}
        names.append("group")
    if draw(st.booleans()):
        regions = {}
        for region in range(2):
            pool = [f"r{region}_{r}" for r in RESOURCES]  # regions share no resource
            children = dict(leaf(pool) for _ in range(2))
            leaves.extend(children.values())
            regions[f"region{region}"] = {"initial": next(iter(children)), "states": children}
        spec["dual"] = {"parallel": True, "states": regions}
        names.append("dual")
    first = next(iter(spec))
    targets = [n for n in names if not n.startswith("region")]
    for raw in leaves:
        transitions = draw(
            st.dictionaries(st.sampled_from(EVENTS), st.sampled_from(targets), max_size=3)
        )
        if draw(st.booleans()):
            transitions["succeeded"] = draw(st.sampled_from(targets))
        transitions["aborted"] = first
        raw["transitions"] = transitions
    return {"spec": spec, "initial": first}


scripts = st.builds(
    Script,
    mode=st.sampled_from(["run", "succeed", "abort", "ignore_cancel", "raise"]),
    after=st.floats(0.05, 3.0),  # 0 would let succeeded->self loop in zero time
    cancel_delay=st.sampled_from([0.0, 0.0, 0.3, 3.0]),
)
streams = st.lists(st.tuples(st.sampled_from([*EVENTS, "nope"]), st.floats(0.0, 1.5)), max_size=40)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(behaviours(), st.data(), streams)
def test_invariants_hold_at_every_instant(
    generated: dict[str, Any], data: st.DataObject, stream: list[tuple[str, float]]
) -> None:
    behaviour = build(generated["spec"], generated["initial"])
    with EmbeddedSystem(seed=3) as sim:
        modules: dict[str, ScriptedModule] = {}
        for leaf in behaviour.leaves():
            assert leaf.action is not None
            modules[leaf.name] = ScriptedModule(
                sim.node(leaf.action.split("/")[0]), "/" + leaf.action, data.draw(scripts)
            )
        controller = ControllerNode(sim.node("cyborg_controller"), behaviour)
        problems: list[str] = []

        def check(transition: Transition) -> None:
            problems.extend(transition_problems(behaviour, transition))
            problems.extend(configuration_problems(behaviour, controller.engine.active_states()))
            problems.extend(resource_problems(behaviour, transition.to_states))
            # after the preemption phase no module of an inactive state may still run,
            # unless it refused the cancel and was abandoned
            for name, module in modules.items():
                refuses = module.script.mode == "ignore_cancel" or module.script.cancel_delay >= 2
                if module.running and name not in transition.to_states and not refuses:
                    problems.append(f"module of {name} still runs after {transition}")

        controller.on_transition(check)
        controller.start()
        user = sim.node("user")
        pub = user.publisher("/cyborg_controller/register_event", String)

        async def drive() -> None:
            for event, delay in stream:
                pub.publish(String(event))
                await user.sleep(delay)
            await user.sleep(5.0)

        sim.run(drive())
        assert not problems, problems
        assert controller.history, "the initial state was never entered"
