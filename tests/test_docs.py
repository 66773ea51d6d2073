"""Docs that state facts about the FMUs must state the current facts."""
from pathlib import Path

from orchestration.describe import markdown

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_interfaces_page_has_every_fmus_current_port_table(fmus):
    page = (DOCS / "interfaces.md").read_text()
    for name, path in fmus.items():
        assert markdown(path) in page, f"docs/interfaces.md: the table of {name} is stale; regenerate it"
