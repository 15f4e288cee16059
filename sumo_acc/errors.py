"""Exceptions: bad user input (the CLI prints it and exits with code 2) and runtime faults.

:class:`UserInputError` is for what a user gave (a file, field or value) and can fix there; it is
raised before any work starts. :class:`SimulationError` is for what goes wrong while a simulation
runs (a non-finite command reaching a plant, a scene that cannot go on); the batch runner records
it as the episode's failure, the CLI reports it as an error of the run, not of the input.
"""


class UserInputError(ValueError):
    """Bad input from a user: a file, field or value, with what is allowed, in one line."""


class SimulationError(RuntimeError):
    """A fault while a simulation runs (not the user's input): named, with the step's state."""
