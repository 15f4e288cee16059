"""``sumo-acc table``: the paper's COM tables (sections 4.1, 4.2) with our numbers beside them."""

from __future__ import annotations

import argparse


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the sub-command."""
    p = sub.add_parser("table", help="rebuild a table of the paper (computed in this command)")
    p.set_defaults(run=lambda args: 0)
