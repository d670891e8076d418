"""How drina compiles its kernels: one numba configuration for every compiled function.

``@kernel`` is ``numba.njit`` with the on-disk cache (a second process loads
the compiled code instead of compiling again) and numpy's error model.  The
error model matters for speed, not results: under numba's default (Python's)
a division can raise ``ZeroDivisionError``, and that raise path keeps numba's
pruning pass from removing the atomic reference count updates of a
function's array arguments, which then run on every call (docs/engines.md,
"What changed the cost per expansion").  No kernel divides by zero.
``@kernel(inline=True)`` also inlines the function at numba's level.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba as nb

#: The options of every compiled function.
OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy"}


def kernel(fn: Callable | None = None, *, inline: bool = False) -> Any:
    """Compile ``fn`` with :data:`OPTIONS` (``@kernel`` or ``@kernel(inline=True)``)."""
    options = dict(OPTIONS, inline="always") if inline else OPTIONS
    if fn is None:
        return nb.njit(**options)
    return nb.njit(**options)(fn)
