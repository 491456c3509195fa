"""The frame spool of a run: its snapshots and tracks frames, kept out of memory and out of the checkpoint.

Rank 0 appends each frame (a dict of arrays with a float `time`) as it is taken. Frames stay in memory up to
`buffer_bytes` (so a short run never touches the disk for them); beyond that, and at every checkpoint, the
pending frames are appended to the spool file `<out>.ckpt.snaps` beside the checkpoint. A checkpoint records
`mark()` = (token, bytes, snapshot frames, tracks frames): the valid prefix of the file. A resume checks the
file against the mark (`Spool.resume`, InputError if missing, shorter, of another run or damaged), drops what a
killed run appended after it and appends from there.

File layout: records, each a 4-byte tag and a .npy array (numpy.lib.format) of one structured element with
the fields of the frame, `time` first: one HEAD record (field `token`, 16 hex digits that tie the file to its
checkpoints), then SNAP (snapshot) and TRAK (tracks) records in the order taken. The file is a journal,
appended without fsync: a killed writer leaves at worst a partial last record after the checkpoint's mark."""
import os
from pathlib import Path

import numpy as np
from numpy.lib import format as npy

from .errors import OutputError

SUFFIX = ".ckpt.snaps"
BUFFER_BYTES = 32 * 2 ** 20  # frames held in memory before they go to the file
TAGS = {"snapshot": b"SNAP", "tracks": b"TRAK"}
HEAD = b"HEAD"
VERSION = (1, 0)


class SpoolMismatch(ValueError):
    """The spool file does not hold what the checkpoint recorded (the message says how)."""


def _record(frame, dtypes):
    """One structured element holding the frame's arrays (time first); `dtypes` shares equal dtypes between
    records (a structured dtype costs kilobytes)."""
    keys = ["time"] + [k for k in frame if k != "time"]
    arrays = {k: np.asarray(frame[k]) for k in keys}
    dtype = np.dtype([(k, a.dtype, a.shape) for k, a in arrays.items()])
    rec = np.empty((), dtypes.setdefault(dtype, dtype))
    for k, a in arrays.items():
        rec[k] = a
    return rec


def _frame(rec):
    """The frame dict of a structured element (views into it; `time` a float)."""
    d = {k: rec[k] for k in rec.dtype.names}
    d["time"] = float(d["time"])
    return d


def _nbytes(frame):
    return sum(np.asarray(v).nbytes for v in frame.values())


def _read_header(f):
    """(dtype, offset of the data) of the .npy array at the file position."""
    version = npy.read_magic(f)
    read = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
    shape, fortran, dtype = read(f)
    if shape != () or fortran:
        raise SpoolMismatch("a record is not one structured element")
    return dtype, f.tell()


class Spool:
    """The frames of one run on rank 0 (see the module docstring). `frames(kind)` reads them back one at a
    time."""

    def __init__(self, path, buffer_bytes=None, token=None, on_create=None):
        self.path = Path(path)
        self.on_create = on_create  # called just before the file is created (the runner drops a stale checkpoint)
        self.buffer_bytes = BUFFER_BYTES if buffer_bytes is None else buffer_bytes
        self.token = token or os.urandom(8).hex()
        self.index = {kind: [] for kind in TAGS}  # per frame: (time, in memory: the dict | in the file: (offset, dtype))
        self._pending = []  # (kind, position in its index) not yet in the file
        self._pending_bytes = 0
        self._file = None  # the append handle once the file exists
        self._size = 0  # bytes in the file
        self._dtypes = {}  # one object per distinct record dtype

    # ------------------------------------------------------------------ writing
    def append(self, kind, frame):
        """Take a frame; past the memory budget the pending frames go to the file (OutputError if that fails)."""
        self.index[kind].append((float(frame["time"]), frame))
        self._pending.append((kind, len(self.index[kind]) - 1))
        self._pending_bytes += _nbytes(frame)
        if self._pending_bytes > self.buffer_bytes:
            self.flush()

    def flush(self):
        """Append every pending frame to the file (created on the first call) and push it to the OS: after this
        the file holds every frame taken, as mark() records. OutputError (exit 3) if it cannot be written."""
        try:
            if self._file is None:
                self._create()
            for kind, i in self._pending:
                t, frame = self.index[kind][i]
                self.index[kind][i] = (t, self._write(TAGS[kind], _record(frame, self._dtypes)))
            self._file.flush()
        except OSError as e:
            raise OutputError(self.path, e.strerror or str(e)) from None
        self._pending, self._pending_bytes = [], 0

    def _create(self):
        if self.on_create is not None:
            self.on_create()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        self._size = 0
        head = np.zeros((), [("token", "S16")])
        head["token"] = self.token.encode()
        self._write(HEAD, head)

    def _write(self, tag, rec):
        """Append one record; returns where its element is (offset, dtype)."""
        self._file.write(tag)
        npy.write_array(self._file, rec, version=VERSION, allow_pickle=False)
        end = self._file.tell()
        offset = end - rec.dtype.itemsize
        self._size = end
        return offset, rec.dtype

    def mark(self):
        """What a checkpoint records (after flush()): the token, the file's valid bytes and the frame counts."""
        return self.token, self._size, len(self.index["snapshot"]), len(self.index["tracks"])

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None

    def remove(self):
        self.close()
        self.path.unlink(missing_ok=True)

    # ------------------------------------------------------------------ resuming
    @classmethod
    def resume(cls, path, token, size, n_snapshots, n_tracks, buffer_bytes=None):
        """The spool of a checkpoint, read (not changed) up to its mark; SpoolMismatch says what does not fit.
        open_for_append() then drops what follows the mark."""
        sp = cls(path, buffer_bytes, token)
        path = Path(path)
        if not path.exists():
            raise SpoolMismatch(f"its frame spool {path} is missing")
        have = path.stat().st_size
        if have < size:
            raise SpoolMismatch(f"its frame spool {path} holds {have} bytes, fewer than the {size} it recorded")
        kinds = {tag: kind for kind, tag in TAGS.items()}
        with open(path, "rb") as f:
            try:
                if f.read(4) != HEAD:
                    raise SpoolMismatch(f"{path} is not a frame spool")
                dtype, at = _read_header(f)
                found = np.frombuffer(f.read(dtype.itemsize), dtype)[0]["token"].decode()
                if found != token:
                    raise SpoolMismatch(f"its frame spool {path} belongs to another run (token {found}, the "
                                        f"checkpoint's {token})")
                pos = at + dtype.itemsize
                while pos < size:
                    tag = f.read(4)
                    if tag not in kinds:
                        raise SpoolMismatch(f"its frame spool {path} is damaged at byte {pos}")
                    dtype, at = _read_header(f)
                    pos = at + dtype.itemsize
                    if pos > size or not dtype.names or dtype.names[0] != "time" or dtype["time"] != np.float64:
                        raise SpoolMismatch(f"its frame spool {path} is damaged at byte {at}")
                    t = float(np.frombuffer(f.read(8), dtype["time"])[0])
                    sp.index[kinds[tag]].append((t, (at, sp._dtypes.setdefault(dtype, dtype))))
                    f.seek(pos)
            except (ValueError, IndexError, KeyError) as e:
                if isinstance(e, SpoolMismatch):
                    raise
                raise SpoolMismatch(f"its frame spool {path} is damaged ({e})") from None
        counts = (len(sp.index["snapshot"]), len(sp.index["tracks"]))
        if pos != size or counts != (n_snapshots, n_tracks):
            raise SpoolMismatch(f"its frame spool {path} holds {counts[0]} snapshots and {counts[1]} tracks frames "
                                f"in {pos} bytes, the checkpoint recorded {n_snapshots} and {n_tracks} in {size}")
        sp._size = size
        return sp

    def open_for_append(self):
        """After resume(): cut the file at the checkpoint's mark and append from there (OutputError)."""
        try:
            self._file = open(self.path, "r+b")
            self._file.truncate(self._size)
            self._file.seek(self._size)
        except OSError as e:
            raise OutputError(self.path, e.strerror or str(e), exit_code=2) from None

    # ------------------------------------------------------------------ reading
    def frames(self, kind, until=None, before=None):
        """The frames of `kind` (taken at t <= until / t < before when given), a sequence read one at a time."""
        entries = [e for e in self.index[kind] if (until is None or e[0] <= until + 1e-12)
                   and (before is None or e[0] < before)]
        return Frames(entries, self._load)

    def _load(self, entry):
        where = entry[1]
        if isinstance(where, dict):
            return where
        offset, dtype = where
        if self._file is not None:
            self._file.flush()
        with open(self.path, "rb") as f:
            f.seek(offset)
            return _frame(np.frombuffer(f.read(dtype.itemsize), dtype)[0])


class Frames:
    """A sequence of frames loaded on access (len, [i], iteration)."""

    def __init__(self, entries, load):
        self._entries = list(entries)
        self._load = load

    def __len__(self):
        return len(self._entries)

    def __getitem__(self, i):
        return self._load(self._entries[i])

    def __iter__(self):
        return (self._load(e) for e in self._entries)

    def then(self, *frames):
        """These frames followed by `frames` (dicts)."""
        return Frames(self._entries + [(float(f["time"]), f) for f in frames], self._load)
