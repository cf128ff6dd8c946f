"""Inputs that lie: byte-order marks, junk files, implausible clips, budgets, destinations."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.errors import MocapFormatError
from walkfit.mocap import read_amc, read_asf, read_bvh
from walkfit.mocap.motion import SNIFF_BYTES

BOM = "\ufeff".encode()


def _head_amc(cmu_dir, frames=4):
    amc = (cmu_dir / "08_01.amc").read_text().splitlines()
    return "\n".join(amc[: amc.index(str(frames + 1))]) + "\n"


@pytest.mark.parametrize("as_path", [False, True])
def test_a_byte_order_mark_is_read_in_a_bvh_file(cmu_dir, tmp_path, as_path):
    data = (cmu_dir / "07_12.bvh").read_bytes()
    source = tmp_path / "bom.bvh" if as_path else BOM + data
    if as_path:
        source.write_bytes(BOM + data)
    with_bom, plain = read_bvh(source, name="bom.bvh"), read_bvh(data, name="plain.bvh")
    assert with_bom.skeleton.names == plain.skeleton.names
    assert np.array_equal(with_bom.positions(), plain.positions())


def test_a_byte_order_mark_is_read_in_an_asf_file(cmu_dir):
    data = (cmu_dir / "08.asf").read_bytes()
    with_bom, plain = read_asf(BOM + data, name="bom.asf"), read_asf(data, name="plain.asf")
    assert with_bom.bones == plain.bones and np.array_equal(with_bom.vectors, plain.vectors)


@pytest.mark.parametrize("as_path", [False, True])
def test_a_byte_order_mark_is_read_in_an_amc_file(cmu_dir, tmp_path, as_path):
    asf = read_asf(cmu_dir / "08.asf")
    text = _head_amc(cmu_dir)
    source = tmp_path / "08_01.amc" if as_path else BOM + text.encode()
    if as_path:
        source.write_bytes(BOM + text.encode())
    with_bom, plain = read_amc(source, asf, name="bom.amc"), read_amc(text.encode(), asf)
    assert with_bom.n_frames == plain.n_frames == 4
    assert np.array_equal(with_bom.positions(), plain.positions())


def _junk(size, seed=0):
    import string

    alphabet = np.frombuffer(string.printable.encode(), dtype=np.uint8)
    return np.random.default_rng(seed).choice(alphabet, size).tobytes()


@pytest.mark.parametrize("reader,words", [
    (read_bvh, "expected 'HIERARCHY'"),
    (read_asf, "not an ASF file"),
    (lambda source: read_amc(source, read_asf(_TINY_ASF)), "not an AMC file"),
])
def test_junk_is_refused_after_reading_a_bounded_prefix(tmp_path, monkeypatch, reader, words):
    path = tmp_path / "junk"
    path.write_bytes(b"xyz " + _junk(200_000))
    read = []
    real_open = open

    class Counting:
        def __init__(self, handle):
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def read(self, n=-1):
            data = self.handle.read(n)
            read.append(len(data))
            return data

        def seek(self, k):
            self.handle.seek(k)

    def counting_open(file, mode="r", *args, **kwargs):
        handle = real_open(file, mode, *args, **kwargs)
        return Counting(handle) if str(file) == str(path) else handle

    monkeypatch.setattr("builtins.open", counting_open)
    with pytest.raises(MocapFormatError, match=words) as err:
        reader(path)
    assert str(path) in str(err.value)
    assert sum(read) <= SNIFF_BYTES


_TINY_ASF = """:units
  length 1
  angle deg
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    name shin
    direction 0 -1 0
    length 10
    axis 0 0 0 XYZ
    dof rx
  end
:hierarchy
  begin
    root shin
  end
"""
