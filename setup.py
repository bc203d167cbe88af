"""The package list, which pyproject.toml cannot state with a mapping: the code (extretarget*) plus
the repository's top-level scenes/, demos/ and policies/ mapped into extretarget.examples_data, so
they stay where they are in the checkout and ship inside the wheel (read via importlib.resources;
their file patterns are pyproject.toml's package-data)."""

from setuptools import find_packages, setup

DATA = ("scenes", "demos", "policies")

setup(
    packages=find_packages(include=["extretarget*"]) + [f"extretarget.examples_data.{d}" for d in DATA],
    package_dir={"": ".", **{f"extretarget.examples_data.{d}": d for d in DATA}},
)
