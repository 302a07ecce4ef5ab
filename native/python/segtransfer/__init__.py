"""segtransfer: transfer a part segmentation from one mesh to many.

The compiled core lives in ``segtransfer._native``; this layer gives it a friendly call
signature. Errors: ``InputError`` (a ``ValueError``) for bad data, ``IoError`` (an ``OSError``)
for files, ``CancelledError`` when a ``CancelToken`` stopped the work.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from . import _native
from ._native import (
    CancelledError,
    CancelToken,
    Error,
    InputError,
    InternalError,
    IoError,
    Mesh,
    default_options,
    evaluate,
    label_accuracy,
    load_preset,
    match,
    methods,
    preset_names,
    read_labels,
    read_mesh,
    resolve_options,
    skeleton,
    skeleton_correspondence,
    write_labels,
)

__all__ = [
    "CancelToken",
    "CancelledError",
    "Error",
    "InputError",
    "InternalError",
    "IoError",
    "Mesh",
    "default_options",
    "evaluate",
    "label_accuracy",
    "load_preset",
    "match",
    "methods",
    "preset_names",
    "read_labels",
    "read_mesh",
    "resolve_options",
    "skeleton",
    "skeleton_correspondence",
    "transfer",
    "write_labels",
]

__version__ = "0.1.0"


def _merge(base: dict, overrides: dict) -> dict:
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def transfer(
    source: Mesh,
    source_labels: Any,
    targets: Sequence[Mesh],
    *,
    names: Sequence[str] | None = None,
    method: str | None = None,
    options: dict | None = None,
    preset: str | None = None,
    target_names: Sequence[str] | None = None,
    progress: Callable[[float, str], None] | None = None,
    cancel: CancelToken | None = None,
) -> tuple[list, dict]:
    """Transfers ``source_labels`` (one int per source polygon, -1 = none) onto every target.

    Options are the preset (a name from ``preset_names()`` or a JSON file), then ``options``
    (a dict with the preset's keys), then ``method``. Returns ``(labels, report)``: ``labels[i]``
    is an int32 array per polygon of ``targets[i]``, or ``None`` when that target failed (the
    report's ``targets[i]["error"]`` says why); ``report`` is a dict (the CLI's JSON report).
    ``progress(fraction, text)`` is called from worker threads; raising in it cancels.
    """
    merged: dict = {}
    if preset:
        merged = _merge(merged, load_preset(preset))
    if options:
        merged = _merge(merged, dict(options))
    if method:
        merged["method"] = method
    targets = list(targets)
    if target_names is None:
        target_names = [str(i) for i in range(len(targets))]
    return _native._transfer(
        source,
        source_labels,
        list(names or []),
        targets,
        list(target_names),
        merged,
        progress,
        cancel,
    )
