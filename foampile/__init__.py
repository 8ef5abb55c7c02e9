"""foampile: a granular column collapse, from a scene in TOML to an OpenFOAM run and its answers.

The public API, in the order data flows: scene -> case -> run -> results.
"""

__version__ = "0.1.0"

from .config import ConfigError, Scene, load_scene, preset_names, scene_from_dict  # noqa: E402
from .errors import FoampileError  # noqa: E402

__all__ = [
    "__version__",
    "ConfigError",
    "FoampileError",
    "Scene",
    "load_scene",
    "preset_names",
    "scene_from_dict",
]
