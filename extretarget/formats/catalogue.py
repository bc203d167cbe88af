"""The built-in object catalogue (the paper's 13 objects), shipped inside the package. Defined in
`models.py` beside `ObjectSpec` (scenes resolve catalogue names while they validate)."""

from .models import catalogue, catalogue_entry, objects_of_class

__all__ = ["catalogue", "catalogue_entry", "objects_of_class"]
