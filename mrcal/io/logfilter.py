"""Each warning once: a check run for every point of a study or every candidate of an
optimisation would otherwise repeat the same line for each."""

import logging


class OncePerMessage(logging.Filter):
    """A logging filter that lets each warning (or worse) through once; lower levels pass."""

    def __init__(self):
        super().__init__()
        self._seen = set()

    def filter(self, record):
        if record.levelno < logging.WARNING:
            return True
        message = record.getMessage()
        if message in self._seen:
            return False
        self._seen.add(message)
        return True


def warn_once():
    """Add :class:`OncePerMessage` to every handler of the root logger."""
    for handler in logging.getLogger().handlers:
        handler.addFilter(OncePerMessage())
