"""The trajectory as a ROS 2 bag in MCAP storage (``RUN.mcap``), written with the ROS-free ``rosbags`` library.

Topics (frame ``map``; metres and radians per REP 103: map units are
centimetres, so a map point ``(x, y)`` is ``(x / 100, y / 100)`` with the
map's lower-left corner at the frame's origin):

- ``/map`` (nav_msgs/msg/OccupancyGrid), once at t = 0: the raw obstacles
  on the map's grid (100 occupied, 0 free; the inflation is not drawn);
- ``/drina/path`` (nav_msgs/msg/Path), once at t = 0: module 1's poses at
  every sample, each stamped with its time;
- ``/drina/modules`` (geometry_msgs/msg/PoseArray), at every sample: each
  module's centre and yaw;
- ``/joint_states`` (sensor_msgs/msg/JointState), at every sample: joints
  ``hinge_2 .. hinge_n`` (q2 .. qn) in radians and rad/s;
- ``/tf`` (tf2_msgs/msg/TFMessage), at every sample: ``map`` -> ``module_i``.

Stamps are the samples' times from 0.  The message types are those of
ROS 2 Humble (the same in later distributions).  The bag is written into a
temporary folder next to the target, and its one ``.mcap`` file is then
renamed to the target, so that a failed export leaves nothing behind.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from numpy.typing import NDArray

from drina.trajectory.model import Trajectory
from drina.world.map import Map

#: Centimetres (map units) to metres.
TO_METRES = 0.01
TOPICS = {
    "/map": "nav_msgs/msg/OccupancyGrid",
    "/drina/path": "nav_msgs/msg/Path",
    "/drina/modules": "geometry_msgs/msg/PoseArray",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/tf": "tf2_msgs/msg/TFMessage",
}


def occupancy(world: Map) -> tuple[NDArray[np.int8], int, int]:
    """The map's grid, row-major from the lower-left cell (ROS order): cells whose centre is in a raw obstacle are 100."""
    res = world.resolution
    width = int(np.ceil(world.width / res - 1e-9))
    height = int(np.ceil(world.height / res - 1e-9))
    cx, cy = np.meshgrid((np.arange(width) + 0.5) * res, (np.arange(height) + 0.5) * res)
    grid = np.zeros((height, width), dtype=np.int8)
    if world.obstacles:
        grid[shapely.contains_xy(shapely.union_all(list(world.obstacles)), cx, cy)] = 100
    return grid.reshape(-1), width, height


class _Messages:
    """Builds the messages from the typestore's classes."""

    def __init__(self, typestore: Any) -> None:
        self.ts = typestore
        self.t = typestore.types

    def stamp(self, t: float) -> Any:
        ns = int(round(t * 1e9))
        return self.t["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    def header(self, t: float) -> Any:
        return self.t["std_msgs/msg/Header"](stamp=self.stamp(t), frame_id="map")

    def pose(self, x: float, y: float, yaw_deg: float) -> Any:
        T = self.t
        half = np.radians(yaw_deg) / 2.0
        return T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=x * TO_METRES, y=y * TO_METRES, z=0.0),
            orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=float(np.sin(half)), w=float(np.cos(half))),
        )

    def grid(self, world: Map) -> Any:
        T = self.t
        data, width, height = occupancy(world)
        info = T["nav_msgs/msg/MapMetaData"](
            map_load_time=self.stamp(0.0), resolution=world.resolution * TO_METRES, width=width, height=height,
            origin=self.pose(0.0, 0.0, 0.0),
        )
        return T["nav_msgs/msg/OccupancyGrid"](header=self.header(0.0), info=info, data=data)

    def transform(self, t: float, child: str, x: float, y: float, yaw_deg: float) -> Any:
        T = self.t
        p = self.pose(x, y, yaw_deg)
        tr = T["geometry_msgs/msg/Transform"](
            translation=T["geometry_msgs/msg/Vector3"](x=p.position.x, y=p.position.y, z=0.0), rotation=p.orientation
        )
        return T["geometry_msgs/msg/TransformStamped"](header=self.header(t), child_frame_id=child, transform=tr)


def write_bag(traj: Trajectory, world: Map, path: str | Path) -> Path:
    """Write the trajectory and its map as a ROS 2 bag in one MCAP file at ``path``."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    path = Path(path)
    store = get_typestore(Stores.ROS2_HUMBLE)
    msg = _Messages(store)
    folder = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent or "."))
    bag = folder / "bag"
    try:
        with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
            conns = {topic: writer.add_connection(topic, kind, typestore=store) for topic, kind in TOPICS.items()}

            def put(topic: str, t: float, message: Any) -> None:
                writer.write(conns[topic], int(round(t * 1e9)), store.serialize_cdr(message, TOPICS[topic]))

            _write_messages(traj, world, msg, put)
        os.replace(bag / "bag.mcap", path)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return path


def _write_messages(traj: Trajectory, world: Map, msg: _Messages, put: Any) -> None:
    T = msg.t
    m = traj.modules
    n = m.centre.shape[1]
    put("/map", 0.0, msg.grid(world))
    poses = [T["geometry_msgs/msg/PoseStamped"](header=msg.header(t), pose=msg.pose(*m.centre[k, 0], m.yaw[k, 0]))
             for k, t in enumerate(traj.t)]
    put("/drina/path", 0.0, T["nav_msgs/msg/Path"](header=msg.header(0.0), poses=poses))
    names = [f"hinge_{j}" for j in range(2, n + 1)]
    for k, t in enumerate(traj.t):
        t = float(t)
        put("/drina/modules", t, T["geometry_msgs/msg/PoseArray"](
            header=msg.header(t), poses=[msg.pose(*m.centre[k, i], m.yaw[k, i]) for i in range(n)]))
        put("/joint_states", t, T["sensor_msgs/msg/JointState"](
            header=msg.header(t), name=names, position=np.radians(traj.configs[k, 3:]),
            velocity=np.radians(traj.rates[k, 3:]), effort=np.zeros(0)))
        put("/tf", t, T["tf2_msgs/msg/TFMessage"](transforms=[
            msg.transform(t, f"module_{i + 1}", *m.centre[k, i], m.yaw[k, i]) for i in range(n)]))
