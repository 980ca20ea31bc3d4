"""Role assignment (the paper's eq. 2-5) from Python."""

from __future__ import annotations

import json
from typing import Any

from hymas import _hymas

__all__ = ["solve"]


def solve(problem: dict[str, Any] | str) -> dict[str, Any]:
    """Solves a role-assignment problem, a dict (or its JSON text) in the format
    ``hymas roles solve`` reads (docs/formats.md), and returns the report ``hymas roles
    solve --json`` prints, as a dict. A malformed problem is a ``ValueError`` naming what
    is wrong."""
    text = problem if isinstance(problem, str) else json.dumps(problem)
    return json.loads(_hymas.roles_solve_json(text))
