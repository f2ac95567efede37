"""Reading a file the user names (a study file, a calibration.json): strictly, before anything is
computed or written. Only a regular file of bounded size is opened (a FIFO or a device could
block or never end), and its text must be UTF-8; anything else is a :class:`ConfigError` naming
the option that gave the file."""

import stat

from mrcal.errors import ConfigError


def read_small_text(path, option, limit):
    """The UTF-8 text of the regular file ``path`` of at most ``limit`` bytes, else a
    :class:`ConfigError` naming ``option``."""
    try:
        info = path.stat()
    except FileNotFoundError:
        raise ConfigError(f"{option}: file not found: {path}") from None
    except OSError as error:
        raise ConfigError(f"{option}: cannot read {path}: {error.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise ConfigError(f"{option}: {path} is {kind}")
    if info.st_size > limit:
        raise ConfigError(f"{option}: {path} has {info.st_size} bytes, more than {limit}")
    try:
        with open(path, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        raise ConfigError(f"{option}: cannot read {path}: {error.strerror}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(f"{option}: {path} is not UTF-8 text (byte {error.start})") from None
