"""The bond laws are pure scalar functions that compile as CUDA device functions (PTX only: no
GPU is needed, only numba.cuda's NVVM; skipped where that is missing)."""

import numba
import pytest

from granum.models.bond import beam_bond_update, breaks, parallel_bond_update

COMPUTE_CAPABILITY = (9, 0)  # H100; any supported one would do


def _nvvm_or_skip():
    cuda = pytest.importorskip("numba.cuda")

    def trivial(x):
        return x + 1.0

    try:
        cuda.compile_ptx(trivial, (numba.float64,), device=True, cc=COMPUTE_CAPABILITY)
    except Exception as error:  # no NVVM / CUDA toolkit on this machine
        pytest.skip(f"numba.cuda cannot compile here: {error}")
    return cuda


@pytest.mark.parametrize("law, arguments", [(parallel_bond_update, 25), (beam_bond_update, 27),
                                            (breaks, 4)])
def test_law_compiles_as_a_cuda_device_function(law, arguments):
    cuda = _nvvm_or_skip()
    ptx, result = cuda.compile_ptx(law.py_func, (numba.float64,) * arguments, device=True,
                                   cc=COMPUTE_CAPABILITY)
    assert ".func" in ptx
    expected = numba.int64 if law is breaks else numba.types.UniTuple(numba.float64, 13)
    assert result == expected
