"""Regenerate the parameter table in README.md from the schema (`make readme`)."""

from __future__ import annotations

import sys
from pathlib import Path

from fourarc.emit.tables import params_markdown

BEGIN, END = "<!-- params:begin -->", "<!-- params:end -->"


def with_table(text: str) -> str:
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{BEGIN}\n{params_markdown()}{END}{tail}"


if __name__ == "__main__":
    path = Path(sys.argv[1] if len(sys.argv) > 1 else "README.md")
    path.write_text(with_table(path.read_text()))
