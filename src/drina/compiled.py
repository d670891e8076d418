"""How drina compiles its kernels: one numba configuration for every compiled function.

``@kernel`` is ``numba.njit`` with the on-disk cache (a second process loads
the compiled code instead of compiling again) and numpy's error model.  The
error model matters for speed, not results: under numba's default (Python's)
a division can raise ``ZeroDivisionError``, and that raise path keeps numba's
pruning pass from removing the atomic reference count updates of a
function's array arguments, which then run on every call (docs/engines.md,
"What changed the cost per expansion").  No kernel divides by zero.
``@kernel(inline=True)`` also inlines the function at numba's level.
``borrowed(x)`` gives a compiled function views of its argument arrays (or
of a tuple of them) whose reference count updates do nothing.

numba's disk cache keys a function on its own file only, so a compiled loop
that inlines or calls a kernel of another file would keep the old code of
that kernel after an edit.  drina's kernels are therefore cached in a
directory of their own per version of their sources (:func:`cache_dir`, a
hash of every file of ``drina/search`` and ``drina/world`` and this one):
any edit to them compiles everything once, into a fresh directory.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba as nb
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


def cache_dir(root: Path | None = None) -> str | None:
    """Where this version of drina's kernels is cached: ``$DRINA_CACHE_DIR`` (default ``~/.cache/drina``) and a
    hash of the kernels' sources (under ``root``, drina's package folder); None (numba's own place) when it
    cannot be made or written."""
    root = Path(__file__).resolve().parent if root is None else root
    digest = hashlib.sha256()
    for path in sorted([*root.glob("search/*.py"), *root.glob("world/*.py"), *root.glob("compiled.py")]):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    base = os.environ.get("DRINA_CACHE_DIR") or os.path.join(os.environ.get("XDG_CACHE_HOME") or "~/.cache", "drina")
    where = Path(base).expanduser() / f"numba-{digest.hexdigest()[:16]}"
    try:
        where.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return str(where) if os.access(where, os.W_OK) else None


if not os.environ.get("NUMBA_CACHE_DIR"):  # (a cache directory the user chose stays theirs)
    _dir = cache_dir()
    if _dir is not None:
        nb.config.CACHE_DIR = _dir

#: The options of every compiled function.
OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy"}


def kernel(fn: Callable | None = None, *, inline: bool = False) -> Any:
    """Compile ``fn`` with :data:`OPTIONS` (``@kernel`` or ``@kernel(inline=True)``)."""
    options = dict(OPTIONS, inline="always") if inline else OPTIONS
    if fn is None:
        return nb.njit(**options)
    return nb.njit(**options)(fn)


def _borrow(context: Any, builder: Any, ty: Any, value: Any) -> Any:
    """The LLVM value of ``value`` (of numba type ``ty``) with every array's meminfo and parent set to null."""
    if isinstance(ty, types.Array):
        view = cgutils.create_struct_proxy(ty)(context, builder, value=value)
        view.meminfo = cgutils.get_null_value(view.meminfo.type)
        view.parent = cgutils.get_null_value(view.parent.type)
        return view._getvalue()
    if isinstance(ty, types.BaseTuple):
        out = value
        for i, member in enumerate(ty):
            out = builder.insert_value(out, _borrow(context, builder, member, builder.extract_value(value, i)), i)
        return out
    return value


@intrinsic
def borrowed(typingctx: Any, x: Any) -> Any:  # pragma: no cover - compiled
    """``x`` (an array, or a tuple of arrays and scalars) as views without an owner.

    numba updates an array's reference count, atomically, wherever it cannot
    prove the update redundant, and its pruning pass gives up on functions
    with long paths: the collision tests updated every array of the ``Geo``
    and ``Work`` tuples on every call (docs/engines.md).  A view whose owner
    (meminfo) is null makes those updates no-ops.  Use it only on arrays
    that outlive the call that borrows them: the search loop's arguments,
    which Python holds while the loop runs.
    """
    if not isinstance(x, (types.Array, types.BaseTuple)):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return _borrow(context, builder, x, args[0])

    return x(x), codegen
