"""Arrays in a numpy ``.npz`` file, written with their data aligned and read by memory map.

:func:`numpy.savez` stores each array's bytes wherever its zip entry's headers end, so that an array
of float64 begins at an offset that is rarely a multiple of 8; numpy can map such bytes but not hand
them to BLAS, whose products on them run several times slower (measured: 13 s against 44 s for a
reduced run on a 10^6-unknown model), and reading them means copying them all (6.8 s for its 3.85 GB).
:class:`Writer` writes a plain ``.npz`` (stored, not compressed; :func:`numpy.load` reads it as any
other) whose every array begins at a multiple of :data:`ALIGN` bytes of the file: the ``.npy``
header inside the entry is padded with spaces, as the ``.npy`` format allows.  :func:`load` maps the
file once and returns each aligned array as a read-only view of the mapping, at no cost until its
pages are read; an entry that is not aligned or is compressed (a file from another writer) is read
into memory.

:func:`checksum` is the CRC-32 of an array's data: :meth:`Writer.add` returns it, so that a reader can
tell, with :func:`checksums` (on up to :data:`THREADS` threads), whether the arrays it maps are those
written.
"""

import mmap
import os
import struct
import zipfile
import zlib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

__all__ = ["Writer", "load", "checksum", "checksums", "ALIGN"]

#: Bytes to which every array's data is aligned in the file (a cache line; more than any type's alignment).
ALIGN = 64
#: Bytes of a zip entry's local header before its name and extra field (the zip format's fixed part).
LOCAL_HEADER = 30
#: Threads of :func:`checksums` (CRC-32 runs at about 2 GB/s a thread here).
THREADS = 2
#: Bytes hashed at once by :func:`checksum`.
CHUNK = 1 << 24


def _header(array, start):
    """The ``.npy`` header (format 1.0) of ``array`` padded with spaces so that its data, the header
    written at byte ``start`` of the file, begins at a multiple of :data:`ALIGN`."""
    described = repr({"descr": np.lib.format.dtype_to_descr(array.dtype), "fortran_order": False,
                      "shape": array.shape}).encode("latin1")
    fixed = len(np.lib.format.magic(1, 0)) + 2  # the magic string and the header's length (uint16)
    length = fixed + len(described) + 1  # the header ends with a newline
    length += -(start + length) % ALIGN
    return np.lib.format.magic(1, 0) + struct.pack("<H", length - fixed) + described \
        + b" " * (length - fixed - len(described) - 1) + b"\n"


class Writer:
    """An uncompressed ``.npz`` written an array at a time (:meth:`add`), each array's data at a multiple of
    :data:`ALIGN` bytes of the file; a context manager (the zip directory is written on leaving it).

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write (replaced).
    """

    def __init__(self, path):
        self._raw = open(path, "wb")
        self._archive = zipfile.ZipFile(self._raw, "w", zipfile.ZIP_STORED, allowZip64=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        try:
            self._archive.close()
        finally:
            self._raw.close()

    def add(self, name, value):
        """Write ``value`` (an array, or what :func:`numpy.asarray` makes one) as ``name``; returns
        :func:`checksum` of its data."""
        array = np.asarray(value, order="C")  # a 0-d array stays one (ascontiguousarray makes it 1-d)
        if array.dtype.hasobject:
            raise TypeError(f"{name}: an array of Python objects cannot be saved as plain data")
        info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
        with self._archive.open(info, "w", force_zip64=True) as entry:
            entry.write(_header(array, self._raw.tell()))  # written in order: tell() is where the entry's bytes go
            entry.write(_bytes(array))
        return checksum(array)


def _bytes(array):
    """The data of a C-contiguous array as a flat byte view."""
    return memoryview(array.reshape(-1)).cast("B") if array.size else b""


def checksum(array):
    """The CRC-32 of an array's data (C order), read in place a chunk at a time."""
    data, value = _bytes(np.asarray(array, order="C")), 0
    for at in range(0, len(data), CHUNK):
        value = zlib.crc32(data[at:at + CHUNK], value)
    return value


def checksums(arrays):
    """name -> :func:`checksum` of each of ``arrays`` (name -> array), on :data:`THREADS` threads, the
    largest first (``zlib.crc32`` releases the interpreter's lock)."""
    names = sorted(arrays, key=lambda name: -np.asarray(arrays[name]).nbytes)
    with ThreadPoolExecutor(max(1, min(THREADS, os.cpu_count() or 1))) as pool:
        return dict(zip(names, pool.map(lambda name: checksum(arrays[name]), names)))


def _entries(path):
    """``(name, zip info, start of the entry's bytes in the file)`` of each array of the ``.npz`` at ``path``."""
    with open(path, "rb") as f, zipfile.ZipFile(f) as archive:
        out = []
        for info in archive.infolist():
            f.seek(info.header_offset)
            fixed = f.read(LOCAL_HEADER)
            if len(fixed) < LOCAL_HEADER or fixed[:4] != b"PK\x03\x04":
                raise ValueError(f"entry {info.filename}: no local header at byte {info.header_offset}")
            names, extra = struct.unpack("<HH", fixed[26:30])
            out.append((info.filename.removesuffix(".npy"), info, info.header_offset + LOCAL_HEADER + names + extra))
    return out


def load(path):
    """name -> array of the ``.npz`` at ``path``: a read-only view of a memory map of the file for an aligned,
    uncompressed entry (:class:`Writer`'s), else the array read into memory (as :func:`numpy.load` does)."""
    entries = _entries(path)
    with open(path, "rb") as f:
        mapped = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        out = {}
        for name, info, start in entries:
            if info.compress_type != zipfile.ZIP_STORED:
                with zipfile.ZipFile(f) as archive, archive.open(info) as entry:
                    out[name] = np.lib.format.read_array(entry)
                continue
            f.seek(start)
            version = np.lib.format.read_magic(f)
            shape, fortran, dtype = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                                     else np.lib.format.read_array_header_2_0)(f)
            if dtype.hasobject:
                raise ValueError(f"entry {info.filename} holds Python objects, which are not read")
            offset, count = f.tell(), int(np.prod(shape, dtype=np.int64))
            array = np.frombuffer(mapped, dtype=dtype, count=count, offset=offset)
            if offset % ALIGN:  # another writer's: a copy, aligned
                array = array.copy()
            out[name] = array.reshape(shape, order="F" if fortran else "C")
    return out
