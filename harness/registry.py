"""Registries of the experiment's variant axes: construal methods, map complexities, motions.

Each axis is one :class:`clt_world.registry.Registry`: its entries in registration order, which is
the order the config's defaults, the command line's choices and the report's tables and bars list
them. The map complexities are the world's own registry (:mod:`clt_world.maps`), re-exported here;
this module imports nothing else of the harness, so any module may use it.

Code outside the package registers more entries in a plugin module that calls ``register`` when
it is imported. A config's ``plugins:`` lists such modules; :func:`load_plugins` imports them in
every process that reads the config or runs a trial (sweep workers and Ray actors included).
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Sequence

from clt_world.maps import MAPS
from clt_world.registry import NotRegistered, Registry

__all__ = ["CONSTRUAL_METHODS", "MAPS", "MOTIONS", "NotRegistered", "PluginError", "Registry", "load_plugins"]

log = logging.getLogger(__name__)


class PluginError(ImportError):
    """A plugin module that cannot be imported."""


_loaded: set[str] = set()


def load_plugins(modules: Sequence[str]) -> None:
    """Import each plugin module (once per process), so that its entries are registered."""
    for module in modules:
        if module in _loaded:
            continue
        try:
            importlib.import_module(module)
        except ImportError as exc:
            raise PluginError(f"plugin module {module!r} cannot be imported: {exc} (is it on PYTHONPATH "
                              "or installed, in every process that runs trials?)") from exc
        except Exception as exc:        # e.g. it registers a name another module registered
            raise PluginError(f"plugin module {module!r} failed as it was imported: {type(exc).__name__}: "
                              f"{exc}") from exc
        _loaded.add(module)
        log.debug("plugin %s imported", module)


#: The three axes. Their entry types live with what they vary: :class:`harness.construal.methods.
#: ConstrualMethod`, :class:`clt_world.maps.MapComplexity`, :class:`harness.agent.motion.MotionMode`.
CONSTRUAL_METHODS: Registry = Registry("construal method", home="harness.construal")
MOTIONS: Registry = Registry("motion", home="harness.agent.motion")
