"""The fast engine's warm-up compiles every kernel specialisation a plan uses, so none compiles inside a plan's clock."""

import json
import subprocess
import sys
import textwrap

# Run in a fresh process: in the test process, earlier tests may have compiled what the warm-up misses.
SCRIPT = textwrap.dedent("""
    import importlib, json, pkgutil, sys
    from numba.core.registry import CPUDispatcher
    import drina
    from drina.problem import Limits
    from drina.search.fast import warm_up

    modules = [importlib.import_module(m.name) for m in pkgutil.walk_packages(drina.__path__, "drina.")
               if m.name.startswith(("drina.search", "drina.world"))]

    def signatures():
        return {f"{m.__name__}.{k}": {str(s) for s in v.signatures}
                for m in modules for k, v in vars(m).items() if isinstance(v, CPUDispatcher)}

    warm_up()
    before = signatures()
    cases = json.loads(sys.argv[1])
    report = {}
    for name, options in cases:
        problem = drina.load_scenario(name)
        problem = problem.with_settings(limits=Limits(5.0, problem.limits.max_expansions))
        result = drina.plan(problem, **options)
        after = signatures()
        report[f"{name} {options}"] = {"status": result.status,
                                        "new": sorted(k for k in after if after[k] - before.get(k, set()))}
        before = after
    print(json.dumps(report))
""")

#: plans that use the growth of the hash table (paper-fig5c), the shortcut, the bound of an optimal search
#: (paper-case5 with the paper's heuristic and cost at weight 1), the anytime mode (on the diagonal set too), and
#: the other successor sets
CASES = [
    ("paper-fig5c", {}),
    ("paper-case5", {"heuristic": "paper", "cost": "paper", "weight": 1}),
    ("narrow-gap", {"anytime": True}),
    ("paper-fig6-n2", {"anytime": True, "successors": "diagonal"}),
    ("paper-case1", {"successors": "diagonal"}),
    ("paper-case1", {"successors": "local"}),
    ("paper-case1", {"successors": "single"}),
    ("no-path", {}),
]


def test_plans_after_the_warm_up_compile_nothing_new():
    r = subprocess.run([sys.executable, "-c", SCRIPT, json.dumps(CASES)], capture_output=True, text=True, timeout=1200)
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert len(report) == len(CASES)
    for case, seen in report.items():
        assert seen["status"] in ("solved", "no_path"), case
        assert seen["new"] == [], f"{case}: compiled inside the plan's clock: {seen['new']}"
