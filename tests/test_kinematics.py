"""Forward kinematics against an independent construction with shapely rotations."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import Point, box

from drina.kinematics import hinge_points, module_centres, module_corners

from .strategies import angles, robots


def shapely_chain(robot, x, y, q):
    """Build the robot by rotating squares about their hinges with shapely.affinity.

    Start from the robot straightened along +x with module 1's reference
    corner at the origin (each square on the counter-clockwise side of its
    link); then turn the tail from module i about hinge i by q_i, from the
    last hinge to the first, and finally the whole robot by q1 about module
    1's centre, and move that centre to (x, y).
    """
    side = robot.side
    squares, hinge, pts = [], 0.0, []
    for kind in robot.module_kinds():
        if kind == "diagonal":
            sq = affinity.rotate(box(hinge, 0, hinge + side, side), -45, origin=(hinge, 0))
            length = side * np.sqrt(2)
        else:
            sq = box(hinge, 0, hinge + side, side)
            length = side
        squares.append(sq)
        pts.append(Point(hinge, 0))
        hinge += length
    for i in range(robot.modules - 1, 0, -1):
        origin = pts[i]
        for k in range(i, robot.modules):
            squares[k] = affinity.rotate(squares[k], q[i], origin=origin)
        for k in range(i + 1, robot.modules):
            pts[k] = affinity.rotate(pts[k], q[i], origin=origin)
    c = squares[0].centroid
    out = []
    for sq in squares:
        sq = affinity.rotate(sq, q[0], origin=c)
        out.append(affinity.translate(sq, x - c.x, y - c.y))
    return out


@given(robots(), st.data(), st.floats(-100, 100), st.floats(-100, 100))
def test_corners_match_shapely_construction(robot, data, x, y):
    q = data.draw(angles(robot))
    corners = module_corners(robot, x, y, q)
    for mine, ref in zip(corners, shapely_chain(robot, x, y, q), strict=True):
        ref_pts = np.asarray(ref.exterior.coords)[:-1]
        # same vertex set (order may start elsewhere)
        d = np.linalg.norm(mine[:, None, :] - ref_pts[None, :, :], axis=-1)
        assert d.min(axis=1).max() < 1e-6
        assert abs(ref.area - robot.side**2) < 1e-6


@given(robots(), st.data())
def test_reference_and_rotation_centre(robot, data):
    q = np.array(data.draw(angles(robot)))
    c = module_centres(robot, 3.0, -2.0, q)
    assert np.allclose(c[0], (3.0, -2.0))
    q2 = q.copy()
    q2[0] += 37.0
    assert np.allclose(module_centres(robot, 3.0, -2.0, q2)[0], (3.0, -2.0))
    if robot.modules > 2:  # turning hinge 3 leaves modules 1 and 2 where they are
        q3 = q.copy()
        q3[2] = np.clip(q3[2] + 5.0, *robot.joint_limits[1])
        a = module_corners(robot, 3.0, -2.0, q)
        b = module_corners(robot, 3.0, -2.0, q3)
        assert np.allclose(a[:2], b[:2])


@given(robots(), st.data())
def test_consecutive_modules_share_their_hinge(robot, data):
    q = data.draw(angles(robot))
    corners = module_corners(robot, 1.0, 2.0, q)
    p = hinge_points(robot, 1.0, 2.0, q)
    for i in range(robot.modules - 1):
        assert np.linalg.norm(corners[i] - p[i + 1], axis=1).min() < 1e-9
        assert np.linalg.norm(corners[i + 1] - p[i + 1], axis=1).min() < 1e-9


def test_vectorised_shapes():
    from drina.robot import Robot

    robot = Robot(4, 10.0)
    x = np.zeros((3, 5))
    q = np.zeros((3, 5, 4))
    q[..., 1:] = -90
    assert module_corners(robot, x, x, q).shape == (3, 5, 4, 4, 2)
    single = module_corners(robot, 0.0, 0.0, [0, -90, -90, -90])
    assert np.allclose(module_corners(robot, x, x, q)[2, 4], single)
