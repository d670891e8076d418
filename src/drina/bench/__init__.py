"""``drina bench``: benchmark drina's engines (and OMPL's planners, when installed) on scenarios.

* :mod:`drina.bench.specs` -- planner specs such as ``fast:w=2`` or ``ompl:RRTConnect``;
* :mod:`drina.bench.runner` -- one fresh process per run, peak memory, hard time limit;
* :mod:`drina.bench.ompl_peer` -- OMPL's planners with drina's collision checker;
* :mod:`drina.bench.report` -- CSV, Markdown table, OMPL benchmark log format;
* :mod:`drina.bench.commands` -- the ``drina bench`` sub-command.
"""

from drina.bench.specs import PlannerSpec, parse_spec, parse_specs

__all__ = ["PlannerSpec", "parse_spec", "parse_specs"]
