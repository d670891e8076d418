"""drina.compiled: every kernel gets the same numba options."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.core.caching import FunctionCache

from drina.compiled import OPTIONS, kernel
from drina.search import fast_kernels, shortcut
from drina.world import fast_geometry, fast_primitives, fast_validity


def test_kernel_uses_numpy_error_model_and_cache() -> None:
    @kernel
    def ratio(a, b):  # noqa: ANN001, ANN202
        return a / b

    assert ratio.targetoptions["error_model"] == "numpy"
    assert isinstance(ratio._cache, FunctionCache)  # on-disk cache
    # numpy's error model: no ZeroDivisionError (the raise path is what kept reference counts from being pruned)
    assert math.isinf(ratio(1.0, 0.0))


def test_inline_kernel_is_inlined_at_numba_level() -> None:
    @kernel(inline=True)
    def twice(x):  # noqa: ANN001, ANN202
        return 2 * x

    @kernel
    def use(a):  # noqa: ANN001, ANN202
        return twice(a[0])

    assert twice.targetoptions["inline"] == "always"
    assert use(np.array([3.0])) == 6.0


def test_every_engine_kernel_has_the_options() -> None:
    for module in (fast_kernels, fast_geometry, fast_primitives, fast_validity, shortcut):
        found = [v for v in vars(module).values() if isinstance(v, nb.core.registry.CPUDispatcher)
                 and v.py_func.__module__ == module.__name__]
        assert found
        for fn in found:
            assert fn.targetoptions.get("error_model") == OPTIONS["error_model"], fn.py_func.__name__
            assert isinstance(fn._cache, FunctionCache), fn.py_func.__name__


def test_borrowed_views_share_data_and_leave_the_owner_alone() -> None:
    import sys

    from drina.compiled import borrowed

    @kernel
    def bump(a, pair):  # noqa: ANN001, ANN202
        v = borrowed(a)
        p = borrowed(pair)
        v[0] += 1.0
        p[1][2] = 7
        return v.sum() + p[0].sum() + p[2]

    a = np.array([1.0, 2.0])
    b = np.zeros(3, dtype=np.int64)
    before = sys.getrefcount(a), sys.getrefcount(b)
    # the views write through to the caller's arrays; scalars in a tuple pass through unchanged
    assert bump(a, (a, b, 5)) == 4.0 + 4.0 + 5  # a is [2, 2] after the write, seen through both views
    assert a[0] == 2.0 and b[2] == 7
    assert (sys.getrefcount(a), sys.getrefcount(b)) == before


def test_the_kernels_cache_follows_every_kernel_source(tmp_path, monkeypatch) -> None:
    """numba keys a cached function on its own file only; drina's cache directory changes with any kernel source."""
    import drina.compiled as compiled

    tree = tmp_path / "drina"
    for name in ("search/fast_pose.py", "world/fast_validity.py", "compiled.py"):
        (tree / name).parent.mkdir(parents=True, exist_ok=True)
        (tree / name).write_text(f"# {name}\n")
    monkeypatch.setenv("DRINA_CACHE_DIR", str(tmp_path / "cache"))
    first = compiled.cache_dir(tree)
    assert first is not None and first.startswith(str(tmp_path / "cache")) and first == compiled.cache_dir(tree)
    (tree / "world" / "fast_validity.py").write_text("# an edit\n")
    assert compiled.cache_dir(tree) != first
    monkeypatch.setenv("DRINA_CACHE_DIR", "/proc/no-such-place")  # cannot be made: numba's own place
    assert compiled.cache_dir(tree) is None
    monkeypatch.setenv("DRINA_CACHE_DIR", str(tmp_path / "cache"))
    assert compiled.cache_dir() is not None  # the installed package's own sources
