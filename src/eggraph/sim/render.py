"""RGB-D frames by ray casting boxes and vertical cylinders, vectorised over pixels with numpy.

One ray per pixel through the pinhole camera (see ``eggraph.sim.camera`` for the conventions);
rays are kept as three float32 planes (x, y, z components), so every test is a few elementwise
operations on 2-D arrays. The room's walls, floor and ceiling are the inside of one box, so a
single exit-distance test paints them all; every other primitive is tested only on the pixel
rectangle its bounding box projects to, so a mug costs a few hundred rays, not the whole image.
Each pixel keeps the nearest hit's z-depth, normal, colour and instance id (0 = room and door,
1 = person, 2… = objects). A ray's parameter is its z-depth, since the optical z of every
unnormalised ray is 1.

Depth is what an RGB-D sensor returns, not the exact geometry: returns outside the camera's range
are dropped, noise grows with the square of the distance, a small fraction of pixels drops at
random (more on glass and shiny metal), and pixels on depth edges drop often (flying pixels).
The exact hit points stay available so the writer can record each mask's true visible surface.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eggraph.sim.camera import CameraSpec, RobotPose, matrix_from_quaternion
from eggraph.sim.world import MATERIAL_DROPOUT, Box, Cylinder, Part, Room

F32 = npt.NDArray[np.float32]
F64 = npt.NDArray[np.float64]
I32 = npt.NDArray[np.int32]
U8 = npt.NDArray[np.uint8]
BoolArray = npt.NDArray[np.bool_]
Planes = tuple[F32, F32, F32]
Block = tuple[slice, slice]
#: From (the pixels a primitive wins, their depth) to the normal planes at those pixels.
_Normals = Callable[[BoolArray, F32], Planes]

ROOM_INSTANCE = 0
PERSON_INSTANCE = 1
_EPS = np.float32(1e-3)
_INF = np.float32(np.inf)
_LIGHT = np.array([0.35, 0.25, 0.9]) / np.linalg.norm([0.35, 0.25, 0.9])
_EDGE_JUMP_M = 0.06


@dataclass
class Frame:
    """One rendered frame: the sensor's images and the exact geometry behind them."""

    colour_bgr: U8
    depth: F32
    instance: I32
    exact_depth: F32
    in_range: BoolArray
    rays: Planes
    origin: F64

    def surface_centroid(self, mask: BoolArray) -> tuple[float, float, float] | None:
        """Return the mean exact map-frame hit point over ``mask`` within sensor range."""
        select = mask & self.in_range
        if not select.any():
            return None
        t = self.exact_depth[select].astype(np.float64)
        centre = [
            float(self.origin[axis] + (t * self.rays[axis][select].astype(np.float64)).mean())
            for axis in range(3)
        ]
        return (centre[0], centre[1], centre[2])


def written_camera(pose: RobotPose, camera: CameraSpec) -> tuple[F64, F64]:
    """Return (origin, rotation) exactly as a reader gets them from the written ``camera_odom``."""
    position, quaternion = pose.camera_odom(camera)
    q = (quaternion[0], quaternion[1], quaternion[2], quaternion[3])
    return np.array(position, dtype=np.float64), matrix_from_quaternion(q)


@dataclass
class _Buffers:
    depth: F32
    normal: Planes
    base: F32
    instance: I32
    dropout: F32


class Renderer:
    """Renders frames for one camera; the per-pixel optical ray directions are computed once."""

    def __init__(self, camera: CameraSpec) -> None:
        self.camera = camera
        u, v = np.meshgrid(
            np.arange(camera.width, dtype=np.float32), np.arange(camera.height, dtype=np.float32)
        )
        self._u = (u - np.float32(camera.cx)) / np.float32(camera.fx)
        self._v = (v - np.float32(camera.cy)) / np.float32(camera.fy)
        # A rotation keeps lengths, so each pixel's ray length is fixed by the intrinsics.
        self._inverse_length = (1.0 / np.sqrt(self._u**2 + self._v**2 + 1.0)).astype(np.float32)

    def render(
        self, room: Room, parts: Sequence[tuple[Part, int]], pose: RobotPose, noise_seed: int
    ) -> Frame:
        """Render ``parts`` (each with its instance id) inside ``room`` from ``pose``."""
        origin, rotation = written_camera(pose, self.camera)
        r = rotation.astype(np.float32)
        rx, ry, rz = (r[i, 0] * self._u + r[i, 1] * self._v + r[i, 2] for i in range(3))
        with np.errstate(divide="ignore"):
            inverse = (np.float32(1.0) / rx, np.float32(1.0) / ry, np.float32(1.0) / rz)
        scene = _Scene(origin, (rx, ry, rz), inverse)
        shape = self._u.shape
        state = _Buffers(
            depth=np.full(shape, _INF, dtype=np.float32),
            normal=(
                np.zeros(shape, np.float32),
                np.zeros(shape, np.float32),
                np.zeros(shape, np.float32),
            ),
            base=np.zeros((*shape, 3), dtype=np.float32),
            instance=np.zeros(shape, dtype=np.int32),
            dropout=np.zeros(shape, dtype=np.float32),
        )
        scene.draw_room(state, room)
        for part, instance in [(p, ROOM_INSTANCE) for p in room.parts] + list(parts):
            block = _screen_block(part, origin, rotation, self.camera)
            if block is not None:
                scene.draw(state, part, instance, block)
        colour = _shade(state, scene.rays, self._inverse_length)
        depth, in_range = self._sensor_depth(state, noise_seed)
        return Frame(colour, depth, state.instance, state.depth, in_range, scene.rays, origin)

    def _sensor_depth(self, state: _Buffers, noise_seed: int) -> tuple[F32, BoolArray]:
        cam = self.camera
        t = state.depth
        in_range = (t >= cam.min_range_m) & (t <= cam.max_range_m)
        rng = np.random.default_rng(noise_seed)
        noise = rng.standard_normal(t.shape, dtype=np.float32)
        noisy = t + noise * np.float32(cam.noise_per_m2) * t * t
        chance = rng.random(t.shape, dtype=np.float32)
        drop = chance < (np.float32(cam.dropout) + state.dropout)
        jump = np.zeros(t.shape, dtype=bool)
        finite = np.where(np.isfinite(t), t, np.float32(1e3))
        jump[:, 1:] |= np.abs(finite[:, 1:] - finite[:, :-1]) > _EDGE_JUMP_M
        jump[1:, :] |= np.abs(finite[1:, :] - finite[:-1, :]) > _EDGE_JUMP_M
        drop |= jump & (chance > np.float32(1.0 - cam.edge_dropout))
        depth = (noisy * (in_range & ~drop)).astype(np.float32)
        return depth, in_range


def _screen_block(part: Part, origin: F64, rotation: F64, camera: CameraSpec) -> Block | None:
    """Return the pixel rectangle covering the projection of the part's bounding box, or None.

    A box whose corners all lie beyond one side plane of the view frustum is not drawn at all; one
    that straddles the camera plane is tested on the whole image.
    """
    shape = part.shape
    if isinstance(shape, Box):
        lo, hi = shape.lo, shape.hi
    else:
        r = shape.radius
        lo, hi = (shape.cx - r, shape.cy - r, shape.z0), (shape.cx + r, shape.cy + r, shape.z1)
    corners = np.array(
        [[a, b, c] for a in (lo[0], hi[0]) for b in (lo[1], hi[1]) for c in (lo[2], hi[2])]
    )
    optical = (corners - origin) @ rotation
    x, y, z = optical[:, 0], optical[:, 1], optical[:, 2]
    outside = (
        (z <= 0.01).all()
        or (camera.fx * x + camera.cx * z < 0).all()
        or ((camera.width - camera.cx) * z - camera.fx * x < 0).all()
        or (camera.fy * y + camera.cy * z < 0).all()
        or ((camera.height - camera.cy) * z - camera.fy * y < 0).all()
    )
    if outside:
        return None
    if (z <= 0.01).any():
        return (slice(None), slice(None))
    u = camera.fx * optical[:, 0] / z + camera.cx
    v = camera.fy * optical[:, 1] / z + camera.cy
    u0, u1 = max(0, int(np.floor(u.min())) - 1), min(camera.width, int(np.ceil(u.max())) + 2)
    v0, v1 = max(0, int(np.floor(v.min())) - 1), min(camera.height, int(np.ceil(v.max())) + 2)
    if u0 >= u1 or v0 >= v1:
        return None
    return (slice(v0, v1), slice(u0, u1))


class _Scene:
    """The rays of one frame and the intersection tests against them."""

    def __init__(self, origin: F64, rays: Planes, inverse: Planes) -> None:
        self.origin = origin
        self.rays = rays
        self.inverse = inverse

    def draw_room(self, state: _Buffers, room: Room) -> None:
        """Paint walls, floor and ceiling: the exit distance of each ray from the room's box.

        The camera is inside, so per axis one of the two slab distances is negative and the exit
        is the larger one (a ray parallel to an axis exits at infinity along it).
        """
        x0, y0, x1, y1 = room.rect
        lo = np.array([x0, y0, 0.0]) - self.origin
        hi = np.array([x1, y1, room.height]) - self.origin
        with np.errstate(invalid="ignore"):
            exits = [
                np.maximum(np.float32(hi[a]) * self.inverse[a], np.float32(lo[a]) * self.inverse[a])
                for a in range(3)
            ]
        t = np.minimum(np.minimum(exits[0], exits[1]), exits[2])
        state.depth[...] = t
        on_x = exits[0] == t
        on_y = (exits[1] == t) & ~on_x
        on_z = ~(on_x | on_y)
        rx, ry, rz = self.rays
        np.multiply(-np.sign(rx), on_x, out=state.normal[0])
        np.multiply(-np.sign(ry), on_y, out=state.normal[1])
        np.multiply(-np.sign(rz), on_z, out=state.normal[2])
        floor = on_z & (rz < 0)
        hx = np.float32(self.origin[0]) + t * rx
        hy = np.float32(self.origin[1]) + t * ry
        tiles = (
            np.floor(hx * np.float32(2.0)).astype(np.int32)
            + np.floor(hy * np.float32(2.0)).astype(np.int32)
        ) & 1
        # Surface codes: 0 wall facing y, 1 wall facing x, 2/3 floor tiles, 4 ceiling.
        code = on_x.astype(np.int32) + floor * (2 + tiles) + (on_z & ~floor) * 4
        wall, ground = _bgr(room.wall_rgb), _bgr(room.floor_rgb)
        palette = np.stack([wall, wall * 0.94, ground * 0.92, ground, _bgr(room.ceiling_rgb)])
        np.take(palette.astype(np.float32), code, axis=0, out=state.base)

    def draw(self, state: _Buffers, part: Part, instance: int, block: Block) -> None:
        """Draw ``part`` on the pixels of ``block`` where it is the nearest surface so far."""
        if isinstance(part.shape, Box):
            t, normals = self._box(part.shape, block)
        else:
            t, normals = self._cylinder(part.shape, block)
        depth = state.depth[block]
        nearer = t < depth
        if not nearer.any():
            return
        hit_t = t[nearer]
        depth[nearer] = hit_t
        for plane, values in zip(state.normal, normals(nearer, hit_t), strict=True):
            plane[block][nearer] = values
        state.instance[block][nearer] = instance
        extra = MATERIAL_DROPOUT.get(part.material, 0.0) + (0.03 if sum(part.rgb) < 150 else 0.0)
        state.dropout[block][nearer] = extra
        colour = _bgr(part.rgb)
        base = state.base[block]
        if part.pattern == "plain":
            base[nearer] = colour
            return
        hit = np.stack(
            [np.float32(self.origin[a]) + hit_t * self.rays[a][block][nearer] for a in range(3)], 1
        )
        accent = _pattern_mask(part, hit)
        base[nearer] = np.where(accent[:, None], _bgr(part.accent), colour)

    def _box(self, box: Box, block: Block) -> tuple[F32, _Normals]:
        near_axes, far = [], None
        for axis in range(3):
            inv = self.inverse[axis][block]
            with np.errstate(invalid="ignore"):
                a = np.float32(box.lo[axis] - self.origin[axis]) * inv
                b = np.float32(box.hi[axis] - self.origin[axis]) * inv
            near_axes.append(np.minimum(a, b))
            far_axis = np.maximum(a, b)
            far = far_axis if far is None else np.minimum(far, far_axis)
        near = np.maximum(np.maximum(near_axes[0], near_axes[1]), near_axes[2])
        assert far is not None
        t = np.where((near <= far) & (near > _EPS), near, _INF)
        rays = [self.rays[axis][block] for axis in range(3)]

        def normals(mask: BoolArray, hit_t: F32) -> Planes:
            on_x = near_axes[0][mask] == hit_t
            on_y = ~on_x & (near_axes[1][mask] == hit_t)
            on_z = ~on_x & ~on_y
            return (
                np.where(on_x, -np.sign(rays[0][mask]), 0).astype(np.float32),
                np.where(on_y, -np.sign(rays[1][mask]), 0).astype(np.float32),
                np.where(on_z, -np.sign(rays[2][mask]), 0).astype(np.float32),
            )

        return t, normals

    def _cylinder(self, cyl: Cylinder, block: Block) -> tuple[F32, _Normals]:
        ex = np.float32(self.origin[0] - cyl.cx)
        ey = np.float32(self.origin[1] - cyl.cy)
        oz = np.float32(self.origin[2])
        r2 = np.float32(cyl.radius * cyl.radius)
        dx, dy, dz = (self.rays[axis][block] for axis in range(3))
        a = dx * dx + dy * dy
        b = 2 * (ex * dx + ey * dy)
        c = ex * ex + ey * ey - r2
        disc = b * b - 4 * a * c
        with np.errstate(invalid="ignore", divide="ignore"):
            side = (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a)
            z_side = oz + side * dz
            side_ok = (disc >= 0) & (side > _EPS) & (z_side >= cyl.z0) & (z_side <= cyl.z1)
            cap_z = np.float32(cyl.z1) if oz > cyl.z1 else np.float32(cyl.z0)
            cap = (cap_z - oz) / dz
            cap_ok = (cap > _EPS) & ((ex + cap * dx) ** 2 + (ey + cap * dy) ** 2 <= r2)
        t_side = np.where(side_ok, side, _INF)
        t = np.minimum(t_side, np.where(cap_ok, cap, _INF))
        up = np.float32(1.0 if oz > cyl.z1 else -1.0)
        radius = np.float32(cyl.radius)

        def normals(mask: BoolArray, hit_t: F32) -> Planes:
            on_side = t_side[mask] == hit_t
            return (
                np.where(on_side, (ex + hit_t * dx[mask]) / radius, 0).astype(np.float32),
                np.where(on_side, (ey + hit_t * dy[mask]) / radius, 0).astype(np.float32),
                np.where(on_side, 0, up).astype(np.float32),
            )

        return t, normals


def _pattern_mask(part: Part, hit: F32) -> BoolArray:
    """Return which hit points show the accent colour of the part's pattern."""
    shape = part.shape
    z_low = shape.lo[2] if isinstance(shape, Box) else shape.z0
    height = hit[:, 2] - np.float32(z_low)
    if part.pattern == "striped":
        return (np.floor(height / 0.018).astype(np.int64) % 2) == 1
    if part.pattern == "dotted":
        along = np.mod((hit[:, 0] + hit[:, 1]) / 0.02, 1.0)
        up = np.mod(height / 0.02, 1.0)
        return (np.abs(along - 0.5) < 0.22) & (np.abs(up - 0.5) < 0.22)
    cells = np.floor(hit / 0.025).astype(np.int64).sum(axis=1)
    return (cells % 2) == 1


def _bgr(rgb: tuple[int, int, int]) -> F32:
    """Return an sRGB triple in the BGR channel order the buffers and OpenCV use."""
    return np.array(rgb[::-1], dtype=np.float32)


def _shade(state: _Buffers, rays: Planes, inverse_length: F32) -> U8:
    """Return the BGR image: ambient + diffuse sun + a little light from the camera."""
    nx, ny, nz = state.normal
    rx, ry, rz = rays
    diffuse = np.clip(
        nx * np.float32(_LIGHT[0]) + ny * np.float32(_LIGHT[1]) + nz * np.float32(_LIGHT[2]),
        0,
        None,
    )
    head = np.clip(-(nx * rx + ny * ry + nz * rz) * inverse_length, 0, None)
    intensity = np.float32(0.42) + np.float32(0.38) * diffuse + np.float32(0.25) * head
    return np.clip(state.base * intensity[..., None], 0, 255).astype(np.uint8)
