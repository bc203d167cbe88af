"""The primitive library (paper Sec. IV-A, Table "Extrinsic manipulation primitives").

Each primitive lives in its own file and declares a `Primitive`: its contact configuration σ
(object-environment requirements σ^x, robot-object requirement σ^q), a factory of its policy π_σ
(`policy.Policy`) and its default tolerances. `REGISTRY` holds the built-ins and the primitives of
installed plugins: a distribution that declares, in the Python entry-point group
`extretarget.primitives`, an entry point named after the primitive and pointing at its `Primitive`
(see examples/place_primitive). A plugin's σ is all retarget_x and retarget_q need.
"""

from __future__ import annotations

from collections.abc import Iterator, MutableMapping
from dataclasses import replace
from importlib.metadata import entry_points

from ..formats.models import PLUGIN_GROUP, UnknownPrimitive, unknown_primitive_message
from .base import Primitive
from .grasp import GRASP
from .pivot import PIVOT
from .pull import PULL
from .push import PUSH, PUSH_KINDS

BUILT_IN: dict[str, Primitive] = {p.name: p for p in (PUSH, PULL, PIVOT, GRASP)}


class PluginError(ValueError):
    """An installed plugin's entry point does not load, or does not give a usable Primitive (a
    ValueError: the commands report it in one line, as bad input)."""


class Registry(MutableMapping[str, Primitive]):
    """The built-in primitives, then those of the plugins installed (loaded on first use); a
    primitive may also be registered from Python (`REGISTRY[p.name] = p`)."""

    def __init__(self, built_in: dict[str, Primitive]):
        self._built_in, self._all = built_in, None

    def _load(self) -> dict[str, Primitive]:
        if self._all is None:
            found = dict(self._built_in)
            for ep in entry_points(group=PLUGIN_GROUP):
                if ep.name in found:
                    continue            # a built-in is never replaced by a plugin of its name
                where = f"entry point '{ep.name}' of {ep.dist.name if ep.dist else 'an unknown distribution'}"
                try:
                    prim = ep.load()
                except Exception as e:  # a broken plugin names itself instead of a traceback
                    raise PluginError(f"{where} ({ep.value}) does not load: {e}") from e
                if not isinstance(prim, Primitive) or prim.name != ep.name:
                    raise PluginError(f"{where} ({ep.value}) is not a Primitive named '{ep.name}'")
                found[ep.name] = replace(prim, source=ep.dist.name if ep.dist else "plugin")
            self._all = found
        return self._all

    def __getitem__(self, name: str) -> Primitive:
        prims = self._load()
        if name not in prims:
            raise UnknownPrimitive(unknown_primitive_message(name))
        return prims[name]

    def __setitem__(self, name: str, prim: Primitive) -> None:
        if prim.name != name:
            raise ValueError(f"primitive {prim.name!r} registered as {name!r}")
        self._load()[name] = prim

    def __delitem__(self, name: str) -> None:
        del self._load()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._load())

    def __len__(self) -> int:
        return len(self._load())


REGISTRY = Registry(BUILT_IN)


__all__ = ["Primitive", "REGISTRY", "BUILT_IN", "PluginError", "PUSH_KINDS"]
