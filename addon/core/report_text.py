"""Report text: the native report dict (plus the add-on's own problems) as short messages.

The operator turns each :class:`Message` into ``self.report({level}, text)``; the full
detail goes to the console (:func:`detail_lines`).
"""

from __future__ import annotations

from dataclasses import dataclass

INFO, WARNING, ERROR = "INFO", "WARNING", "ERROR"


@dataclass(frozen=True)
class Message:
    level: str  # INFO, WARNING or ERROR (Blender's report types)
    text: str


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def summarise(report: dict, *, source: str, unassigned_source_faces: int = 0,
              skipped: list[tuple[str, str]] | None = None, cancelled: bool = False,
              notes: list[str] | None = None) -> list[Message]:
    """Messages for one run: an INFO summary, a WARNING per part with no counterpart on a
    target (and per note), an ERROR per failed target. ``skipped`` are targets that never
    reached the native code (``(object name, why)``, e.g. an empty mesh)."""
    out: list[Message] = []
    targets = report.get("targets", []) if report else []
    skipped = list(skipped or [])
    done = [t for t in targets if t.get("ok")]
    total = len(targets) + len(skipped)
    parts = report.get("source_parts", []) if report else []
    for note in notes or []:
        out.append(Message(WARNING, f"'{source}': {note}"))
    for t in targets:
        name = t.get("name", "?")
        if t.get("ok"):
            for part in t.get("parts_missing", []):
                out.append(Message(WARNING, f"'{name}': part '{part}' has no counterpart "
                                            f"(no face got it)"))
            for w in t.get("warnings", []):
                where = f" ({w['where']})" if w.get("where") else ""
                out.append(Message(WARNING, f"'{name}': {w.get('message', '')}{where}"))
        elif t.get("error_kind") == "cancelled":
            out.append(Message(WARNING, f"'{name}': cancelled, left unchanged"))
        else:
            out.append(Message(ERROR, f"'{name}': {t.get('error', 'failed')}; left unchanged"))
    for name, why in skipped:
        out.append(Message(ERROR, f"'{name}': {why}; left unchanged"))
    seconds = sum(float(t.get("seconds_total", 0.0)) for t in targets)
    text = (f"{'Cancelled: ' if cancelled else ''}transferred {_plural(len(parts), 'part')} "
            f"from '{source}' onto {len(done)} of {_plural(total, 'target')} ({seconds:.1f} s)")
    if unassigned_source_faces:
        text += f"; {_plural(unassigned_source_faces, 'source face')} in no part"
    mapped = [t.get("part_count", 0) for t in done]
    if mapped:
        text += f"; parts mapped per target: {', '.join(str(m) for m in mapped)}"
    out.insert(0, Message(INFO, text[0].upper() + text[1:]))
    return out


def error(problem: str, obj: str | None = None) -> Message:
    """An ERROR naming the object and the problem."""
    return Message(ERROR, f"'{obj}': {problem}" if obj else problem)


def worst(messages: list[Message]) -> str:
    levels = {m.level for m in messages}
    return ERROR if ERROR in levels else WARNING if WARNING in levels else INFO


def detail_lines(report: dict) -> list[str]:
    """Everything in the report, one line per item, for the console."""
    lines = []
    for t in report.get("targets", []):
        state = "ok" if t.get("ok") else f"FAILED ({t.get('error_kind', '')}: {t.get('error', '')})"
        lines.append(f"target '{t.get('name')}': {state}, {t.get('seconds_total', 0.0):.2f} s")
        for part, count in (t.get("parts") or {}).items():
            lines.append(f"  part '{part}': {count} faces")
        if t.get("unassigned_faces"):
            lines.append(f"  no part: {t['unassigned_faces']} faces")
        for w in t.get("warnings", []):
            lines.append(f"  warning {w.get('code')}: {w.get('message')} {w.get('where', '')}".rstrip())
        for stage, s in (t.get("seconds") or {}).items():
            lines.append(f"  {stage}: {s:.3f} s")
    return lines
