"""Exceptions whose message is meant for the user (the CLI prints it and exits with code 2)."""


class UserInputError(ValueError):
    """Bad input from a user: a file, field or value, with what is allowed, in one line."""
