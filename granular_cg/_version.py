"""granflow's version, read without importlib.metadata (whose import costs 50 ms of a
command's start); tests/test_packaging.py checks it against pyproject.toml's."""

__version__ = "0.1.0"
