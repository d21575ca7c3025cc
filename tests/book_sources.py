"""Reading the book's sources (the TOC and the chapter notebooks) for the book's tests."""
from __future__ import annotations

import json
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def chapter_files() -> list[str]:
    """Every document of ``_toc.yml``, root first, as paths without suffix (``book/intro``)."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    docs = [toc["root"]]

    def walk(entries):
        for entry in entries or []:
            if "file" in entry:
                docs.append(entry["file"])
            walk(entry.get("sections"))

    for part in toc.get("parts", []):
        walk(part.get("chapters"))
    walk(toc.get("chapters"))
    return docs


def load_notebook(path: Path) -> dict:
    return json.loads(Path(path).read_text(encoding="utf-8"))


def cell_tags(cell: dict) -> set[str]:
    return set(cell.get("metadata", {}).get("tags", []))


def rendered_code_cells(nb: dict) -> list[dict]:
    """The code cells that appear on the page (``remove-cell`` ones do not)."""
    return [c for c in nb["cells"] if c["cell_type"] == "code" and "remove-cell" not in cell_tags(c)]


def is_figure_cell(cell: dict) -> bool:
    """A cell that draws a figure for the reader: it calls ``plt.show()`` or is captioned as one."""
    if cell["cell_type"] != "code" or {"remove-cell", "remove-output"} & cell_tags(cell):
        return False
    return "plt.show()" in "".join(cell["source"]) or "figure" in cell["metadata"].get("mystnb", {})


def figure_cells(nb: dict) -> list[tuple[int, dict]]:
    """(index, cell) of every figure cell of a notebook."""
    return [(k, c) for k, c in enumerate(nb["cells"]) if is_figure_cell(c)]
