"""Reasoning over pruned graphs: planners choose I_Q, answerers answer over G_Q (§V-B)."""
