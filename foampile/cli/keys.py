"""``foampile keys``: every scene key with its default, unit, allowed values and meaning.

A table for people (one header line, long cells wrapped to the terminal's width) or JSON for
scripts; either for the whole format, one table (``grains``) or one key.
"""

from __future__ import annotations

import difflib
import json
import shutil
import textwrap
from typing import Any, Sequence

from ..errors import ConfigError
from ..scene.loading import toml_string
from ..scene.validation import KeyInfo, key_infos

HEADERS = ("KEY", "DEFAULT", "UNIT", "ALLOWED", "MEANING")
# The widest a wrapped column may be; the key is never wrapped (it is what the user copies) and the
# meaning takes what is left of the line, or the lines below the key's when too little is left.
CAPS = (None, 14, 8, 16)
MIN_MEANING = 30
INDENT = "    "
GAP = "  "


def select(section: str | None) -> list[KeyInfo]:
    """The keys of one table (``grains``) or one key (``grains.friction_angle``); all if None."""
    infos = key_infos()
    if section is None:
        return infos
    chosen = [i for i in infos if i.key == section or i.key.startswith(section + ".")]
    if not chosen:
        sections = sorted({i.key.split(".")[0] for i in infos if "." in i.key})
        close = difflib.get_close_matches(section, sections + [i.key for i in infos], n=1)
        hint = f" (did you mean {close[0]}?)" if close else ""
        shown = section if section.isprintable() else repr(section)
        raise ConfigError(f"foampile keys {shown}: no such table or key{hint}; the tables are {', '.join(sections)}")
    return chosen


def toml_value(value: Any) -> str:
    """A default as it is written in a scene file."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return toml_string(value)
    return repr(value)


def as_json(infos: Sequence[KeyInfo]) -> str:
    return json.dumps(
        [{"key": i.key, "default": i.default, "unit": i.unit, "allowed": i.allowed, "doc": i.doc} for i in infos],
        indent=2,
    )


def _wrap(text: str, width: int) -> list[str]:
    return textwrap.wrap(text, width, break_long_words=True, break_on_hyphens=False) or [""]


def as_table(infos: Sequence[KeyInfo], width: int | None = None) -> str:
    """The keys as a table no wider than ``width`` (default: the terminal's, within 80-140)."""
    if width is None:
        width = min(max(shutil.get_terminal_size((120, 24)).columns, 80), 140)
    rows = [(i.key, toml_value(i.default), i.unit, i.allowed) for i in infos]
    widths = []
    for column, cap in enumerate(CAPS):
        natural = max(len(HEADERS[column]), *(len(r[column]) for r in rows))
        widths.append(natural if cap is None else min(natural, cap))
    meaning = width - sum(widths) - len(GAP) * len(widths)
    beside = meaning >= MIN_MEANING  # else the meaning goes below the key, indented
    headers = HEADERS if beside else HEADERS[:-1]
    lines = [GAP.join(h.ljust(w) for h, w in zip(headers, widths + [meaning])).rstrip()]
    if not beside:
        lines.append(INDENT + HEADERS[-1])
    section = None
    for info, row in zip(infos, rows):
        if section is not None and info.section != section:
            lines.append("")  # a blank line between tables, as in a scene file
        section = info.section
        cells = [_wrap(text, w) for text, w in zip(row, widths)]
        if beside:
            cells.append(_wrap(info.doc, meaning))
        for k in range(max(len(c) for c in cells)):
            parts = [(c[k] if k < len(c) else "").ljust(w) for c, w in zip(cells, widths + [meaning])]
            lines.append(GAP.join(parts).rstrip())
        if not beside:
            lines += [INDENT + line for line in _wrap(info.doc, width - len(INDENT))]
    return "\n".join(lines)
