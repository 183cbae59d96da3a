"""eps_m, eps_m', eps_pi, the per-depth errors E_j and the slope from arrays of predicted Gaussians."""

from typing import Optional

import numpy as np
import numpy.typing as npt

class Summary:
    @property
    def n(self) -> int: ...
    @property
    def mean(self) -> float: ...
    @property
    def std_error(self) -> float: ...
    @property
    def quantile_level(self) -> float: ...
    @property
    def quantile(self) -> float: ...
    @property
    def quantile_lower(self) -> float: ...
    @property
    def quantile_upper(self) -> float: ...
    @property
    def max(self) -> float: ...

class ModelErrorEstimate:
    @property
    def nll(self) -> Summary: ...
    @property
    def tv(self) -> Summary: ...
    @property
    def tv_lower(self) -> Summary: ...
    @property
    def tv_upper(self) -> Summary: ...
    @property
    def mc_max_std_error(self) -> float: ...

class PolicyShiftEstimate:
    @property
    def kl(self) -> Summary: ...
    @property
    def tv(self) -> Summary: ...
    @property
    def tv_lower(self) -> Summary: ...
    @property
    def tv_upper(self) -> Summary: ...
    @property
    def mc_max_std_error(self) -> float: ...

class SlopeFit:
    @property
    def n(self) -> int: ...
    @property
    def slope(self) -> float: ...
    @property
    def slope_std_error(self) -> float: ...
    @property
    def intercept(self) -> float: ...
    @property
    def intercept_std_error(self) -> float: ...
    @property
    def residual_std(self) -> float: ...
    @property
    def r_squared(self) -> float: ...

class ModelErrorSettings:
    def __init__(
        self,
        *,
        resolution: float = 0.1,
        resolution_per_dim: Optional[npt.ArrayLike] = None,
        mc_samples: int = 64,
        quantile: float = 0.95,
    ) -> None: ...
    @property
    def resolution(self) -> float: ...
    @property
    def resolution_per_dim(self) -> npt.NDArray[np.float64]: ...
    @property
    def mc_samples(self) -> int: ...
    @property
    def quantile(self) -> float: ...

class PolicyShiftSettings:
    def __init__(
        self, *, quantile: float = 0.95, mc_samples: int = 128, resolution: float = 0.0, action_cell: float = 0.0
    ) -> None: ...
    @property
    def quantile(self) -> float: ...
    @property
    def mc_samples(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def action_cell(self) -> float: ...

def model_error(
    mean: npt.ArrayLike,
    log_std: npt.ArrayLike,
    target: npt.ArrayLike,
    *,
    settings: ModelErrorSettings = ModelErrorSettings(),
    seed: int = 0,
) -> ModelErrorEstimate: ...
def ensemble_model_error(
    member_mean: npt.ArrayLike,
    member_log_std: npt.ArrayLike,
    target: npt.ArrayLike,
    *,
    settings: ModelErrorSettings = ModelErrorSettings(),
    seed: int = 0,
) -> ModelErrorEstimate: ...
def error_by_depth(
    mean: npt.ArrayLike,
    log_std: npt.ArrayLike,
    target: npt.ArrayLike,
    depth: npt.ArrayLike,
    k_max: int,
    *,
    settings: ModelErrorSettings = ModelErrorSettings(),
    seed: int = 0,
) -> list[ModelErrorEstimate]: ...
def policy_shift(
    mean_pi: npt.ArrayLike,
    log_std_pi: npt.ArrayLike,
    mean_d: npt.ArrayLike,
    log_std_d: npt.ArrayLike,
    *,
    settings: PolicyShiftSettings = PolicyShiftSettings(),
    seed: int = 0,
) -> PolicyShiftEstimate: ...
def fit_slope(
    eps_pi: npt.ArrayLike,
    eps_m_prime: npt.ArrayLike,
    eps_m_prime_std_error: Optional[npt.ArrayLike] = None,
) -> SlopeFit: ...
