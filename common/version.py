"""The one version string of the ``lucy`` distribution."""

__all__ = ("__version__",)

__version__ = "0.1.0"
