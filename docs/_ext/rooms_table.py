"""The table of rooms in docs/architecture.md, read as data: each room's modules and the
rooms it may import. The docs build draws it (drake_vs_docs) and tests/test_layers.py
checks the package's imports against it, so the page and the code cannot disagree."""

import dataclasses as dc
import re
from pathlib import Path

ARCHITECTURE = Path(__file__).resolve().parents[1] / "architecture.md"


@dc.dataclass(frozen=True)
class Room:
    name: str
    # Module paths below drake_vs/: "config/" (a folder) or "errors" (a module at the root).
    modules: tuple[str, ...]
    holds: str
    may_import: tuple[str, ...]  # room names; ("*",) for every room


def read_rooms(text: str | None = None) -> list[Room]:
    """The rows of the table after the ``<!-- rooms:`` comment, bottom room first."""
    text = ARCHITECTURE.read_text(encoding="utf-8") if text is None else text
    lines = text[text.index("<!-- rooms:"):].splitlines()
    rows = [line for line in lines[lines.index(next(ln for ln in lines if ln.startswith("|"))):]]
    rooms = []
    for line in rows[2:]:
        if not line.startswith("|"):
            break
        name, modules, holds, allowed = (cell.strip() for cell in line.strip("|").split("|"))
        may = ("*",) if allowed == "every room" else () if allowed == "nothing" else tuple(
            part.strip() for part in allowed.split(","))
        rooms.append(Room(name, tuple(re.findall(r"`([^`]+)`", modules)), holds, may))
    return rooms


def rooms_dot(rooms: list[Room]) -> str:
    """The rooms as a Graphviz graph: an arrow from each room to each it may import, drawn
    bottom-up, the transitive ones left out so that the picture stays readable."""
    allowed = {room.name: set(room.may_import) for room in rooms}
    names = [room.name for room in rooms]
    for name in names:
        if "*" in allowed[name]:
            allowed[name] = set(names) - {name}

    def below(name: str) -> set[str]:
        found: set[str] = set()
        for target in allowed[name]:
            found |= {target} | below(target)
        return found

    lines = ["digraph rooms {", "  rankdir=BT;", '  node [shape=box, fontname="Helvetica"];']
    for room in rooms:
        folder_only = room.modules == (f"{room.name}/",)
        label = room.modules[0] if folder_only else room.name + "\\n" + " ".join(room.modules)
        lines.append(f'  "{room.name}" [label="{label}"];')
    for name in names:
        implied = set().union(*(below(t) for t in allowed[name])) if allowed[name] else set()
        for target in sorted(allowed[name] - implied):
            lines.append(f'  "{target}" -> "{name}" [dir=back];')
    lines.append("}")
    return "\n".join(lines) + "\n"
