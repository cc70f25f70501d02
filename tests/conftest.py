import pytest

from actuopt.config import load_config


@pytest.fixture(scope="session")
def seed_1dof():
    return load_config("seed-1dof")


@pytest.fixture(scope="session")
def seed_2dof():
    return load_config("seed-2dof")
