"""Atomic file writes: a reader sees the old file or the new one, whole, never half."""

import os
import pathlib
import tempfile


def write_bytes(path, data: bytes):
  """Writes `data` to a temporary file beside `path`, then renames it into place."""
  path = pathlib.Path(path)
  path.parent.mkdir(parents=True, exist_ok=True)
  fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix='.tmp')
  try:
    with os.fdopen(fd, 'wb') as f:
      f.write(data)
      f.flush()
      os.fsync(f.fileno())
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would hide the file from others.
    os.replace(tmp, path)
  except BaseException:
    os.unlink(tmp)
    raise
