"""``simulate``: a seeded world, the person's days, the robot's observations, written to disk.

The dataset folder (paths in an event YAML are relative to the YAML's own folder, its batch, as
the reference implementation's loader joins them; every other path in a file is relative to this
DATASET ROOT)::

    DIR/README.txt                 what is where, and the conventions below
    DIR/camera.yaml                fx, fy, cx, cy, width, height
    DIR/scene.yaml                 timezone, start date, rooms (kind, centre, bounds)
    DIR/batch_<d>/                 one batch per simulated day d = 1, 2, ...
        event_0001.yaml            one YAML per observed event (keys below)
        event_0001/color/color_frame_0000.png
        event_0001/depth/depth_frame_0000.npy   float32 metres, 0 = no return
        image_odometry.json        {"<frame_id>": {"timestamp": ns, "base_odom": [[x, y, z],
                                    [qx, qy, qz, qw]], "camera_odom": [[x, y, z], [qx, qy, qz, qw]]}}
    DIR/object_captions.json       {object name: appearance caption}
    DIR/truth.json                 the truth log (see ``eggraph.sim.truth``)
    DIR/questions.csv              query|modality|answer (the reference's reader format)
    DIR/questions.jsonl            richer records (see ``eggraph.sim.questions``)
    DIR/observations.jsonl         only with ``render=False``: one record per observed event

An event YAML holds ``clip_path`` (the event's colour-frame folder ``event_<n>/color``: no video
is encoded), ``image_path`` (the event's frame folder ``event_<n>``), ``image_odometry_file``
(``image_odometry.json``, the batch's), ``from_frame``/``to_frame`` (int frame ids), ``location``
(room name), ``event_description`` (the event caption), ``first_person_mask`` (polygon of the
person at ``from_frame``) and ``objects_of_interest`` ``{name: {object_class, first_frame,
last_frame, first_mask, last_mask, description}}``, where ``description`` is the object's role in
the event and a mask is a polygon ``[[x, y], ...]`` of pixel vertices (``cv2.fillPoly`` input).

Frame ids run through a batch (0, 1, 2, ... over its events in time order), so a frame id names
one file pair in its event folder (``color_frame_%04d.png``, ``depth_frame_%04d.npy``) and one key
of the batch's odometry JSON. Poses are in the map frame (REP-103); ``camera_odom`` is the pose of
the camera *optical* frame (x right, y down, z forward), so a pixel (u, v) with depth d maps to
``R(q) @ ((u - cx) d / fx, (v - cy) d / fy, d) + t``. Depth is z-depth along the optical axis.

A record of ``observations.jsonl`` (``render=False``)::

    {"activity": id, "batch": "batch_1", "event": "event_0001", "start": ns, "end": ns,
     "location": room, "event_description": str,
     "poses": [{"timestamp": ns, "base_odom": [[x, y, z], [qx, qy, qz, qw]],
                "camera_odom": [[x, y, z], [qx, qy, qz, qw]]}, ...],
     "objects": {name: {"object_class": str, "description": str, "first_position": [x, y, z],
                        "last_position": [x, y, z], "first_timestamp": ns, "last_timestamp": ns}},
     "person": {"first_position": [x, y, z], "last_position": [x, y, z]}}

Positions there are the true ones (the centre of each object's main body; the person's torso).
"""

from __future__ import annotations

import multiprocessing
import shutil
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from rich.progress import Progress

from eggraph.errors import EggError
from eggraph.sim import questions as question_maker
from eggraph.sim.body import held_position, person_parts
from eggraph.sim.camera import CameraSpec, RobotPose
from eggraph.sim.dice import Dice, derive_seed
from eggraph.sim.files import (
    json_text,
    write_json,
    write_npy,
    write_png,
    write_text,
    write_yaml,
)
from eggraph.sim.masks import mask_to_polygon, polygon_to_mask
from eggraph.sim.questions import QuestionSet
from eggraph.sim.render import PERSON_INSTANCE, Frame, Renderer
from eggraph.sim.robot import RobotPlanner, focus_of, frame_poses
from eggraph.sim.script import ScriptOptions, run_script
from eggraph.sim.truth import Activity, TruthLog
from eggraph.sim.world import Part, World, build_world

T = TypeVar("T")
Vec3 = tuple[float, float, float]
Pose2 = tuple[float, float, float]

DATASET_MARKER = "eggraph simulated dataset"
DEFAULT_ROOMS = 5
DEFAULT_OBJECTS = 18
DEFAULT_OBSERVE_FRACTION = 0.55
DEFAULT_FRAMES_PER_EVENT = 3
DEFAULT_QUESTIONS = 100
PERSON_TORSO_Z = 1.15
_OWN_FILES = (
    "README.txt",
    "camera.yaml",
    "scene.yaml",
    "object_captions.json",
    "truth.json",
    "questions.csv",
    "questions.jsonl",
    "observations.jsonl",
)


@dataclass(frozen=True)
class SimSummary:
    """What ``simulate`` wrote."""

    out_dir: Path
    seed: int
    days: int
    rooms: int
    objects: int
    fixtures: int
    activities: int
    observed_events: int
    frames: int
    questions: int
    answerable_questions: int
    unseen_objects: int
    bytes_written: int
    rendered: bool


def simulate(
    out_dir: Path,
    *,
    seed: int = 1,
    days: int = 3,
    rooms: int | None = None,
    objects: int | None = None,
    render: bool = True,
    camera: CameraSpec | None = None,
    progress: bool = True,
    activities_per_day: int | None = None,
    observe_fraction: float = DEFAULT_OBSERVE_FRACTION,
    frames_per_event: int = DEFAULT_FRAMES_PER_EVENT,
    questions: int = DEFAULT_QUESTIONS,
) -> SimSummary:
    """Write a simulated dataset to ``out_dir`` and return what was written.

    Same arguments, same bytes. ``rooms``/``objects`` default to 5 rooms and 18 portable objects
    (plus the furniture and appliances). Each day holds 13–19 activities (fewer at weekends) unless
    ``activities_per_day`` fixes the count; the robot sees each with a probability that grows with
    ``observe_fraction`` (1.0: all). With ``render=False`` no frames are drawn and
    ``observations.jsonl`` carries the observed events instead.
    """
    camera = camera or CameraSpec()
    if frames_per_event < 2:
        raise EggError(
            "an event needs at least 2 frames (first and last)", field="frames_per_event"
        )
    if questions < 0:
        raise EggError("question count must be ≥ 0", field="questions")
    _prepare(out_dir)
    world = build_world(
        seed, rooms or DEFAULT_ROOMS, DEFAULT_OBJECTS if objects is None else objects
    )
    options = ScriptOptions(
        days=days, activities_per_day=activities_per_day, observe_fraction=observe_fraction
    )
    log = run_script(world, seed, options, progress=progress)
    log.options.update(
        {
            "render": render,
            "frames_per_event": frames_per_event,
            "questions": questions,
            "rooms": len(world.rooms),
            "objects": sum(o.portable for o in world.objects.values()),
        }
    )
    writer = _Writer(out_dir, world, log, camera, seed, frames_per_event)
    observed = [a for a in log.activities if a.observed]
    background: list[Callable[[], int]] = []
    if render:
        with Progress(disable=not progress, transient=True) as bar:
            task = bar.add_task("rendering events", total=len(observed))
            for activity in observed:
                writer.render_event(activity)
                bar.advance(task)
        writer.finish_batches()
    else:
        background.append(lambda: writer.write_observations(observed))
    background.append(writer.write_truth)

    def foreground() -> QuestionSet:
        made = question_maker.generate(log, seed, questions)
        writer.add(write_text(out_dir / "questions.csv", question_maker.csv_text(made)))
        writer.add(write_text(out_dir / "questions.jsonl", question_maker.jsonl_text(made)))
        writer.write_metadata()
        return made

    written, made = _alongside(background, foreground)
    writer.add(written)
    return SimSummary(
        out_dir=out_dir,
        seed=seed,
        days=days,
        rooms=len(world.rooms),
        objects=sum(o.portable for o in world.objects.values()),
        fixtures=sum(not o.portable for o in world.objects.values()),
        activities=len(log.activities),
        observed_events=len(observed),
        frames=writer.frames,
        questions=len(made),
        answerable_questions=sum(q.answerable for q in made),
        unseen_objects=writer.unseen,
        bytes_written=writer.bytes_written,
        rendered=render,
    )


def _alongside(background: list[Callable[[], int]], foreground: Callable[[], T]) -> tuple[int, T]:
    """Run each ``background`` writer (returning its byte count) in a forked process while
    ``foreground`` runs here, where POSIX fork exists; otherwise one after the other.

    Long ``--no-render`` histories spend longer writing the observation records and the truth
    log than simulating them, so a 2-core machine writes them at the same time. Only a
    single-threaded process forks (forking one with threads can deadlock). The bytes written do
    not depend on which way it ran. Returns the background byte total and the
    foreground's result.
    """
    forkable = "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1
    if not forkable or len(background) == 1:
        return sum(job() for job in background), foreground()
    context = multiprocessing.get_context("fork")
    results = context.SimpleQueue()

    def child(job: Callable[[], int]) -> None:
        try:
            results.put((job(), None))
        except BaseException as err:  # reported to the parent, which raises it
            results.put((0, err.args[0] if err.args else repr(err)))

    processes = [context.Process(target=child, args=(job,), daemon=True) for job in background]
    for process in processes:
        process.start()
    try:
        value = foreground()
    finally:
        outcomes = [results.get() for _ in processes]
        for process in processes:
            process.join()
    problems = [problem for _, problem in outcomes if problem is not None]
    if problems:
        raise EggError(f"writing in the background failed: {problems[0]}")
    return sum(int(written) for written, _ in outcomes), value


def _prepare(out_dir: Path) -> None:
    """Make ``out_dir`` empty: refuse a non-empty folder unless it is an earlier simulator output."""
    if out_dir.exists() and not out_dir.is_dir():
        raise EggError("output path exists and is not a folder", file=out_dir)
    if out_dir.is_dir() and any(out_dir.iterdir()):
        readme = out_dir / "README.txt"
        if not readme.is_file() or not readme.read_text(encoding="utf-8").startswith(
            DATASET_MARKER
        ):
            raise EggError(
                "output folder is not empty and holds no simulated dataset", file=out_dir
            )
        for entry in out_dir.iterdir():
            if entry.is_dir() and entry.name.startswith("batch_"):
                shutil.rmtree(entry)
            elif entry.name in _OWN_FILES:
                entry.unlink()
    out_dir.mkdir(parents=True, exist_ok=True)


@dataclass
class _FrameState:
    time: int
    person: Pose2
    hands: tuple[bool, bool]
    positions: dict[str, Vec3]


@dataclass
class _Batch:
    next_frame: int = 0
    odometry: dict[str, dict[str, Any]] = field(default_factory=dict)


class _Writer:
    """Writes one dataset: frames, event YAMLs, odometry, observation records and metadata."""

    def __init__(
        self, out_dir: Path, world: World, log: TruthLog, camera: CameraSpec, seed: int, frames: int
    ) -> None:
        self.out_dir = out_dir
        self.world = world
        self.log = log
        self.camera = camera
        self.seed = seed
        self.frames_per_event = frames
        self.planner = RobotPlanner(world, camera)
        self.instance_of = {name: index + 2 for index, name in enumerate(world.objects)}
        person_dice = Dice(seed, "person")
        self.shirt = person_dice.pick(("blue", "green", "red", "orange", "teal", "purple"))
        self.trousers = person_dice.pick(("navy", "black", "grey", "brown"))
        self.robot_dice = Dice(seed, "robot")
        self.batches: dict[str, _Batch] = {}
        self.bytes_written = 0
        self.frames = 0
        self.unseen = 0
        self._renderer: Renderer | None = None
        self._preview: Renderer | None = None
        self._static: dict[str, list[tuple[Part, int]]] = {}
        self.min_pixels = max(6, round(25 * camera.width * camera.height / 480_000))
        small = camera.scaled(max(32, camera.width // 4), max(24, camera.height // 4))
        self.preview_camera = small
        self.preview_pixels = max(3.0, 12.0 * small.width * small.height / 30_000)

    def add(self, count: int) -> None:
        self.bytes_written += count

    # --- shared by both modes ---------------------------------------------------------------

    def frame_times(self, activity: Activity) -> list[int]:
        """Return the time stamps (ns) of the event's frames, first at its start, last at its end."""
        count = self.frames_per_event
        span = activity.end - activity.start
        return [activity.start + span * k // (count - 1) for k in range(count)]

    def frame_states(self, activity: Activity) -> list[_FrameState]:
        """Return the person and the involved objects at each frame of the event."""
        count = self.frames_per_event
        times = self.frame_times(activity)
        objects = self.world.objects
        carried_in = [i for i in activity.involved if i.carried_in]
        carried_out = [i for i in activity.involved if i.after.room is None]
        movers = [i for i in activity.involved if objects[i.name].portable and i.moved][:2]
        states: list[_FrameState] = []
        for k, t in enumerate(times):
            if k == 0:
                positions = {i.name: i.first_position for i in activity.involved}
                states.append(
                    _FrameState(
                        t,
                        activity.person_start,
                        (len(carried_in) > 0, len(carried_in) > 1),
                        positions,
                    )
                )
            elif k == count - 1:
                positions = {i.name: i.last_position for i in activity.involved}
                states.append(
                    _FrameState(
                        t,
                        activity.person_end,
                        (len(carried_out) > 0, len(carried_out) > 1),
                        positions,
                    )
                )
            else:
                positions = {i.name: i.first_position for i in activity.involved}
                for hand, mover in enumerate(movers):
                    positions[mover.name] = held_position(
                        activity.person_start, hand, objects[mover.name]
                    )
                states.append(
                    _FrameState(
                        t, activity.person_start, (len(movers) > 0, len(movers) > 1), positions
                    )
                )
        return states

    def robot_frames(self, base: RobotPose) -> list[RobotPose]:
        return frame_poses(base, self.frames_per_event, self.robot_dice)

    def focus(self, activity: Activity) -> Vec3:
        points = [p for i in activity.involved for p in (i.first_position, i.last_position)]
        points.append((activity.person_start[0], activity.person_start[1], PERSON_TORSO_Z))
        return focus_of(points)

    # --- without rendering ------------------------------------------------------------------

    def observation_record(self, activity: Activity) -> dict[str, Any]:
        """Return the ``observations.jsonl`` record of an observed activity."""
        assert activity.observation is not None
        candidates = self.planner.candidates(
            activity.room, self.focus(activity), (activity.person_start, activity.person_end)
        )
        poses = self.robot_frames(self.planner.choose(candidates))
        times = self.frame_times(activity)
        objects = self.world.objects
        return {
            "activity": activity.id,
            "batch": activity.observation["batch"],
            "event": activity.observation["event"],
            "start": activity.start,
            "end": activity.end,
            "location": activity.room,
            "event_description": activity.caption,
            "poses": [
                {
                    "timestamp": t,
                    "base_odom": p.base_odom(),
                    "camera_odom": p.camera_odom(self.camera),
                }
                for t, p in zip(times, poses, strict=True)
            ],
            "objects": {
                i.name: {
                    "object_class": objects[i.name].object_class,
                    "description": i.description,
                    "first_position": list(i.first_position),
                    "last_position": list(i.last_position),
                    "first_timestamp": activity.start,
                    "last_timestamp": activity.end,
                }
                for i in activity.involved
            },
            "person": {
                "first_position": [
                    activity.person_start[0],
                    activity.person_start[1],
                    PERSON_TORSO_Z,
                ],
                "last_position": [activity.person_end[0], activity.person_end[1], PERSON_TORSO_Z],
            },
        }

    # --- rendering --------------------------------------------------------------------------

    def _renderers(self) -> tuple[Renderer, Renderer]:
        if self._renderer is None or self._preview is None:
            self._renderer = Renderer(self.camera)
            self._preview = Renderer(self.preview_camera)
        return self._renderer, self._preview

    def _static_parts(self, room: str) -> list[tuple[Part, int]]:
        if room not in self._static:
            self._static[room] = [
                (part, self.instance_of[f.name])
                for f in self.world.fixtures_in(room)
                for part in f.parts
            ]
        return self._static[room]

    def _bystanders(self, activity: Activity) -> list[tuple[Part, int]]:
        """Return the parts of the portable objects in the room that the activity does not touch."""
        involved = set(activity.names())
        parts: list[tuple[Part, int]] = []
        for name, truth in self.log.objects.items():
            obj = self.world.objects[name]
            if not obj.portable or name in involved:
                continue
            placement = truth.at(activity.start)
            if placement.room == activity.room and placement.position is not None:
                parts += [(p, self.instance_of[name]) for p in obj.parts_at(placement.position)]
        return parts

    def _scene(
        self, activity: Activity, state: _FrameState, bystanders: list[tuple[Part, int]]
    ) -> list[tuple[Part, int]]:
        parts = list(self._static_parts(activity.room)) + bystanders
        for name, position in state.positions.items():
            obj = self.world.objects[name]
            if obj.portable:
                parts += [(p, self.instance_of[name]) for p in obj.parts_at(position)]
        parts += [
            (p, PERSON_INSTANCE)
            for p in person_parts(state.person, self.shirt, self.trousers, state.hands)
        ]
        return parts

    def render_event(self, activity: Activity) -> None:
        """Render an observed activity's frames, write them and its event YAML."""
        assert activity.observation is not None
        renderer, preview = self._renderers()
        room = self.world.rooms[activity.room]
        states = self.frame_states(activity)
        bystanders = self._bystanders(activity)
        scenes = [self._scene(activity, s, bystanders) for s in states]
        targets = [self.instance_of[n] for n in activity.names()] + [PERSON_INSTANCE]
        ends = (0, len(states) - 1)

        def visibility(pose: RobotPose) -> float:
            """Score a pose by how well the first and last frames show each object and the person.

            An object scores fully once it covers ``self.preview_pixels`` preview pixels (about
            190 pixels at 800×600), so the robot prefers views where nothing is only a sliver.
            """
            score = 0.0
            for k in ends:
                frame = preview.render(room, scenes[k], pose, 0)
                counts = np.bincount(frame.instance.ravel(), minlength=max(targets) + 1)
                score += sum(min(1.0, counts[t] / self.preview_pixels) for t in targets)
            return score

        candidates = self.planner.candidates(
            activity.room, self.focus(activity), (activity.person_start, activity.person_end)
        )
        base = self.planner.choose(candidates, visibility, perfect=2.0 * len(targets))
        poses = self.robot_frames(base)
        batch_name = activity.observation["batch"]
        event = activity.observation["event"]
        batch = self.batches.setdefault(batch_name, _Batch())
        folder = self.out_dir / batch_name / event
        frame_ids: list[int] = []
        rendered: list[Frame] = []
        for state, pose, scene in zip(states, poses, scenes, strict=True):
            frame_id = batch.next_frame
            batch.next_frame += 1
            frame = renderer.render(
                room, scene, pose, derive_seed(self.seed, "depth", batch_name, frame_id)
            )
            self.add(
                write_png(folder / "color" / f"color_frame_{frame_id:04d}.png", frame.colour_bgr)
            )
            self.add(write_npy(folder / "depth" / f"depth_frame_{frame_id:04d}.npy", frame.depth))
            batch.odometry[str(frame_id)] = {
                "timestamp": state.time,
                "base_odom": pose.base_odom(),
                "camera_odom": pose.camera_odom(self.camera),
            }
            frame_ids.append(frame_id)
            rendered.append(frame)
            self.frames += 1
        objects_of_interest, surfaces, unseen = self._masks(activity, rendered, frame_ids)
        person = mask_to_polygon(rendered[0].instance == PERSON_INSTANCE)
        record = {
            # Relative to the event YAML's own folder (the batch), as the reference resolves them.
            "clip_path": f"{event}/color",
            "image_path": event,
            "image_odometry_file": "image_odometry.json",
            "from_frame": frame_ids[0],
            "to_frame": frame_ids[-1],
            "first_person_mask": person,
            "location": activity.room,
            "event_description": activity.caption,
            "objects_of_interest": objects_of_interest,
        }
        yaml_path = f"{batch_name}/{event}.yaml"
        self.add(write_yaml(self.out_dir / yaml_path, record))
        activity.observation.update(
            {
                "yaml": yaml_path,
                "from_frame": frame_ids[0],
                "to_frame": frame_ids[-1],
                "objects": surfaces,
                "unseen": unseen,
            }
        )
        self.unseen += len(unseen)

    def _masks(
        self, activity: Activity, frames: list[Frame], frame_ids: list[int]
    ) -> tuple[dict[str, Any], dict[str, Any], list[str]]:
        """Return objects_of_interest, the visible-surface truth per object, and unseen objects."""
        height, width = self.camera.height, self.camera.width
        counts = [
            np.bincount(f.instance.ravel(), minlength=len(self.instance_of) + 2) for f in frames
        ]
        interest: dict[str, Any] = {}
        surfaces: dict[str, Any] = {}
        unseen: list[str] = []
        for involvement in activity.involved:
            instance = self.instance_of[involvement.name]
            visible = [k for k, c in enumerate(counts) if c[instance] >= self.min_pixels]
            if not visible:
                unseen.append(involvement.name)
                continue
            first, last = visible[0], visible[-1]
            outlines = {}
            truth = {}
            for key, k in (("first", first), ("last", last)):
                mask = frames[k].instance == instance
                polygon = mask_to_polygon(mask)
                outlines[key] = polygon
                returned = mask & polygon_to_mask(polygon, height, width) & (frames[k].depth > 0)
                centroid = frames[k].surface_centroid(returned)
                truth[key] = [round(v, 5) for v in centroid] if centroid is not None else None
            interest[involvement.name] = {
                "object_class": self.world.objects[involvement.name].object_class,
                "first_frame": frame_ids[first],
                "last_frame": frame_ids[last],
                "first_mask": outlines["first"],
                "last_mask": outlines["last"],
                "description": involvement.description,
            }
            surfaces[involvement.name] = {
                "first_frame": frame_ids[first],
                "last_frame": frame_ids[last],
                "first_surface": truth["first"],
                "last_surface": truth["last"],
            }
        return interest, surfaces, unseen

    def write_observations(self, observed: list[Activity]) -> int:
        """Write ``observations.jsonl`` for the observed activities; return the byte count."""
        text = "".join(f"{json_text(self.observation_record(a))}\n" for a in observed)
        return write_text(self.out_dir / "observations.jsonl", text)

    def finish_batches(self) -> None:
        """Write each batch's image-odometry JSON (frame ids in numeric order)."""
        for name, batch in self.batches.items():
            text = json_text(batch.odometry, sort_keys=False)
            self.add(write_text(self.out_dir / name / "image_odometry.json", text + "\n"))

    # --- metadata -------------------------------------------------------------------------

    def write_metadata(self) -> None:
        out = self.out_dir
        self.add(write_yaml(out / "camera.yaml", self.camera.intrinsics()))
        self.add(
            write_yaml(
                out / "scene.yaml",
                {
                    "timezone": self.log.timezone,
                    "start_date": self.log.start_date,
                    "days": self.log.days,
                    "rooms": self.log.rooms,
                },
            )
        )
        captions = {name: obj.caption for name, obj in self.world.objects.items()}
        self.add(write_json(out / "object_captions.json", captions))
        self.add(write_text(out / "README.txt", readme_text(self.log, self.camera)))

    def write_truth(self) -> int:
        """Write ``truth.json``; return the byte count."""
        return write_json(self.out_dir / "truth.json", self.log.to_json())


def iter_event_yamls(root: Path) -> Iterator[Path]:
    """Yield the event YAMLs of a dataset in batch and event order."""
    batches = sorted(
        (p for p in root.glob("batch_*") if p.is_dir()), key=lambda p: int(p.name.split("_")[1])
    )
    for batch in batches:
        yield from sorted(batch.glob("event_*.yaml"))


def regenerate_command(log: TruthLog, camera: CameraSpec) -> str:
    """Return the ``egg sim`` command line that writes this dataset again."""
    o = log.options
    words = [
        f"egg sim --seed {log.seed} --days {log.days}",
        f"--rooms {o['rooms']}",
        f"--objects {o['objects']}",
    ]
    if o["activities_per_day"] is not None:
        words.append(f"--activities-per-day {o['activities_per_day']}")
    if o["observe_fraction"] != DEFAULT_OBSERVE_FRACTION:
        words.append(f"--observe-fraction {o['observe_fraction']}")
    if o["frames_per_event"] != DEFAULT_FRAMES_PER_EVENT:
        words.append(f"--frames-per-event {o['frames_per_event']}")
    if not o["render"]:
        words.append("--no-render")
    if (camera.width, camera.height) != (CameraSpec().width, CameraSpec().height):
        words.append(f"--width {camera.width} --height {camera.height}")
    if o["questions"] != DEFAULT_QUESTIONS:
        words.append(f"--questions {o['questions']}")
    return " ".join([*words, "-o DIR"])


def readme_text(log: TruthLog, camera: CameraSpec) -> str:
    """Return ``DIR/README.txt``: the layout and the conventions a reader must follow."""
    c = camera
    return f"""{DATASET_MARKER} (eggraph.sim), seed {log.seed}, {log.days} day(s) from {log.start_date},
scene timezone {log.timezone}. Regenerate with:
  {regenerate_command(log, camera)}

Paths in an event YAML are relative to that YAML's folder (its batch_<d>/), as the reference
implementation resolves them; every other path inside a file is relative to this folder.

batch_<d>/            one batch per simulated day
  event_<n>.yaml      one observed event: clip_path (the event's colour-frame folder event_<n>/color;
                      no video is encoded), image_path (the event's frame folder event_<n>),
                      image_odometry_file (image_odometry.json), from_frame, to_frame,
                      location (room name), event_description (caption), first_person_mask,
                      objects_of_interest {{name: {{object_class, first_frame, last_frame,
                      first_mask, last_mask, description (the object's role in the event)}}}}
  event_<n>/color/color_frame_<id>.png   8-bit colour
  event_<n>/depth/depth_frame_<id>.npy   float32 z-depth in metres, 0 = no return
  image_odometry.json {{"<id>": {{"timestamp": ns since the Unix epoch (UTC),
                      "base_odom": [[x, y, z], [qx, qy, qz, qw]],
                      "camera_odom": [[x, y, z], [qx, qy, qz, qw]]}}}}

Frame ids count up through a batch; an id names the file pair in its event folder and a key of
the batch's odometry JSON. <id> is zero-padded to at least 4 digits.

Masks are polygons [[x, y], ...] of pixel vertices (x = column, y = row), as cv2.fillPoly takes
them; the largest visible piece of the object, holes filled.

Frames and poses: map frame ROS REP-103 (x forward, y left, z up; metres; floor at z = 0),
quaternions (x, y, z, w). base_odom is the robot base on the floor. camera_odom is the pose of
the camera OPTICAL frame (x right, y down, z forward) in the map frame: a pixel (u, v) with depth
d is the optical point p = ((u - cx) * d / fx, (v - cy) * d / fy, d) and the map point
R(q) @ p + t, with [t, q] = camera_odom. Pixel coordinates are integers at pixel centres.

camera.yaml: fx {c.fx}, fy {c.fy}, cx {c.cx}, cy {c.cy}, width {c.width}, height {c.height}.
Depth returns between {c.min_range_m} and {c.max_range_m} m, noise sigma {c.noise_per_m2} * d^2,
about {c.dropout:.0%} random dropouts, more on glass/steel and on depth edges.

scene.yaml: timezone, start_date, rooms {{name: {{kind, centre, bounds, height}}}}.
object_captions.json: {{object name: appearance caption}} (ground truth, as a captioner would say).
truth.json: the truth log (every object's placement/state over time, every activity, observed or
not, and the activity id -> event YAML mapping with the visible-surface centroid of each mask).
questions.csv: query|modality|answer; questions.jsonl: one record per question with the current
time "now", the truth facts it needs and whether it is answerable from what the robot observed.
observations.jsonl (only without rendering): one record per observed event with poses, true object
positions and captions instead of frames.

Self-check: egg sim --check DIR back-projects every mask and compares with truth.json.
"""
