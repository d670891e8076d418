import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Polygon

from drina.errors import InputError
from drina.kinematics import module_corners, occupied_cells
from drina.robot import DEFAULT_SHAPES, Robot, default_hinges

from .strategies import robots


def _canonical(cells):
    """A polyomino up to translation, rotation and reflection."""
    best = None
    for f in range(8):
        pts = []
        for x, y in cells:
            for _ in range(f % 4):
                x, y = -y, x
            if f >= 4:
                x = -x
            pts.append((x, y))
        mx, my = min(p[0] for p in pts), min(p[1] for p in pts)
        t = tuple(sorted((p[0] - mx, p[1] - my) for p in pts))
        best = t if best is None or t < best else best
    return best


TETROMINOES = {
    "O": {(0, 0), (0, 1), (1, 0), (1, 1)},
    "I": {(0, 0), (1, 0), (2, 0), (3, 0)},
    "L": {(0, 0), (1, 0), (2, 0), (2, 1)},
    "Z": {(0, 0), (1, 0), (1, 1), (2, 1)},
    "T": {(0, 0), (1, 0), (2, 0), (1, 1)},
}


@pytest.mark.parametrize("name", sorted(TETROMINOES))
def test_four_module_shapes_are_the_tetrominoes(name):
    robot = Robot(4, 10.0)
    cells = occupied_cells(robot, robot.shape(name))
    assert cells is not None and len(cells) == 4
    assert _canonical(cells) == _canonical(TETROMINOES[name])


def test_paper_vectors():
    robot = Robot(4, 10.0)
    assert robot.hinges == ("adjacent", "adjacent", "diagonal")
    # case 1 / Fig. 3 vectors, as printed in the paper
    assert _canonical(occupied_cells(robot, (90, 0, -135, -135))) == _canonical(TETROMINOES["O"])
    assert _canonical(occupied_cells(robot, (180, 0, 45, -135))) == _canonical(TETROMINOES["I"])
    assert _canonical(occupied_cells(robot, (180, 0, 45, 45))) == _canonical(TETROMINOES["L"])
    assert _canonical(occupied_cells(robot, (180, 180, 45, 45))) == _canonical(TETROMINOES["Z"])


@pytest.mark.parametrize("q", [(90, 0, 135, 135), (90, 0, 45, 135)])
def test_paper_invalid_vectors_are_rejected(q):
    with pytest.raises(InputError, match="joint range"):
        Robot(4, 10.0).check_angles(q)


def test_joint_ranges_of_the_paper_robot():
    assert Robot(4, 10.0).joint_limits == ((-180.0, 0.0), (-135.0, 45.0), (-135.0, 45.0))


@pytest.mark.parametrize("n", [2, 3, 5])
def test_default_layouts_form_a_line_and_a_compact_shape(n):
    robot = Robot(n, 10.0)
    assert robot.hinges == default_hinges(n)
    line = occupied_cells(robot, robot.shape("I"))
    xs = {c[0] for c in line}
    ys = {c[1] for c in line}
    assert len(line) == n and (len(xs) == 1 or len(ys) == 1)
    for name, q in DEFAULT_SHAPES[n].items():
        cells = occupied_cells(robot, q)
        assert cells is not None and len(cells) == n, name
        assert _connected(cells) or name == "V", name
    if n > 2:  # and a compact one: no longer than n - 1 cells either way
        assert min(_extent(occupied_cells(robot, q)) for q in DEFAULT_SHAPES[n].values()) < n


def _extent(cells):
    xs = [c[0] for c in cells]
    ys = [c[1] for c in cells]
    return max(max(xs) - min(xs) + 1, max(ys) - min(ys) + 1)


def _connected(cells):
    cells = set(cells)
    seen = {next(iter(cells))}
    todo = list(seen)
    while todo:
        x, y = todo.pop()
        for nb in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if nb in cells and nb not in seen:
                seen.add(nb)
                todo.append(nb)
    return seen == cells


@given(robots(), st.data())
def test_joint_range_is_where_neighbours_do_not_overlap(robot, data):
    """Inside the range the two squares at a hinge never overlap; just outside they do."""
    j = data.draw(st.integers(1, robot.modules - 1))
    lo, hi = robot.joint_limits[j - 1]
    q = np.zeros(robot.modules)
    q[1:] = [(a + b) / 2 for a, b in robot.joint_limits]
    for v, inside in ((data.draw(st.floats(lo, hi)), True), (lo - 3.0, False), (hi + 3.0, False)):
        q[j] = v
        c = module_corners(robot, 0.0, 0.0, q)
        area = Polygon(c[j - 1]).intersection(Polygon(c[j])).area
        if inside:
            assert area < 1e-9 * robot.side**2
        else:
            assert area > 1e-4 * robot.side**2


def test_angles_are_checked():
    robot = Robot(4, 10.0)
    with pytest.raises(InputError, match="needs 4 angles"):
        robot.check_angles([0, 0, 0])
    with pytest.raises(InputError, match="finite"):
        robot.check_angles([0, float("nan"), 0, 0])
    assert robot.check_angles([450, 180, 45, 45]) == (90.0, -180.0, 45.0, 45.0)


def test_given_joint_limits_must_lie_in_the_geometric_range():
    Robot(4, 10.0, joint_limits=((-90, 0), (-90, 45), (-135, 0)))
    with pytest.raises(InputError, match="joint_limits"):
        Robot(4, 10.0, joint_limits=((-190, 0), (-90, 45), (-135, 0)))


def test_unknown_shape():
    with pytest.raises(InputError, match="unknown shape 'Q'"):
        Robot(4, 10.0).shape("Q")


def test_shape_names_are_found_whatever_their_case():
    robot = Robot(4, 10.0)
    assert robot.shape("o") == robot.shape("O")
    assert robot.shape("i", heading=90.0)[0] == 90.0
    with pytest.raises(InputError):
        robot.shape("q")
