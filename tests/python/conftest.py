# The rct module from the build tree (tests/python_test.sh sets PYTHONPATH, RCT_CLI and
# RCT_SOURCE_DIR); each test runs in a fresh empty directory, so that any file written shows.
import os

import pytest


@pytest.fixture(autouse=True)
def empty_cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    yield tmp_path


@pytest.fixture
def cli():
    return os.environ["RCT_CLI"]


@pytest.fixture
def source_dir():
    return os.environ["RCT_SOURCE_DIR"]
