"""voxstore.synth: the CLI's procedural volumes as arrays."""
import os

import numpy as np
import pytest

import voxstore
from conftest import cli


@pytest.mark.parametrize("kind, dtype", [("rmi", "uint8"), ("sphere", "uint16"), ("marschner-lobb", "float32"),
                                         ("noise", "int16")])
def test_synth_gives_the_bytes_of_the_cli_raw_file(tmp, kind, dtype):
    out = os.path.join(tmp, "v.raw")
    cli("synth", "--kind", kind, "--dims", "9,7,5", "--type", dtype, "--seed", 4, "--timestep", 3, "--out", out)
    volume = voxstore.synth(kind, (9, 7, 5), dtype, seed=4, timestep=3)
    assert volume.shape == (5, 7, 9) and volume.dtype == np.dtype(dtype) and volume.flags.c_contiguous
    np.testing.assert_array_equal(volume, np.fromfile(out, dtype=np.dtype(dtype).newbyteorder("<")).reshape(5, 7, 9))
    assert kind in voxstore.synth_kinds


def test_bad_arguments_raise_the_cli_message(tmp):
    done = cli("synth", "--kind", "cube", "--dims", "9,7,5", "--out", os.path.join(tmp, "v.raw"), check=False)
    with pytest.raises(voxstore.InvalidArgumentError) as error:
        voxstore.synth("cube", (9, 7, 5))
    assert done.stderr.strip() == "voxstore synth: " + str(error.value)
    with pytest.raises(voxstore.InvalidArgumentError, match="at least 2"):
        voxstore.synth("sphere", (9, 1, 5))
    with pytest.raises(voxstore.InvalidArgumentError, match="expected uint8, uint16, int16 or float32"):
        voxstore.synth("sphere", (9, 7, 5), np.float64)
    with pytest.raises(voxstore.InvalidArgumentError, match=r"dims: expected \(x, y, z\)"):
        voxstore.synth("sphere", (9, 7))
