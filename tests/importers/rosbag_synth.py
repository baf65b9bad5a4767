"""Small ROS bags written with rosbags' own writers: a camera that moves towards a red square.

The camera optical frame looks along map +x from height 1 m (quaternion ``LOOK_ALONG_X``) and
moves from x = 0 to x = 0.9 m over ten frames; the square is always centred on the optical axis
at x = 3 m, so the object's true position is (3, 0, 1) in every frame. Depth is 16UC1 (mm).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

WIDTH, HEIGHT, F = 64, 48, 50.0
CX, CY = (WIDTH - 1) / 2, (HEIGHT - 1) / 2
LOOK_ALONG_X = (-0.5, 0.5, -0.5, 0.5)
T0 = 1_767_261_600 * 1_000_000_000  # 2026-01-01 10:00 UTC
STEP = 100_000_000
FRAMES = 10
SQUARE = [[27, 19], [36, 19], [36, 28], [27, 28]]
OBJECT = (3.0, 0.0, 1.0)


def camera_x(k: int) -> float:
    return 0.1 * k


def images(k: int) -> tuple[np.ndarray, np.ndarray]:
    colour = np.full((HEIGHT, WIDTH, 3), 200, np.uint8)  # RGB grey wall
    depth = np.full((HEIGHT, WIDTH), int((5.0 - camera_x(k)) * 1000), np.uint16)
    colour[19:29, 27:37] = (200, 30, 30)  # RGB red
    depth[19:29, 27:37] = round((OBJECT[0] - camera_x(k)) * 1000)
    return colour, depth


def write_bag(path: Path, *, ros1: bool, use_tf: bool) -> Path:
    """Write the bag at ``path`` (a ``.bag`` file for ROS 1, a folder for ROS 2)."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    if ros1:  # the Noetic store lacks tf2_msgs; its one message is a list of transforms
        from rosbags.typesys import get_types_from_msg

        store.register(
            get_types_from_msg(
                "geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"
            )
        )
    types = store.types
    if ros1:
        from rosbags.rosbag1 import Writer as Writer1

        writer: Any = Writer1(path)
        serialize = store.serialize_ros1
    else:
        from rosbags.rosbag2 import Writer as Writer2

        writer = Writer2(path, version=8)
        serialize = store.serialize_cdr

    def header(t: int, frame: str) -> Any:
        stamp = types["builtin_interfaces/msg/Time"](sec=t // 10**9, nanosec=t % 10**9)
        if ros1:
            return types["std_msgs/msg/Header"](seq=0, stamp=stamp, frame_id=frame)
        return types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame)

    def vector(x: float, y: float, z: float) -> Any:
        return types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def quaternion(q: tuple[float, float, float, float]) -> Any:
        return types["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])

    def transform(
        t: int,
        parent: str,
        child: str,
        xyz: tuple[float, float, float],
        q: tuple[float, float, float, float],
    ) -> Any:
        return types["geometry_msgs/msg/TransformStamped"](
            header=header(t, parent),
            child_frame_id=child,
            transform=types["geometry_msgs/msg/Transform"](
                translation=vector(*xyz), rotation=quaternion(q)
            ),
        )

    with writer:

        def connect(topic: str, msgtype: str) -> Any:
            return writer.add_connection(topic, msgtype, typestore=store)

        colour_c = connect("/camera/color/image_raw", "sensor_msgs/msg/Image")
        depth_c = connect("/camera/depth/image_rect_raw", "sensor_msgs/msg/Image")
        info_c = connect("/camera/color/camera_info", "sensor_msgs/msg/CameraInfo")
        odom_c = connect("/odom", "nav_msgs/msg/Odometry")
        tf_c = connect("/tf", "tf2_msgs/msg/TFMessage")
        static_c = connect("/tf_static", "tf2_msgs/msg/TFMessage")

        def put(connection: Any, t: int, msg: Any) -> None:
            writer.write(connection, t, serialize(msg, msg.__msgtype__))

        k_matrix = np.array([F, 0, CX, 0, F, CY, 0, 0, 1], dtype=np.float64)
        info_fields = {"D": np.zeros(5), "K": k_matrix, "R": np.eye(3).ravel(), "P": np.zeros(12)}
        if not ros1:
            info_fields = {k.lower(): v for k, v in info_fields.items()}
        roi = types["sensor_msgs/msg/RegionOfInterest"](
            x_offset=0, y_offset=0, height=0, width=0, do_rectify=False
        )
        put(
            info_c,
            T0,
            types["sensor_msgs/msg/CameraInfo"](
                header=header(T0, "camera_color_optical_frame"),
                height=HEIGHT,
                width=WIDTH,
                distortion_model="plumb_bob",
                binning_x=0,
                binning_y=0,
                roi=roi,
                **info_fields,
            ),
        )
        if use_tf:
            static = [
                transform(T0, "map", "odom", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                transform(
                    T0, "base_link", "camera_color_optical_frame", (0.0, 0.0, 1.0), LOOK_ALONG_X
                ),
            ]
            put(static_c, T0, types["tf2_msgs/msg/TFMessage"](transforms=static))
        # Odometry (of the camera) at the first and last frame only: the frames between are
        # interpolated.
        for k in (0, FRAMES - 1):
            t = T0 + k * STEP
            pose = types["geometry_msgs/msg/Pose"](
                position=types["geometry_msgs/msg/Point"](x=camera_x(k), y=0.0, z=1.0),
                orientation=quaternion(LOOK_ALONG_X),
            )
            covariance = np.zeros(36)
            twist = types["geometry_msgs/msg/Twist"](
                linear=vector(0, 0, 0), angular=vector(0, 0, 0)
            )
            put(
                odom_c,
                t,
                types["nav_msgs/msg/Odometry"](
                    header=header(t, "map"),
                    child_frame_id="camera_color_optical_frame",
                    pose=types["geometry_msgs/msg/PoseWithCovariance"](
                        pose=pose, covariance=covariance
                    ),
                    twist=types["geometry_msgs/msg/TwistWithCovariance"](
                        twist=twist, covariance=covariance
                    ),
                ),
            )
        for k in range(FRAMES):
            t = T0 + k * STEP
            colour, depth = images(k)
            if use_tf:
                put(
                    tf_c,
                    t,
                    types["tf2_msgs/msg/TFMessage"](
                        transforms=[
                            transform(
                                t,
                                "odom",
                                "base_link",
                                (camera_x(k), 0.0, 0.0),
                                (0.0, 0.0, 0.0, 1.0),
                            )
                        ]
                    ),
                )
            put(
                colour_c,
                t,
                types["sensor_msgs/msg/Image"](
                    header=header(t, "camera_color_optical_frame"),
                    height=HEIGHT,
                    width=WIDTH,
                    encoding="rgb8",
                    is_bigendian=0,
                    step=WIDTH * 3,
                    data=colour.ravel(),
                ),
            )
            put(
                depth_c,
                t + 5_000_000,
                types["sensor_msgs/msg/Image"](
                    header=header(t + 5_000_000, "camera_depth_optical_frame"),
                    height=HEIGHT,
                    width=WIDTH,
                    encoding="16UC1",
                    is_bigendian=0,
                    step=WIDTH * 2,
                    data=depth.view(np.uint8).ravel(),
                ),
            )
    return path


def write_events(path: Path) -> Path:
    """One event over the whole recording: the red mug, masked at its first and last frame."""
    events = [
        {
            "start": T0,
            "end": T0 + (FRAMES - 1) * STEP + 10_000_000,
            "location": "kitchen",
            "event_description": "The person leaves a red mug on the shelf.",
            "objects_of_interest": {
                "red_mug": {
                    "object_class": "mug",
                    "first_mask": SQUARE,
                    "last_mask": SQUARE,
                    "description": "the mug left",
                }
            },
        }
    ]
    path.write_text(yaml.safe_dump(events))
    return path
