"""flexdyn.io.npz: aligned .npz files read by memory map, against numpy's own reader and zlib.

* a file written by :class:`Writer` is a plain .npz: :func:`numpy.load` reads back every array (types,
  shapes, values, a 0-d string, an empty array), and every array's data begins at a multiple of ``ALIGN``
  of the file;
* :func:`load` gives the same arrays as read-only views of the file, their data aligned in memory;
* a file of :func:`numpy.savez` (unaligned) and a compressed one are read too, as copies;
* :func:`checksum` is ``zlib.crc32`` of the array's bytes (C order), :func:`checksums` the same on threads.
"""

import zlib

import numpy as np
import pytest

from flexdyn.io import npz

ARRAYS = {"x": np.random.default_rng(0).random((7, 3)), "i": np.arange(5, dtype=np.int32),
          "f": np.random.default_rng(1).random((100, 6)).astype(np.float32), "meta": np.array('{"a": 1}'),
          "empty": np.zeros((0, 3)), "scalar": np.float64(3.5), "fortran": np.asfortranarray(np.arange(12.0).reshape(3, 4))}


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b)


def test_written_file_is_a_plain_aligned_npz(tmp_path):
    path = tmp_path / "a.npz"
    with npz.Writer(path) as out:
        written = {name: out.add(name, value) for name, value in ARRAYS.items()}
    with np.load(path) as data:
        assert sorted(data.files) == sorted(ARRAYS)
        assert all(_same(data[name], value) for name, value in ARRAYS.items())
    raw = path.read_bytes()
    for name, value in ARRAYS.items():
        if value.size:  # its bytes in the file, at an aligned offset
            assert raw.find(np.ascontiguousarray(value).tobytes()) % npz.ALIGN == 0
        assert written[name] == zlib.crc32(np.ascontiguousarray(value).tobytes())


def test_load_maps_the_arrays_read_only(tmp_path):
    path = tmp_path / "a.npz"
    with npz.Writer(path) as out:
        for name, value in ARRAYS.items():
            out.add(name, value)
    read = npz.load(path)
    assert all(_same(read[name], value) for name, value in ARRAYS.items())
    for name, value in read.items():
        assert not value.flags.writeable
        assert value.size == 0 or value.ctypes.data % npz.ALIGN == 0
    with pytest.raises(ValueError, match="read-only"):
        read["x"][0, 0] = 1.0
    assert npz.checksums(read) == {name: zlib.crc32(np.ascontiguousarray(v).tobytes()) for name, v in ARRAYS.items()}


@pytest.mark.parametrize("save", [np.savez, np.savez_compressed])
def test_load_reads_other_writers_files(tmp_path, save):
    path = tmp_path / "b.npz"
    save(path, **ARRAYS)
    read = npz.load(path)
    assert all(_same(read[name], value) for name, value in ARRAYS.items())
    assert all(v.size == 0 or v.ctypes.data % v.dtype.alignment == 0 for v in read.values())


def test_objects_are_refused(tmp_path):
    with npz.Writer(tmp_path / "c.npz") as out, pytest.raises(TypeError, match="Python objects"):
        out.add("o", np.array([{}, []], dtype=object))
