# The rct module from the build tree (tests/python_test.sh sets PYTHONPATH, RCT_CLI and
# RCT_SOURCE_DIR); each test runs in a fresh empty directory, so that any file written shows.
import os

import pytest

# Absolute, so that child processes and the notebook's kernel (run elsewhere) find the module.
os.environ["PYTHONPATH"] = os.pathsep.join(
    os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)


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
