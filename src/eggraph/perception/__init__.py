"""Perception for the builder: camera model, masks, back-projection, appearance, re-id, captioners."""

from eggraph.perception.appearance import Appearance, appearance_of
from eggraph.perception.camera import CameraIntrinsics, load_camera
from eggraph.perception.captioning import (
    Captioners,
    EventCaption,
    EventCaptioner,
    EventCaptionRequest,
    EventObject,
    ObjectCaptioner,
    ObjectCaptionRequest,
    OfflineCaptioner,
    captioner_names,
    get_captioners,
    register_captioner,
)
from eggraph.perception.geometry import Extent, quaternion_matrix, to_map, visible_extent
from eggraph.perception.masks import Mask, rasterize
from eggraph.perception.reid import (
    AppearanceReId,
    NameReId,
    ReIdentifier,
    Track,
    get_reid,
    reid_names,
)

__all__ = [
    "Appearance",
    "AppearanceReId",
    "CameraIntrinsics",
    "Captioners",
    "EventCaption",
    "EventCaptionRequest",
    "EventCaptioner",
    "EventObject",
    "Extent",
    "Mask",
    "NameReId",
    "ObjectCaptionRequest",
    "ObjectCaptioner",
    "OfflineCaptioner",
    "ReIdentifier",
    "Track",
    "appearance_of",
    "captioner_names",
    "get_captioners",
    "get_reid",
    "load_camera",
    "quaternion_matrix",
    "rasterize",
    "register_captioner",
    "reid_names",
    "to_map",
    "visible_extent",
]
