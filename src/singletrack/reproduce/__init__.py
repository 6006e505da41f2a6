"""What the papers print against what singletrack computes, for the report, the CLI and tests.

:func:`reproduction_table` recomputes every entry from the code on each call; only the
published values (with their location in the paper) are typed, once, in the modules that own
them (:mod:`singletrack.linear.published`, :mod:`singletrack.balance.quotes`,
:mod:`singletrack.balance.assumptions` and the per-paper modules here).

Examples
--------
>>> from singletrack.reproduce import reproduction_table
>>> table = reproduction_table("meijaard2007")
>>> entry = table[0]
>>> entry.quantity, entry.published, entry.verdict
('benchmark matrix M[1,1]', 80.81722, 'reproduced')
>>> [k for k in entry.to_dict() if k in ("paper", "published", "computed", "verdict")]
['paper', 'published', 'computed', 'verdict']
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from singletrack.errors import ParameterError
from singletrack.reproduce.entry import NOTES_PAGE, PAPERS, ReproductionEntry, ReproductionTable

__all__ = ["NOTES_PAGE", "PAPERS", "ReproductionEntry", "ReproductionTable", "paper_entries",
           "reproduction_table"]  # fmt: skip


def paper_entries(paper: str) -> list[ReproductionEntry]:
    """The entries of one paper (reference key), computed now."""
    if paper not in PAPERS:
        raise ParameterError(f"paper {paper!r}: expected one of {', '.join(PAPERS)}")
    module = importlib.import_module(f"singletrack.reproduce.{paper}")
    build: Callable[[], list[ReproductionEntry]] = module.entries
    return build()


def reproduction_table(paper: str | None = None) -> ReproductionTable:
    """Every published number singletrack computes, with ours and a verdict.

    Parameters
    ----------
    paper : str, optional
        One reference key (``meijaard2007``, ``coller2025``, ``cain2012``, ``cossalter2010``,
        ``karanam2011``); all papers if omitted.

    Returns
    -------
    ReproductionTable
        A sequence of :class:`ReproductionEntry`; ``to_dict()`` gives the list of entries with
        the keys ``paper``, ``quantity``, ``location``, ``published``, ``computed``, ``unit``,
        ``verdict`` and ``note`` (and ``difference``, ``comparison``, ``tolerance``).
    """
    keys = list(PAPERS) if paper is None else [paper]
    entries: list[ReproductionEntry] = []
    for key in keys:
        entries += paper_entries(key)
    return ReproductionTable(tuple(entries))
