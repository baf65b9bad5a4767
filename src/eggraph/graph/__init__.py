"""The Event-Grounding Graph: records, the indexed container, and id-set views (§III, §IV-A)."""

from eggraph.graph.graph import EventGroundingGraph, Node
from eggraph.graph.levels import Aggregate, Episode, Levels, Period, Tally, levels_of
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
    "Aggregate",
    "Episode",
    "EventEdge",
    "EventGroundingGraph",
    "EventNode",
    "Levels",
    "Node",
    "ObjectNode",
    "ObservationPose",
    "Period",
    "Pose",
    "PositionSample",
    "RoomNode",
    "SpatialEdge",
    "StateSample",
    "Tally",
    "Vec3",
    "View",
    "levels_of",
]
