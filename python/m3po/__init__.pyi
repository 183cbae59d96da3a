from m3po import bounds as bounds, estimators as estimators, verify as verify

__version__: str
__all__: list[str]
