"""Folders of pickles that the processes of one user share (solved derivations, pint's
parsed unit definitions), each named by an environment variable and used only where it
is that user's own: a pickle runs code when it is loaded."""

from __future__ import annotations

import os
import stat
from pathlib import Path


def private_folder(variable: str) -> Path | None:
    """The folder ``$variable`` names, or None when it is unset or set to "".

    Raises ValueError if the folder is not this user's own, or others can write to it."""
    name = os.environ.get(variable)
    if not name:
        return None
    folder = Path(name)
    info = folder.stat()
    if not stat.S_ISDIR(info.st_mode) or info.st_uid != os.geteuid() \
            or info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise ValueError(f"{variable}={name!r} must be a folder owned by this user "
                         "that no one else can write to")
    return folder
