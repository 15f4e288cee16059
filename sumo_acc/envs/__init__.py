"""Gymnasium environments (registered by string entry point in ``sumo_acc._registration``)."""
