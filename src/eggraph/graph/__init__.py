"""The Event-Grounding Graph: records, the indexed container, and id-set views (§III, §IV-A)."""

from eggraph.graph.graph import EventGroundingGraph, Node
from eggraph.graph.model import (
    ROBOT,
    EventEdge,
    EventNode,
    ObjectNode,
    PositionSample,
    RoomNode,
    SpatialEdge,
    StateSample,
)
from eggraph.graph.poses import ObservationPose, Pose, Vec3
from eggraph.graph.view import View

__all__ = [
    "ROBOT",
    "EventEdge",
    "EventGroundingGraph",
    "EventNode",
    "Node",
    "ObjectNode",
    "ObservationPose",
    "Pose",
    "PositionSample",
    "RoomNode",
    "SpatialEdge",
    "StateSample",
    "Vec3",
    "View",
]
