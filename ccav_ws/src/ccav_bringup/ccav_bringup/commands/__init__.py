"""The `ccav` commands, one module each: `add_parser(subparsers)` registers the command (its
handler set with `set_defaults(handler=...)`), the handler runs it and returns the exit status.
Modules import only the standard library at the top, so `ccav --help` answers at once."""

from __future__ import annotations

from ccav_bringup.commands import (
    algorithms,
    bag,
    cctc,
    cells,
    demo,
    evaluation,
    experiment,
    keys,
    launch,
    params,
    route,
    scenario,
    test,
    view,
)

# In `ccav --help` order.
COMMANDS = (
    demo,
    launch,
    params,
    evaluation,
    view,
    bag,
    cctc,
    cells,
    scenario,
    route,
    algorithms,
    experiment,
    keys,
    test,
)
