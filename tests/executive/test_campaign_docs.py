"""The campaign numbers in docs/campaigns.md are the committed results' numbers."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from executive.campaign import docs_numbers
from executive.campaign.docs_numbers import DOCS, RESULTS, check, render


def _blocks(text: str) -> list[tuple[str, str]]:
    return re.findall(r"<!-- numbers: (\w+) ([^>]*?) -->", text)


def test_the_docs_carry_every_kind_of_block_on_committed_results() -> None:
    blocks = _blocks(DOCS.read_text(encoding="utf-8"))
    assert {kind for kind, _ in blocks} == {
        "table",
        "paired",
        "reasons",
        "planning",
        "recovery",
        "rooms",
    }
    for _kind, what in blocks:
        for name in re.split(r"[\s:]+", what.strip()):
            assert (RESULTS / name).is_dir(), f"docs/results/{name} is not committed"


def test_the_numbers_in_the_docs_match_the_results() -> None:
    assert check(DOCS), "run `python -m executive.campaign.docs_numbers`"


def test_a_number_edited_by_hand_is_caught(tmp_path: Path) -> None:
    text = DOCS.read_text(encoding="utf-8")
    start = text.index("<!-- numbers: table")
    # The first "N / M" count inside the table block, changed by one.
    found = re.compile(r"\*\*(\d+) / (\d+)\*\*").search(text, start)
    assert found is not None
    edited = text[: found.start(1)] + str(int(found[1]) + 1) + text[found.end(1) :]
    doc = tmp_path / "campaigns.md"
    doc.write_text(edited, encoding="utf-8")
    assert not check(doc)
    assert docs_numbers.main([str(doc), "--check"]) == 1
    assert docs_numbers.main([str(doc)]) == 0
    assert doc.read_text(encoding="utf-8") == text


def test_an_unknown_block_kind_names_the_valid_ones() -> None:
    with pytest.raises(
        ValueError, match="valid choices: table, paired, reasons, planning"
    ):
        render("<!-- numbers: tabel table1_lucy -->\n<!-- end numbers -->")
