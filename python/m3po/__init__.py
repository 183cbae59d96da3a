"""m3po: the bounds, the exact verifier, the estimators and the environments of
Hiraoka et al., "Meta-Model-Based Meta-Policy Optimization", from Python (docs/python.md).

    m3po.bounds      discrepancy, choose_k (numpy-vectorised)
    m3po.verify      Instance, check, load, save
    m3po.estimators  model_error, ensemble_model_error, error_by_depth, policy_shift, fit_slope
    m3po.envs        names, make: the environments of `m3po env list`, Gymnasium's step API

All of it runs the project's C++ libraries; nothing is recomputed in Python.
"""

from m3po._m3po import __version__, bounds, envs, estimators, verify

__all__ = ["__version__", "bounds", "envs", "estimators", "verify"]
