"""The package version, read by ``pyproject.toml`` and by ``fecontact.__version__``."""

__version__ = "0.2.0.dev0"
