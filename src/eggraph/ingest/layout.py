"""The EGG dataset layout on disk: what each file holds, validated at the edge (§V-A).

A dataset folder holds ``scene.yaml`` (the scene's IANA ``timezone``), a camera YAML
(``camera.yaml``: fx, fy, cx, cy, width, height), optionally ``object_captions.json``
(``{object name: caption}``), and batch folders ``batch_1/``, ``batch_2/``, … Each batch holds one
YAML per event and an image-odometry JSON ``{frame_id: {"timestamp": ns, "base_odom": [[x, y, z],
[qx, qy, qz, qw]], "camera_odom": [...]}}`` in the map frame (``camera_odom`` is the camera's
optical frame). An event YAML names its frames and objects::

    clip_path, image_path, image_odometry_file, from_frame, to_frame, location,
    event_description, first_person_mask,
    objects_of_interest: {name: {object_class, first_frame, last_frame,
                                 first_mask, last_mask, description}}

Colour frames are ``<image_path>/color/color_frame_NNNN.png`` and depth frames
``<image_path>/depth/depth_frame_NNNN.npy`` (float32 metres, 0 = no return). Relative paths in an
event YAML are looked up beside the YAML (the reference's convention), then in its batch's parent
(the dataset root: older simulator output), so a dataset can be moved as a whole.

``truth.json`` is never read here: it is the simulator's answer key, for measuring only.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from eggraph.clock import MAX_NS, MIN_NS
from eggraph.errors import DatasetError
from eggraph.graph import ObservationPose, Pose

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader when PyYAML has it (the pure-Python one is ~10× slower)."""

_FLOW_NUMBERS = re.compile(r"\[[\[\]\d\s,.-]*\]")
"""A flow sequence of plain decimal numbers and nested sequences: a mask polygon as YAML
writes it (no exponents, signs or underscores, which YAML 1.1 and JSON read differently)."""

_PLACEHOLDER = "__egg_flow_"

Ns = Annotated[int, Field(ge=MIN_NS, le=MAX_NS)]
"""A time in ns that fits 64 bits: a larger one loads but fails when printed."""

Coord = Annotated[float, Field(allow_inf_nan=False, ge=-1e7, le=1e7)]
"""A pose coordinate: finite and within 10,000 km (metres), so means and medians stay finite."""

Odom = tuple[tuple[Coord, Coord, Coord], tuple[Coord, Coord, Coord, Coord]]
"""An odometry pose ``[[x, y, z], [qx, qy, qz, qw]]``."""

CAMERA_FILE = "camera.yaml"
SCENE_FILE = "scene.yaml"
CAPTIONS_FILE = "object_captions.json"
_BATCH = re.compile(r"^batch_(\d+)$")


class ObjectOfInterest(BaseModel):
    """One involved object of an event: its class, first/last masked frames and role text."""

    model_config = ConfigDict(extra="ignore")

    object_class: str
    first_frame: int
    last_frame: int
    first_mask: list[Any]
    last_mask: list[Any]
    description: str = ""


class EventFile(BaseModel):
    """An event YAML of the EGG layout (one per event)."""

    model_config = ConfigDict(extra="ignore")

    clip_path: str | None = None
    image_path: str
    image_odometry_file: str
    from_frame: int
    to_frame: int
    location: str = Field(min_length=1)
    event_description: str | None = None
    first_person_mask: Any = None
    objects_of_interest: dict[str, ObjectOfInterest]

    @field_validator("objects_of_interest", mode="before")
    @classmethod
    def _none_is_empty(cls, value: Any) -> Any:
        return {} if value is None else value


class _Odom(BaseModel):
    model_config = ConfigDict(extra="ignore")

    timestamp: Ns
    base_odom: Odom | None = None
    camera_odom: Odom


@dataclass(frozen=True, slots=True)
class FrameOdometry:
    """A frame's timestamp (ns) and the robot's base and camera-optical poses in the map."""

    frame: int
    timestamp: int
    camera: Pose
    base: Pose | None

    def observation(self) -> ObservationPose:
        """Return the graph's ``ObservationPose`` for this frame."""
        return ObservationPose(self.timestamp, self.camera, self.base)


def first_problem(error: ValidationError) -> tuple[str, str]:
    """Return (dotted key path, message) of a pydantic error's first problem."""
    first = error.errors()[0]
    key = ".".join(str(part) for part in first["loc"]) or "(top level)"
    if first["type"] == "missing":
        return key, "missing key"
    return key, f"{first['msg']} (got {first.get('input')!r})"


def read_yaml(path: Path) -> Any:
    """Return the parsed YAML at ``path``; unreadable or malformed → ``DatasetError``."""
    try:
        return yaml.load(path.read_text(encoding="utf-8"), Loader=_Loader)
    except FileNotFoundError:
        raise DatasetError("no such file", file=path) from None
    except (OSError, UnicodeDecodeError) as err:
        raise DatasetError(f"cannot read: {err}", file=path) from err
    except yaml.YAMLError as err:
        raise DatasetError(f"not valid YAML: {err}".replace("\n", " "), file=path) from err


def read_json_file(path: Path) -> Any:
    """Return the parsed JSON at ``path``; unreadable or malformed → ``DatasetError``."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DatasetError("no such file", file=path) from None
    except (OSError, UnicodeDecodeError) as err:
        raise DatasetError(f"cannot read: {err}", file=path) from err
    except json.JSONDecodeError as err:
        raise DatasetError(f"malformed JSON at line {err.lineno}: {err.msg}", file=path) from err


def load_event_yaml(text: str) -> Any:
    """Return the parsed event YAML ``text``, with mask polygons parsed as JSON.

    An event YAML is mostly polygons (``[[97, 52], [97, 80], ...]``), and building Python
    objects for them node by node is most of PyYAML's time even with libyaml (~50 ms for an
    800×600 event). Number-only flow sequences are also valid JSON, so each is cut out, parsed by
    ``json.loads``, and put back after the small remainder is parsed as YAML. Whenever a piece is
    not valid JSON, the remainder does not parse, or a placeholder is not found exactly once as a
    whole value, the whole text goes to PyYAML as it is: the result is what PyYAML returns.
    """
    pieces: list[Any] = []

    def cut(match: re.Match[str]) -> str:
        try:
            pieces.append(json.loads(match.group(0)))
        except ValueError:
            raise _FastPathError from None
        return f" {_PLACEHOLDER}{len(pieces) - 1}__ "

    if _PLACEHOLDER in text:
        return yaml.load(text, Loader=_Loader)
    try:
        data = yaml.load(_FLOW_NUMBERS.sub(cut, text), Loader=_Loader)
        if not pieces:
            return data
        used: list[int] = []
        result = _put_back(data, pieces, used)
        if sorted(used) != list(range(len(pieces))):
            raise _FastPathError
        return result
    except (_FastPathError, yaml.YAMLError):
        return yaml.load(text, Loader=_Loader)


class _FastPathError(Exception):
    """The cut-out pieces cannot stand for what YAML would read: parse the text as a whole."""


def _put_back(node: Any, pieces: list[Any], used: list[int]) -> Any:
    """Return ``node`` with each placeholder replaced by its piece; a placeholder anywhere else
    (inside a longer string, as a key: the sequence was in quotes or a block scalar) → fall back."""
    if isinstance(node, dict):
        if any(_PLACEHOLDER in str(key) for key in node):
            raise _FastPathError
        return {key: _put_back(value, pieces, used) for key, value in node.items()}
    if isinstance(node, list):
        return [_put_back(value, pieces, used) for value in node]
    if isinstance(node, str) and _PLACEHOLDER in node:
        match = re.fullmatch(rf"{_PLACEHOLDER}(\d+)__", node)
        if match is None or int(match.group(1)) >= len(pieces):
            raise _FastPathError
        used.append(int(match.group(1)))
        return pieces[used[-1]]
    return node


def parse_event_file(path: Path) -> tuple[EventFile, str]:
    """Return the validated event YAML at ``path`` and a digest of its bytes.

    The digest (SHA-256, 16 hex digits) identifies the event for ``--append``: the same file
    ingested twice, under any path, is recognised. A missing key or a value of the wrong type
    → ``DatasetError`` naming the file and the dotted key (``objects_of_interest.mug.first_mask``).
    """
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise DatasetError(f"cannot read: {err.strerror or err}", file=path) from err
    try:
        data = load_event_yaml(raw.decode("utf-8"))
    except UnicodeDecodeError as err:
        raise DatasetError(f"not UTF-8 text: {err}", file=path) from err
    except yaml.YAMLError as err:
        raise DatasetError(f"not valid YAML: {err}".replace("\n", " "), file=path) from err
    if not isinstance(data, dict):
        raise DatasetError("an event YAML must hold a mapping", file=path)
    try:
        event = EventFile.model_validate(data)
    except ValidationError as err:
        key, message = first_problem(err)
        raise DatasetError(message, file=path, field=key) from None
    if event.to_frame < event.from_frame:
        raise DatasetError(
            f"to_frame {event.to_frame} is before from_frame {event.from_frame}",
            file=path,
            field="to_frame",
        )
    return event, hashlib.sha256(raw).hexdigest()[:16]


def parse_odometry(path: Path) -> dict[int, FrameOdometry]:
    """Return the image odometry at ``path`` by frame id.

    Each entry needs ``timestamp`` (ns) and ``camera_odom`` (``[[x, y, z], [qx, qy, qz, qw]]``);
    ``base_odom`` is optional. A bad entry → ``DatasetError`` naming the frame and key.
    """
    data = read_json_file(path)
    if not isinstance(data, dict):
        raise DatasetError("image odometry must map frame ids to poses", file=path)
    frames: dict[int, FrameOdometry] = {}
    for key, value in data.items():
        try:
            frame = int(key)
        except ValueError:
            raise DatasetError(f"frame id {key!r} is not an integer", file=path) from None
        try:
            odom = _Odom.model_validate(value)
        except ValidationError as err:
            where, message = first_problem(err)
            raise DatasetError(message, file=path, field=f"{key}.{where}") from None
        (cx, cy, cz), cq = odom.camera_odom
        base = None
        if odom.base_odom is not None:
            (bx, by, bz), bq = odom.base_odom
            base = Pose((bx, by, bz), bq)
        frames[frame] = FrameOdometry(frame, odom.timestamp, Pose((cx, cy, cz), cq), base)
    return frames


def color_frame(image_dir: Path, frame: int) -> Path:
    """Return the path of colour frame ``frame`` under an event's ``image_path``."""
    return image_dir / "color" / f"color_frame_{frame:04d}.png"


def depth_frame(image_dir: Path, frame: int) -> Path:
    """Return the path of depth frame ``frame`` under an event's ``image_path``."""
    return image_dir / "depth" / f"depth_frame_{frame:04d}.npy"


def resolve(reference: str, event_path: Path) -> Path:
    """Return the file ``reference`` names, seen from the event YAML at ``event_path``.

    Absolute paths are taken as they are; relative ones are tried beside the YAML first (the
    reference implementation joins them to the YAML's folder, and so does ``egg sim``), then in
    the dataset root (the batch folder's parent: datasets the simulator wrote before it followed
    the reference); the first that exists wins. When neither does, the error names the one the
    path's own convention points to: root-relative when it starts with the batch folder's name.
    """
    path = Path(reference)
    if path.is_absolute():
        return path
    beside, in_root = event_path.parent / path, event_path.parent.parent / path
    for candidate in (beside, in_root):
        if candidate.exists():
            return candidate
    return in_root if path.parts[:1] == (event_path.parent.name,) else beside


@dataclass(frozen=True)
class Layout:
    """A discovered EGG-layout dataset: its root, batches and event files in name order."""

    root: Path
    batches: tuple[tuple[str, tuple[Path, ...]], ...]

    @property
    def event_count(self) -> int:
        """Return how many event YAMLs the batches hold."""
        return sum(len(files) for _, files in self.batches)

    def timezone(self) -> str | None:
        """Return ``scene.yaml``'s ``timezone``, or None without the file."""
        path = self.root / SCENE_FILE
        if not path.exists():
            return None
        data = read_yaml(path)
        if not isinstance(data, dict) or not isinstance(data.get("timezone"), str):
            raise DatasetError("expected a timezone name", file=path, field="timezone")
        return str(data["timezone"])

    def captions(self) -> dict[str, str]:
        """Return ``object_captions.json`` (object name → caption), or {} without the file."""
        path = self.root / CAPTIONS_FILE
        if not path.exists():
            return {}
        data = read_json_file(path)
        if not isinstance(data, dict) or not all(isinstance(v, str) for v in data.values()):
            raise DatasetError("expected a mapping of object name to caption", file=path)
        return {str(k): v for k, v in data.items()}


def discover(root: Path) -> Layout:
    """Return the batches (``batch_<n>/``, in numeric order) and their event YAMLs under ``root``."""
    if not root.is_dir():
        raise DatasetError("dataset folder does not exist", file=root)
    batches = []
    for folder in root.iterdir():
        match = _BATCH.match(folder.name)
        if match and folder.is_dir():
            events = tuple(sorted(p for p in folder.iterdir() if p.suffix in {".yaml", ".yml"}))
            batches.append((int(match.group(1)), folder.name, events))
    batches.sort()
    return Layout(root, tuple((name, events) for _, name, events in batches))
