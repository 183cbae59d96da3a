from m3po import bounds as bounds, envs as envs, estimators as estimators, verify as verify

__version__: str
__all__: list[str]
