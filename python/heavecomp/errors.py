"""Exceptions. Every heavecomp error derives from :class:`HeavecompError`; each kind of problem has its
own class, raised from Rust (configuration) or Python (files) alike."""

from heavecomp._core import ConfigError, DataError, HeavecompError

__all__ = ["HeavecompError", "ConfigError", "DataError"]
