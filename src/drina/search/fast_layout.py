"""The fast engine's compiled data layout: node flags, counters, the search state and the spec, as numba tuples.

:class:`SearchState` holds everything the search loop reads and writes,
:class:`Spec` what it only reads; the constants name their slots.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

# node flags
CHECKED, VALID, CLOSED, INCONS, UNVERIFIED, HAVE, EAGER, EXPANDED = 1, 2, 4, 8, 16, 32, 64, 128
# (CLOSED: expanded in this ARA* iteration; EXPANDED: in any iteration, so its own path is checked)
# ctr slots
(C_NODES, C_HEAP, C_EXP, C_GEN, C_GOAL, C_NINC, C_STATUS, C_HEAP2, C_QUEUES, C_STATE_TESTS, C_STEP_TESTS, C_BLOCKED,
 C_SEEN) = range(13)
# (C_BLOCKED: hash entries of BLOCKED states; C_SEEN: children of expansions, and moves looked at by repairs, in all)
#: The hash table's node for a state its module centres alone show blocked: such a state gets no node, only its
#: entry (which the table's spare slots hold; a rehash forgets them, and a state forgotten is tested again).
BLOCKED = -2
# fv slots
V_WEIGHT, V_BEST_H, V_GOAL_G, V_PRUNE = range(4)
# return codes
RUNNING, SOLVED, EXHAUSTED, NEED_ROOM, CHUNK_DONE = range(5)
#: short_of_room's answers
ROOM_OK, ROOM_NODES, ROOM_HASH, ROOM_QUEUE = range(4)
# heuristic and cost kinds
H_PAPER, H_MODULES = 0, 1
COST_PAPER, COST_TRAVEL = 0, 1

#: Everything the loop reads and writes (grown by Python when the loop returns NEED_ROOM).
SearchState = namedtuple(
    "SearchState",
    ["nkey", "ng", "nh", "npar", "nflag", "htab", "heap_f", "heap_g", "heap_n", "incons", "ctr", "fv",
     "nh2", "heap2_f", "heap2_g", "heap2_n", "ncen", "nmove"],
)

#: The lattice's frame and the heuristics' coefficients (read-only scalars):
#: ``x0, y0`` the position of grid index ``lo``, ``res`` the grid step, ``angle_coef`` the angle term's factor per
#: angle step, ``shape_coef`` and ``align`` the second queue's terms, ``side`` the module side; ``reverse``: the
#: search runs from the goal to the start, so each step is tested from the child to the parent, the direction the
#: robot will drive it (the execution model is not symmetric in time); ``fx0, fy0, fres``: where the module
#: fields' point (0, 0) lies and their step (the lattice's ``x0, y0, res``, except on a big map, whose fields are
#: made on a coarser grid: see drina.search.window).
Frame = namedtuple("Frame", ["x0", "y0", "res", "angle_coef", "shape_coef", "align", "side", "reverse", "fx0", "fy0",
                             "fres"])

#: What the loop only reads: the moves, the lattice's bounds, the goal, the heuristic's fields, the frame.
Spec = namedtuple(
    "Spec",
    ["moves", "move_lin", "move_cost", "lo", "size", "stride", "goal", "goal_key", "hkind", "ckind",
     "field4", "mfields", "frame", "shape_k"],
)

#: The loop's scratch arrays, made once per search (Python holds them, so that the loop may borrow them):
#: the expanded state's components, angles, corners, hinges and centres (``comps``, ``ma``, ``corners_a``,
#: ``hinges``, ``cen_a``), a child's (``cc``, ``mb``, ``cen_b``, ``dk``, ``mvals``), the tests' own (``t_*``),
#: the children's moves, keys, hash slots and nodes (``c_*``) and the repair's candidates (``r_*``).
Scratch = namedtuple(
    "Scratch",
    ["comps", "cc", "ma", "mb", "dk", "corners_a", "hinges", "cen_a", "cen_b", "mvals",
     "t_comps", "t_cc", "t_m", "t_corners", "t_hinges", "t_cen", "t_dk",
     "c_mi", "c_key", "c_slot", "c_v", "r_g", "r_p", "r_m", "r_u"],
)


def new_scratch(modules: int, moves: int) -> Scratch:
    """Scratch arrays for a robot of ``modules`` modules and a successor set of ``moves`` moves."""
    n, dims = modules, modules + 2

    def ints(*shape: int) -> np.ndarray:
        return np.zeros(shape, dtype=np.int64)

    return Scratch(ints(dims), ints(dims), ints(n), ints(n), ints(n), np.zeros((n, 4, 2)), np.zeros((n, 2)),
                   np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n),
                   ints(dims), ints(dims), ints(n), np.zeros((n, 4, 2)), np.zeros((n, 2)), np.zeros((n, 2)), ints(n),
                   ints(moves), ints(moves), ints(moves), ints(moves), np.zeros(moves), ints(moves), ints(moves),
                   ints(dims))


def new_state(nodes: int, heap: int, hash_slots: int, weight: float, queues: int = 1, modules: int = 2) -> SearchState:
    heap2 = heap if queues > 1 else 1
    return SearchState(
        np.zeros(nodes, dtype=np.int64), np.full(nodes, np.inf), np.zeros(nodes), np.full(nodes, -1, dtype=np.int64),
        np.zeros(nodes, dtype=np.uint8), np.full((hash_slots, 2), -1, dtype=np.int64),
        np.zeros(heap), np.zeros(heap), np.zeros(heap, dtype=np.int64), np.zeros(nodes, dtype=np.int64),
        np.array([0, 0, 0, 0, -1, 0, RUNNING, 0, queues, 0, 0, 0, 0], dtype=np.int64),
        np.array([weight, np.inf, np.inf, np.inf]),
        np.zeros(nodes), np.zeros(heap2), np.zeros(heap2), np.zeros(heap2, dtype=np.int64),
        np.zeros((nodes, modules, 2)), np.full(nodes, -1, dtype=np.int64),
    )
