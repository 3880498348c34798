"""The native module (Rust, PyO3): JSON in, JSON out. Use the functions of `snapcap`."""

from typing import List, Optional, Tuple

class CaseError(ValueError):
    """Bad input; `field` is the offending dotted case key, when the message names one."""

    field: Optional[str]

class SolveError(RuntimeError):
    """A failed solve; `result` is the record of what was computed (set by `snapcap`)."""

    result: dict

Overrides = List[Tuple[str, str]]

def case(
    case_file: Optional[str] = None,
    case_table: Optional[str] = None,
    overrides: Overrides = ...,
) -> str: ...
def solve(
    model: str,
    case_file: Optional[str] = None,
    case_table: Optional[str] = None,
    overrides: Overrides = ...,
    path: bool = False,
    modes: Optional[int] = None,
    error_estimates: bool = True,
    vtk: Optional[str] = None,
    stop_at_fold: bool = False,
) -> Tuple[str, Optional[str], Optional[str]]: ...
def compare(
    case_file: Optional[str] = None,
    case_table: Optional[str] = None,
    overrides: Overrides = ...,
    modes: Optional[int] = None,
    error_estimates: bool = True,
    stop_at_fold: bool = False,
) -> Tuple[str, Optional[str]]: ...
def sweep(
    out: str,
    sweep_file: Optional[str] = None,
    sweep_table: Optional[str] = None,
    resume: bool = False,
    jobs: Optional[int] = None,
) -> Tuple[str, List[str]]: ...
def optimize(
    case_file: Optional[str] = None,
    case_table: Optional[str] = None,
    overrides: Overrides = ...,
    model: str = "shell",
    tolerance: float = 0.0,
    precision: float = 1e-3,
    min_fraction: float = 0.2,
) -> str: ...
