"""Importers: what robots already produce (Hydra scene graphs, caption memories, ROS bags,
action-step logs) turned into EGG records or EGG-layout datasets."""

from eggraph.importers.hydra import LABEL_MAPS, HydraReport, import_hydra

__all__ = ["LABEL_MAPS", "HydraReport", "import_hydra"]
