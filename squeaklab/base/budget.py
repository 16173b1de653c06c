"""Memory budget: estimate what a run, report or sound needs before allocating it.

The budget is ``resources.memory_budget_MiB`` of the config, or (0, the default) half of
this machine's physical memory. A request above it is refused with its estimate, so a
typo such as ``gait.cycles=2000`` ends in one line instead of a MemoryError minutes later.
"""
from __future__ import annotations

import os

from .errors import ResourceError

DEFAULT_FRACTION_OF_RAM = 0.5


def physical_memory_bytes() -> int:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 8 * 2**30


def budget_bytes(budget_MiB: float = 0.0) -> int:
    """The budget in bytes: ``budget_MiB``, or half of the machine's memory when 0."""
    if budget_MiB and budget_MiB > 0:
        return int(budget_MiB * 2**20)
    return int(DEFAULT_FRACTION_OF_RAM * physical_memory_bytes())


def human_bytes(n: float) -> str:
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} bytes"


def check_memory(needed_bytes: float, what: str, budget_MiB: float = 0.0,
                 remedy: str = "") -> None:
    """Refuse ``what`` if it needs more than the budget."""
    limit = budget_bytes(budget_MiB)
    if needed_bytes > limit:
        source = (f"resources.memory_budget_MiB = {budget_MiB:g}" if budget_MiB and budget_MiB > 0
                  else f"half of this machine's {human_bytes(physical_memory_bytes())}")
        raise ResourceError(f"{what} would need about {human_bytes(needed_bytes)} of memory, more "
                            f"than the budget of {human_bytes(limit)} ({source})"
                            + (f"; {remedy}" if remedy else ""))
