"""The built-in object catalogue (the paper's 13 objects), shipped inside the package."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import yaml

from .models import ObjectSpec


@lru_cache(maxsize=1)
def catalogue() -> dict[str, ObjectSpec]:
    text = resources.files("extretarget").joinpath("data/objects.yaml").read_text()
    return {name: ObjectSpec(name=name, **entry) for name, entry in yaml.safe_load(text).items()}


def catalogue_entry(name: str) -> ObjectSpec:
    objects = catalogue()
    if name not in objects:
        raise ValueError(f"unknown catalogue object {name!r} (known: {', '.join(objects)})")
    return objects[name].model_copy()


def objects_of_class(object_class: str) -> list[str]:
    return [n for n, o in catalogue().items() if o.object_class == object_class]
