"""``reproduce``'s sections: a section that reads others' results runs them with it."""

from __future__ import annotations

import pytest

from sumo_acc.commands.reproduce import EXPERIMENTS, _chosen
from sumo_acc.report.results import AGENT_BATCHES, AGENTS_KEY


def test_the_agents_key_runs_the_paper_sections_it_reads() -> None:
    sections = [e.section for e in _chosen([AGENTS_KEY])]
    assert sections == [*AGENT_BATCHES, AGENTS_KEY]  # in EXPERIMENTS' order, nothing twice


@pytest.mark.parametrize("only", [None, ["4.1"], ["4.2", "safety"]])
def test_sections_without_needs_run_as_chosen(only) -> None:
    expected = [e.section for e in EXPERIMENTS if only is None or e.section in only]
    assert [e.section for e in _chosen(only)] == expected


def test_every_needed_section_is_a_section() -> None:
    known = {e.section for e in EXPERIMENTS}
    assert all(set(e.needs) <= known - {e.section} for e in EXPERIMENTS)
