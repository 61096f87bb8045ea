"""The result store of a study: `out/<study>/`, content-keyed, atomic, resumable.

Layout:

- `plan.csv` — the study's cases (the loader's table), written at the start of a run;
- `results/chunk-<hash>.json` — one file per finished chunk: a summary row per case
  (status, error, maxima), with the SHA-256 of its payload; written to a temporary
  file and renamed, so a file is either complete or absent. A file that does not
  parse or whose checksum fails is set aside as `.corrupt` and its cases recomputed;
- `histories/<case_id>.npz` — full histories of the cases that keep them;
- `study.json` — the validated study; `manifest.json` — written last by each run;
- `.lock` — held (flock) by the running process; released by the kernel if it dies.

Case ids hash the case's inputs and the solver version, so a case already in the
store is never computed again, and a new solver version computes everything anew.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import json
import math
import os
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from studytool.errors import StudytoolError

STORE_VERSION = 1


class StoreLocked(StudytoolError):
    """Another run holds the study's output folder."""


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically: a temporary file in the same folder, fsync, rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` when the block succeeds."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def _json_default(value: object) -> object:
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    msg = f"not JSON serialisable: {type(value).__name__}"
    raise TypeError(msg)


def _encode(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return {"float": "inf" if value > 0 else ("-inf" if value < 0 else "nan")}
    return value


def _decode(value: object) -> object:
    if isinstance(value, dict) and set(value) == {"float"}:
        return float(value["float"])  # type: ignore[arg-type]
    return value


class ResultStore:
    """The output folder of one study."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self.results = self.root / "results"
        self.histories = self.root / "histories"
        self._lock_fd: int | None = None

    # ------------------------------------------------------------------ lock
    @contextlib.contextmanager
    def locked(self, wait: bool = False) -> Iterator[None]:
        """Hold the folder's lock; refuse (or wait) if another run holds it."""
        self.root.mkdir(parents=True, exist_ok=True)
        path = self.root / ".lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            flags = fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB)
            try:
                fcntl.flock(fd, flags)
            except OSError as exc:
                if exc.errno not in (errno.EAGAIN, errno.EACCES):
                    raise
                holder = os.pread(fd, 200, 0).decode(errors="replace").strip() or "another process"
                msg = (
                    f"{self.root}: another run of this study is in progress ({holder}); "
                    "wait for it to finish (or use --wait), or stop it"
                )
                raise StoreLocked(msg) from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"pid {os.getpid()} since {time.strftime('%Y-%m-%d %H:%M:%S')}".encode(), 0)
            self._lock_fd = fd
            yield
        finally:
            self._lock_fd = None
            with contextlib.suppress(OSError):
                fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)

    # --------------------------------------------------------------- results
    def write_chunk(self, rows: list[dict[str, object]]) -> Path:
        """Store the summary rows of one finished chunk atomically."""
        ids = [str(r["case_id"]) for r in rows]
        name = "chunk-" + hashlib.sha256("\n".join(ids).encode()).hexdigest()[:16] + ".json"
        payload = json.dumps([{k: _encode(v) for k, v in r.items()} for r in rows], default=_json_default, sort_keys=True)
        record = {"version": STORE_VERSION, "sha256": hashlib.sha256(payload.encode()).hexdigest(), "rows": payload}
        path = self.results / name
        atomic_write_text(path, json.dumps(record))
        return path

    def read_rows(self) -> Iterator[dict[str, object]]:
        """Every stored summary row; corrupt files are set aside and skipped."""
        if not self.results.exists():
            return
        for path in sorted(self.results.glob("chunk-*.json")):
            rows = self._read_chunk(path)
            if rows is None:
                with contextlib.suppress(OSError):
                    os.replace(path, path.with_suffix(".corrupt"))
                continue
            yield from rows

    @staticmethod
    def _read_chunk(path: Path) -> list[dict[str, object]] | None:
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            payload = record["rows"]
            if record.get("version") != STORE_VERSION:
                return None
            if hashlib.sha256(payload.encode()).hexdigest() != record["sha256"]:
                return None
            rows = json.loads(payload)
            if not isinstance(rows, list) or not all(isinstance(r, dict) and "case_id" in r for r in rows):
                return None
            return [{k: _decode(v) for k, v in r.items()} for r in rows]
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def statuses(self) -> dict[str, str]:
        """Status of every stored case by id, without keeping the rows."""
        out: dict[str, str] = {}
        for r in self.read_rows():
            out[str(r["case_id"])] = str(r.get("status", ""))
        return out

    def finished(self) -> dict[str, dict[str, object]]:
        """Summary row of every stored case, by case id (the last one stored wins)."""
        return {str(r["case_id"]): r for r in self.read_rows()}

    # ------------------------------------------------------------- histories
    def write_history(self, case_id: str, arrays: dict[str, np.ndarray]) -> None:
        import io

        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        atomic_write_bytes(self.histories / f"{case_id}.npz", buf.getvalue())

    def read_history(self, case_id: str) -> dict[str, np.ndarray] | None:
        path = self.histories / f"{case_id}.npz"
        try:
            with np.load(path, allow_pickle=False) as data:
                return {k: data[k] for k in data.files}
        except (OSError, ValueError, EOFError):
            return None

    def has_history(self, case_id: str) -> bool:
        return (self.histories / f"{case_id}.npz").exists()

    # -------------------------------------------------------- plan, manifest
    def write_json(self, name: str, obj: object) -> None:
        atomic_write_text(self.root / name, json.dumps(obj, indent=2, default=_json_default, sort_keys=True) + "\n")

    def read_json(self, name: str) -> object | None:
        try:
            return json.loads((self.root / name).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
