"""The package version (one place: solver/__init__.py re-exports it; the core modules import it
from here, not from the package, so that no module imports the package that imports it)."""

__version__ = "0.8.0"
