# examples/getting-started.ipynb runs top to bottom in a fresh kernel (nbclient), every cell
# without an error.
import os

import nbformat
from nbclient import NotebookClient


def test_the_getting_started_notebook_executes(source_dir, empty_cwd):
    path = os.path.join(source_dir, "examples", "getting-started.ipynb")
    nb = nbformat.read(path, as_version=4)
    # Committed with its outputs, so that it reads on a code host: every code cell was run.
    assert all(c.get("execution_count") for c in nb.cells if c.cell_type == "code")
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(empty_cwd)}}).execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert errors == []
