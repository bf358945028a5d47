"""How a scenario argument is read: a path, a packaged scenario's name, TOML text, or a dict."""

from __future__ import annotations

import json
import os
from typing import Any, Union

from . import packaged

#: What ``run`` and ``check`` take as a scenario.
ScenarioLike = Union[str, os.PathLike[str], dict[str, Any]]


def scenario_arg(scenario: ScenarioLike) -> tuple[str, str]:
    """(kind, value) for the native loader: ``path`` for an os.PathLike, a one-line str naming
    a file, or a bare name (no folder part, no such file here) of a packaged scenario, made
    its path; ``toml`` for a str holding TOML text; ``json`` for a dict (a TOML table)."""
    if isinstance(scenario, dict):
        return "json", json.dumps(scenario)
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        if "\n" in scenario or ("=" in scenario and not os.path.exists(scenario)):
            return "toml", scenario
        if packaged.is_bare_name(scenario):
            return "path", str(packaged.scenario_path(scenario))
        return "path", scenario
    raise TypeError(
        f"scenario: expected a path, a packaged scenario's name, TOML text or a dict, got {type(scenario).__name__}"
    )
