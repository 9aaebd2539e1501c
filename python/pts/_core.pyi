"""Type stubs of the Rust extension ``pts._core`` (kept honest by ``mypy.stubtest``)."""

from collections.abc import Mapping, Sequence
from typing import final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "rsst",
    "find_transitions",
    "encode",
    "encode_many",
    "encode_prefixes",
    "lcs_len",
    "lcs_len_str",
    "lcs_len_any",
    "lcs",
    "lcs_many",
    "lcs_matrix",
    "lcs_matrix_any",
    "similarity_pts",
    "select_reference",
    "mlcs",
    "dtw",
    "dtw_matrix",
    "euclidean_sum",
    "dtw_sum",
    "detect",
    "lcs_len_timed",
    "lcs_timed_matrix",
    "ChannelSpec",
    "RsstStream",
    "PtsStream",
    "__version__",
    "simd_path",
]

__version__: str

def simd_path() -> tuple[str, str, str | None]:
    """(path taken, the CPU's best path, the message for an invalid ``PTS_SIMD`` or None)."""

@final
class ChannelSpec:
    """A channel spec (the mapping of ``SensorSpec.core_options``) checked and converted once."""

    def __new__(cls, options: dict[str, object]) -> ChannelSpec: ...

def rsst(x: NDArray[np.float64], n_r: int, n_c: int, options: dict[str, object]) -> NDArray[np.float64]: ...
def find_transitions(y: NDArray[np.float64], *, w: int, threshold: float = 0.1) -> NDArray[np.int64]: ...
def encode(
    x: NDArray[np.float64], specs: Sequence[ChannelSpec | Mapping[str, object]], *, threads: int | None = 1
) -> tuple[NDArray[np.int64], NDArray[np.int64], list[NDArray[np.int64]], NDArray[np.float64]]: ...
def encode_many(
    xs: list[NDArray[np.float64]], specs: Sequence[ChannelSpec | Mapping[str, object]], *, threads: int | None = 1
) -> list[tuple[NDArray[np.int64], NDArray[np.int64], list[NDArray[np.int64]], NDArray[np.float64]]]: ...
def encode_prefixes(
    x: NDArray[np.float64], specs: Sequence[ChannelSpec | Mapping[str, object]], ends: list[int], *, threads: int | None = 1
) -> list[NDArray[np.int64]]: ...
def lcs_len(a: NDArray[np.int64], b: NDArray[np.int64]) -> int: ...
def lcs_len_str(a: str, b: str) -> int: ...
def lcs_len_any(a: object, b: object) -> int: ...
def lcs(a: NDArray[np.int64], b: NDArray[np.int64]) -> NDArray[np.int64]: ...
def lcs_many(a: NDArray[np.int64], seqs: list[NDArray[np.int64]]) -> NDArray[np.int64]: ...
def lcs_matrix(
    seqs_a: list[NDArray[np.int64]], seqs_b: list[NDArray[np.int64]], *, threads: int | None = None
) -> NDArray[np.int64]: ...
def lcs_matrix_any(
    seqs_a: list[object] | tuple[object, ...],
    seqs_b: list[object] | tuple[object, ...] | None = None,
    *,
    threads: int | None = None,
) -> NDArray[np.int64]: ...
def similarity_pts(reference: NDArray[np.int64], current: NDArray[np.int64]) -> float: ...
def mlcs(
    seqs: list[NDArray[np.int64]], *, max_front: int = 20000, max_seconds: float | None = None
) -> tuple[NDArray[np.int64], NDArray[np.int64], bool]: ...
def select_reference(seqs: list[NDArray[np.int64]]) -> tuple[int, NDArray[np.int64]]: ...
def dtw(a: object, b: object, *, window: object = None, metric: object) -> float: ...
def dtw_matrix(
    seqs_a: list[NDArray[np.float64]],
    seqs_b: list[NDArray[np.float64]] | None = None,
    *,
    window: int | None = None,
    metric: str = "euclidean",
    threads: int | None = None,
) -> NDArray[np.float64]: ...
def euclidean_sum(reference: NDArray[np.float64], current: NDArray[np.float64]) -> float: ...
def dtw_sum(
    reference: NDArray[np.float64],
    current: NDArray[np.float64],
    *,
    window: int | None = None,
    metric: str = "euclidean",
) -> float: ...

def detect(
    x: NDArray[np.float64], *, window: int = 8, columns: int | None = None, min_size: int | None = None, order: int = 1,
    beta: float = 1.5, products: bool = True, shrink: float = 0.05,
) -> tuple[NDArray[np.int64], list[NDArray[np.int64]], NDArray[np.float64]]: ...
def lcs_len_timed(
    a: NDArray[np.int64], ta: NDArray[np.float64], b: NDArray[np.int64], tb: NDArray[np.float64], tol: float
) -> int: ...
def lcs_timed_matrix(
    seqs_a: list[tuple[NDArray[np.int64], NDArray[np.float64]]],
    seqs_b: list[tuple[NDArray[np.int64], NDArray[np.float64]]],
    tol: float,
) -> NDArray[np.int64]: ...

@final
class RsstStream:
    def __new__(cls, n_r: int, n_c: int, options: dict[str, object]) -> RsstStream: ...
    def push(self, samples: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def finish(self) -> NDArray[np.float64]: ...
    @property
    def latency(self) -> int: ...
    @property
    def rsst_latency(self) -> int: ...
    def __len__(self) -> int: ...

@final
class PtsStream:
    def __new__(cls, specs: Sequence[ChannelSpec | Mapping[str, object]]) -> PtsStream: ...
    def push(self, frames: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]: ...
    def finish(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]: ...
    @property
    def n_channels(self) -> int: ...
