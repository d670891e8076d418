"""drina.compiled: every kernel gets the same numba options."""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.core.caching import FunctionCache

from drina.compiled import OPTIONS, kernel
from drina.search import fast_kernels, shortcut
from drina.world import fast_geometry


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
    for module in (fast_kernels, fast_geometry, shortcut):
        found = [v for v in vars(module).values() if isinstance(v, nb.core.registry.CPUDispatcher)
                 and v.py_func.__module__ == module.__name__]
        assert found
        for fn in found:
            assert fn.targetoptions.get("error_model") == OPTIONS["error_model"], fn.py_func.__name__
            assert isinstance(fn._cache, FunctionCache), fn.py_func.__name__
