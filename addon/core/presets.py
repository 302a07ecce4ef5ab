"""Presets: JSON files (keys = the native Options field names, plus ``name`` and
``description``), shipped in ``presets/`` and saved by the user into a folder of their own."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

META_KEYS = ("name", "description")
_SAFE = re.compile(r"[^A-Za-z0-9_.-]+")


class PresetError(ValueError):
    """A preset that cannot be read or saved (the message names the file)."""


@dataclass(frozen=True)
class Preset:
    name: str  # the file stem: what is selected and passed around
    path: Path | None  # None: the built-in defaults (no default.json found)
    label: str  # the "name" key, or the stem
    description: str
    user: bool  # from the user's folder


def shipped_dirs(addon_dir: Path) -> list[Path]:
    """Where the shipped presets are: inside the installed add-on (``presets/``), or in a
    checkout next to the add-on folder."""
    addon_dir = Path(addon_dir)
    for candidate in (addon_dir / "presets", addon_dir.parent / "presets"):
        if candidate.is_dir() and any(candidate.glob("*.json")):
            return [candidate]
    return []


def list_presets(dirs: list[Path], user_dir: Path | None = None) -> list[Preset]:
    """Every preset, sorted by name; a user preset replaces a shipped one of the same name.
    Files that are not valid JSON objects are left out (see :func:`load`)."""
    found: dict[str, Preset] = {}
    sources = [(Path(d), False) for d in dirs] + ([(Path(user_dir), True)] if user_dir else [])
    for folder, user in sources:
        if not folder.is_dir():
            continue
        for path in sorted(folder.glob("*.json")):
            try:
                data = _read(path)
            except PresetError:
                continue
            found[path.stem] = Preset(path.stem, path, str(data.get("name") or path.stem),
                                      str(data.get("description") or ""), user)
    if "default" not in found:
        found["default"] = Preset("default", None, "Default", "The built-in defaults", False)
    return [found[k] for k in sorted(found, key=lambda s: (s != "default", s))]


def _read(path: Path) -> dict:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as e:
        raise PresetError(f"{path}: cannot read the preset ({e.strerror or e})") from e
    except json.JSONDecodeError as e:
        raise PresetError(f"{path}: not valid JSON (line {e.lineno}: {e.msg})") from e
    if not isinstance(data, dict):
        raise PresetError(f"{path}: a preset must be a JSON object")
    return data


def load(path: Path | None) -> dict:
    """The options of a preset file, without its ``name`` / ``description`` (``None``: the
    built-in defaults, i.e. no options)."""
    if path is None:
        return {}
    return {k: v for k, v in _read(path).items() if k not in META_KEYS}


def find(presets: list[Preset], name: str) -> Preset:
    for p in presets:
        if p.name == name:
            return p
    known = ", ".join(p.name for p in presets) or "none"
    raise PresetError(f"unknown preset '{name}' (known: {known})")


def file_name(name: str) -> str:
    """A safe file stem for a preset name typed by the user."""
    stem = _SAFE.sub("_", name.strip()).strip("._")
    if not stem:
        raise PresetError(f"'{name}' is not usable as a preset name")
    return stem


def save(folder: Path, name: str, options: dict, description: str = "",
         validate=None) -> Path:
    """Writes ``options`` as ``<folder>/<name>.json`` (creating the folder), replacing a user
    preset of that name. ``validate(options)`` (e.g. ``segtransfer.resolve_options``) raises
    for options the native core does not know; nothing is written then."""
    options = {k: v for k, v in options.items() if k not in META_KEYS}
    if validate is not None:
        validate(options)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{file_name(name)}.json"
    data = {"name": name.strip(), "description": description, **options}
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    tmp.replace(path)
    return path


def merge(base: dict, overrides: dict) -> dict:
    """``overrides`` on top of ``base``, merging nested objects (stages) key by key."""
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out
