"""Generate large valid behaviour files, for the load benchmark and tests."""

from __future__ import annotations


def generate_behaviour_text(states: int = 1000, transitions_per_state: int = 10) -> str:
    """A valid flat behaviour: `states` leaves with `transitions_per_state` transitions each.

    State i goes to i+1 on `next` (a ring, so every state is reachable and the
    initial state s0 can always be reached again), to s0 on `aborted`, and to
    states spread over the ring on the other events.
    """
    if states < 1 or transitions_per_state < 2:
        raise ValueError("need at least 1 state and 2 transitions per state")
    lines = ["version: 1", "initial: s0", "defaults: {server_timeout: 5.0}", "states:"]
    for i in range(states):
        lines.append(f"  s{i}:")
        lines.append(f"    action: bench/s{i}")
        lines.append(f"    description: generated state {i}")
        lines.append(f"    resources: {{speaker: node{i % 10}}}")
        lines.append("    transitions:")
        lines.append(f"      next: s{(i + 1) % states}")
        lines.append("      aborted: s0")
        for k in range(transitions_per_state - 2):
            lines.append(f"      e{k}: s{(i * 7 + k * 13 + 1) % states}")
    return "\n".join(lines) + "\n"
