"""Fixtures of carepath's Python tests: the source tree, the CLI (for message and result comparisons), the homes.

CTest runs these with PYTHONPATH at the build's python/ folder and CAREPATH_SOURCE_DIR, CAREPATH_CLI set."""

import os
import pathlib

import pytest

import carepath

SOURCE = pathlib.Path(os.environ.get("CAREPATH_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE / "examples" / "environments"
YORK = SOURCE / "tests" / "data" / "york"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CAREPATH_CLI")
    if not path or not pathlib.Path(path).exists():
        pytest.skip("CAREPATH_CLI is not set to the carepath binary")
    return path


@pytest.fixture(scope="session")
def bungalow():
    return carepath.core.Environment.load(str(EXAMPLES / "bungalow.json"))


@pytest.fixture(scope="session")
def csi():
    return carepath.core.Environment.load(str(EXAMPLES / "csi_cobot.json"))
