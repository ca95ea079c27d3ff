"""A hypothesis strategy of random valid behaviour documents, for any property test.

`behaviours()` draws a plain dict (dump it with `yaml.safe_dump` and load it with
`load_behaviour_text`): leaves with and without actions, compound and parallel
states, resources, limits, inherited transitions. Every state is reachable and
every leaf can get back to the initial state.
"""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st


@st.composite
def behaviours(draw: st.DrawFn) -> dict[str, Any]:
    """A random valid behaviour document: leaves, compound and parallel states.

    Top-level states form a ring on `next` and go back to the initial state on
    `aborted`; the children of a compound state form a ring on `step_d<depth>`;
    leaves get extra transitions to top-level states; each parallel region uses
    its own resource names.
    """
    counter = iter(range(10_000))
    top_names: list[str] = []

    def state(depth: int, region: str | None) -> tuple[str, dict[str, Any]]:
        name = f"s{next(counter)}"
        kinds = ["leaf"] if depth >= 2 else ["leaf", "leaf", "compound", "parallel"]
        if region is not None and depth >= 1:
            kinds = [k for k in kinds if k != "parallel"]
        kind = draw(st.sampled_from(kinds))
        body: dict[str, Any] = {"description": f"state {name}"}
        if draw(st.booleans()):
            body["limits"] = {
                "max_duration": draw(st.floats(1, 1000, allow_nan=False)),
                "preempt_timeout": draw(st.sampled_from([0, 0.5, 3])),
            }
        if kind == "leaf":
            if draw(st.booleans()):
                body["action"] = f"module_{name}/{name}"
            resource = f"r_{region}" if region else draw(st.sampled_from(["speaker", "base"]))
            nodes = draw(st.lists(st.sampled_from(["node_a", "node_b", "/node_c"]), max_size=2))
            if nodes:
                body["resources"] = {resource: nodes[0] if len(nodes) == 1 else nodes}
            return name, body
        count = draw(st.integers(2 if kind == "parallel" else 1, 3))
        children: dict[str, Any] = {}
        for _ in range(count):
            child_region = region
            if kind == "parallel":
                child_region = f"{name}_{len(children)}"
            child, child_body = state(depth + 1, child_region)
            children[child] = child_body
        names = list(children)
        if kind == "parallel":
            body["parallel"] = True
        else:
            body["initial"] = draw(st.sampled_from(names))
            for i, child in enumerate(names):
                transitions = children[child].setdefault("transitions", {})
                transitions[f"step_d{depth}"] = names[(i + 1) % len(names)]
        body["states"] = children
        return name, body

    states: dict[str, Any] = {}
    for _ in range(draw(st.integers(1, 5))):
        name, body = state(0, None)
        states[name] = body
        top_names.append(name)
    for i, name in enumerate(top_names):
        transitions = states[name].setdefault("transitions", {})
        transitions["next"] = top_names[(i + 1) % len(top_names)]
        transitions["aborted"] = top_names[0]

    def add_extras(body: dict[str, Any]) -> None:
        for child in body.get("states", {}).values():
            add_extras(child)
        if "states" not in body:
            for k in range(draw(st.integers(0, 2))):
                body.setdefault("transitions", {})[f"x_{k}"] = draw(st.sampled_from(top_names))

    for body in states.values():
        add_extras(body)
    return {"version": 1, "initial": top_names[0], "states": states}
