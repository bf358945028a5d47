"""How a scenario argument is read: a path, TOML text, or a dict."""

import json
import os


def scenario_arg(scenario):
    """(kind, value) for the native loader: ``path`` for an os.PathLike or a one-line str
    naming a file, ``toml`` for a str holding TOML text, ``json`` for a dict (a TOML table)."""
    if isinstance(scenario, dict):
        return "json", json.dumps(scenario)
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        if "\n" in scenario or ("=" in scenario and not os.path.exists(scenario)):
            return "toml", scenario
        return "path", scenario
    raise TypeError(
        f"scenario: expected a path, TOML text or a dict, got {type(scenario).__name__}"
    )
