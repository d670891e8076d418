"""Writing output files safely: checked before the work starts, written atomically, never over an input.

* :func:`check_output` is called before a command does its work (a search, a
  drawing): the output's folder must exist and be writable, the output must not
  be a directory, a device or one of the command's inputs.
* :func:`atomic_path` / :func:`write_text_atomic` write to a temporary file in
  the output's own folder and rename it over the output only once complete, so
  that a failure (a full disk, an error half-way) never truncates a good file.
* :func:`default_output` makes a default output name from an input file's own
  name (never from free text inside a file), in the folder asked for.
"""

from __future__ import annotations

import contextlib
import os
import re
import stat
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path

from drina.errors import InputError


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (a.exists() and b.exists() and os.path.samefile(a, b))
    except OSError:
        return False


def check_output(path: str | Path, *, inputs: Iterable[str | Path] = (), field: str = "--output") -> Path:
    """Refuse (InputError) an output that cannot be written, or that is one of ``inputs``; return it as a Path."""
    path = Path(path)
    file = str(path)
    if not path.name or path.name in (".", ".."):
        raise InputError("is a folder, not a file name", field=field, file=file)
    for given in inputs:
        if given and _same_file(path, Path(given)):
            raise InputError("is one of the command's inputs: drina never writes over an input", field=field, file=file)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"cannot be written ({exc.strerror})", field=field, file=file) from None
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise InputError("is a folder, not a file", field=field, file=file)
        if not stat.S_ISREG(st.st_mode):
            raise InputError("is not a regular file (a device, a pipe or a socket)", field=field, file=file)
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"the output's folder {str(folder)!r} does not exist", field=field, file=file)
    try:  # the one true test of writability: make (and remove) a file there
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"the output's folder {str(folder)!r} is not writable ({exc.strerror})",
                         field=field, file=file) from None
    if st is not None and not os.access(path, os.W_OK):
        raise InputError("the file exists and is read-only", field=field, file=file)
    return path


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path next to ``path`` to write; renamed onto ``path`` when the block ends without an error.

    On an error the temporary file is removed and ``path`` is left as it was.
    The suffix is kept, for writers that choose a format by it.
    """
    path = Path(path)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    except OSError as exc:
        raise InputError(f"cannot write the output ({exc.strerror})", file=str(path)) from None
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        mode = 0o666 & ~_umask()
        if path.exists():
            mode = stat.S_IMODE(os.stat(path).st_mode)
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except OSError as exc:
        raise InputError(f"cannot write the output ({exc.strerror or exc})", file=str(path)) from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through a temporary file and a rename."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
    return Path(path)


_UNSAFE = re.compile(r"[^A-Za-z0-9._+-]+")


def safe_stem(name: str) -> str:
    """A file-name stem from ``name``: path separators and other odd characters become ``_``, no leading dot."""
    stem = _UNSAFE.sub("_", name).strip("._") or "plan"
    return stem[:100]


def default_output(input_name: str | Path, suffix: str, *, folder: str | Path = ".") -> Path:
    """``folder/STEM{suffix}``, STEM being the input file's own name without its suffix, made safe."""
    p = Path(str(input_name))
    stem = p.name
    for ext in (".plan.json", ".yaml", ".yml", ".json"):
        if stem.endswith(ext):
            stem = stem[: -len(ext)]
            break
    return Path(folder) / f"{safe_stem(stem)}{suffix}"


def make_output_folder(path: str | Path, *, field: str = "--out") -> Path:
    """Create (if need be) a folder for a command's outputs, refused (InputError) if it cannot be made or written."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise InputError("is a file, not a folder", field=field, file=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot make the folder ({exc.strerror})", field=field, file=str(path)) from None
    try:
        fd, probe = tempfile.mkstemp(prefix=".drina.", suffix=".probe", dir=path)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"the folder is not writable ({exc.strerror})", field=field, file=str(path)) from None
    return path
