"""Where the operator's token comes from: the environment, not a command line `ps` shows.

Every user of the machine can read every process's arguments (`ps`, /proc),
so a token on a command line is a token given away. `CYBORG_DASHBOARD_TOKEN`
is read by `cyborg dashboard`, `cyborg replay`, `cyborg demo --dashboard`
and `cyborg console`; the `--token` options stay (their names are a
contract) and warn, and the console hint the dashboard prints uses the
variable.
"""

from __future__ import annotations

import os
import shlex

from cyborg.errors import CyborgError

TOKEN_ENV = "CYBORG_DASHBOARD_TOKEN"
VISIBLE_WARNING = (
    f"--token is visible to every user of this machine (ps): set {TOKEN_ENV} in the "
    "environment instead"
)


def given_token(option: str | None, warn: bool = True) -> str | None:
    """The token from `--token` (warning that `ps` shows it) or else `TOKEN_ENV`; None when
    neither is set. An empty variable counts as unset; an empty option is an error."""
    if option is not None:
        if not option.strip():
            raise CyborgError("--token must not be empty")
        if warn:
            import sys

            print(f"cyborg: {VISIBLE_WARNING}", file=sys.stderr, flush=True)
        return option
    value = os.environ.get(TOKEN_ENV, "")
    return value if value.strip() else None


def console_hint(ws_url: str, token: str | None) -> str:
    """The command that attaches `cyborg console`, the token in its environment."""
    command = f"cyborg console --url {ws_url}"
    if token:
        command = f"{TOKEN_ENV}={shlex.quote(token)} {command}"
    return command
