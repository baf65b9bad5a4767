"""Appearance histograms, colour names, re-identification and the offline captioner."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from eggraph.errors import EggError
from eggraph.graph import EventGroundingGraph, Vec3
from eggraph.perception.appearance import Appearance, appearance_of
from eggraph.perception.captioning import (
    Captioners,
    EventCaptionRequest,
    EventObject,
    ObjectCaptionRequest,
    OfflineCaptioner,
    captioner_names,
    get_captioners,
    register_captioner,
)
from eggraph.perception.reid import AppearanceReId, NameReId, Track, get_reid


def patch(bgr: tuple[int, int, int], shade: float = 1.0) -> Appearance:
    """Return the appearance of a 20×20 patch of colour ``bgr`` with a left-to-right shading."""
    image = np.zeros((40, 40, 3), np.uint8)
    ramp = np.linspace(shade, 1.0, 20)[None, :, None]
    image[10:30, 10:30] = np.clip(np.array(bgr)[None, None, :] * ramp, 0, 255).astype(np.uint8)
    mask = np.zeros((40, 40), bool)
    mask[10:30, 10:30] = True
    return appearance_of(image, np.nonzero(mask))


RED, BLUE, WHITE, BLACK = (40, 35, 190), (185, 75, 35), (232, 236, 236), (30, 28, 28)


def test_same_colour_under_different_shading_is_similar() -> None:
    assert patch(RED).similarity(patch(RED, shade=0.6)) > 0.8
    assert patch(WHITE).similarity(patch(WHITE, shade=0.9)) > 0.8


def test_different_colours_are_dissimilar() -> None:
    assert patch(RED).similarity(patch(BLUE)) < 0.2
    assert patch(WHITE).similarity(patch(BLACK)) < 0.2


def test_colour_names_follow_the_median_colour() -> None:
    assert patch(RED).colour_name() == "red"
    assert patch(BLUE).colour_name() == "blue"
    assert patch(WHITE).colour_name() == "white"
    assert patch(BLACK).colour_name() == "black"


def test_appearance_round_trips_through_json_and_merges_by_pixels() -> None:
    red = patch(RED)
    back = Appearance.from_json(red.to_json())
    assert back is not None
    assert back.similarity(red) == pytest.approx(1.0, abs=1e-4)
    both = red.merged(patch(BLUE))
    assert both.pixels == 800
    assert both.similarity(red) == pytest.approx(both.similarity(patch(BLUE)), abs=0.05)
    assert Appearance.from_json({"histogram": [1.0]}) is None


@dataclass(frozen=True)
class Seen:
    label: str
    object_class: str
    first: Vec3 | None
    last: Vec3 | None
    appearance: Appearance | None
    size_m: float | None = 0.1


def test_name_reid_uses_the_dataset_names() -> None:
    g = EventGroundingGraph()
    mug = g.add_object("red_mug_0", "mug")
    sightings = [
        Seen("red_mug_0", "mug", None, None, None),
        Seen("kettle", "kettle", None, None, None),
    ]
    assert NameReId().assign(g, {}, sightings) == [mug.id, None]


def test_appearance_reid_matches_by_class_colour_and_place() -> None:
    g = EventGroundingGraph()
    tracks = {
        1: Track(1, "mug", patch(RED), (1.0, 0.0, 0.9), 0),
        2: Track(2, "mug", patch(WHITE), (1.1, 0.0, 0.9), 0),
        3: Track(3, "book", patch(RED), (1.0, 0.0, 0.9), 0),
    }
    reid = AppearanceReId()
    sightings = [
        Seen("x", "mug", (1.12, 0.0, 0.9), None, patch(WHITE, 0.8)),  # the white mug, in place
        Seen("y", "mug", (5.0, 3.0, 0.9), None, patch(RED, 0.7)),  # the red mug, carried away
        Seen("z", "mug", (1.0, 0.0, 0.9), None, patch(BLUE)),  # a blue mug: new
    ]
    assert reid.assign(g, tracks, sightings) == [2, 1, None]


def test_appearance_reid_keeps_identical_furniture_in_two_rooms_apart() -> None:
    tracks = {1: Track(1, "table", patch(WHITE), (2.0, 1.5, 0.4), 0)}
    far = Seen("t", "table", (14.0, 2.3, 0.4), None, patch(WHITE), size_m=1.2)
    near = Seen("t", "table", (2.3, 1.5, 0.4), None, patch(WHITE), size_m=1.2)
    reid = AppearanceReId()
    assert reid.assign(EventGroundingGraph(), tracks, [far]) == [None]
    assert reid.assign(EventGroundingGraph(), tracks, [near]) == [1]


def test_appearance_reid_matches_each_object_once_per_event() -> None:
    tracks = {1: Track(1, "mug", patch(RED), (1.0, 0.0, 0.9), 0)}
    sightings = [
        Seen("a", "mug", (3.0, 0.0, 0.9), None, patch(RED)),
        Seen("b", "mug", (1.0, 0.0, 0.9), None, patch(RED)),  # nearer: wins the match
    ]
    assert AppearanceReId().assign(EventGroundingGraph(), tracks, sightings) == [None, 1]


def test_unknown_reid_and_captioner_names_list_the_known_ones() -> None:
    with pytest.raises(EggError, match="appearance, name"):
        get_reid("magic")
    with pytest.raises(EggError, match="offline"):
        get_captioners("magic")


def test_offline_captioner_prefers_annotations_and_composes_otherwise() -> None:
    cap = OfflineCaptioner()
    assert (
        cap.caption_object(ObjectCaptionRequest("m", "mug", annotation="A red mug."))
        == "A red mug."
    )
    made = cap.caption_object(
        ObjectCaptionRequest("m", "water_bottle", colour="blue", room="office")
    )
    assert made == "A blue water bottle seen in the office."
    request = EventCaptionRequest(
        start=0,
        end=1,
        room="coffee_room",
        objects=[
            EventObject("m", "mug", None, 1.5),
            EventObject("k", "kettle", "Boiled water.", 0.01),
        ],
    )
    caption = cap.caption_event(request)
    assert caption.summary == "In the coffee room, someone moved a mug and used a kettle."
    assert caption.roles == {"m": "The mug was moved 1.50 m.", "k": "Boiled water."}
    annotated = cap.caption_event(
        EventCaptionRequest(start=0, end=1, room="office", objects=[], annotation="Someone left.")
    )
    assert annotated.summary == "Someone left."


def test_a_registered_captioner_is_found_by_name() -> None:
    class Loud(OfflineCaptioner):
        def caption_object(self, request: ObjectCaptionRequest) -> str:
            return request.name.upper()

    register_captioner("loud-test", lambda: Captioners(Loud(), Loud()))
    assert "loud-test" in captioner_names()
    assert (
        get_captioners("loud-test").objects.caption_object(ObjectCaptionRequest("mug", "mug"))
        == "MUG"
    )
