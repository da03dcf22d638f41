"""docs/quickstart.ipynb runs from top to bottom in a fresh kernel of this
interpreter, and shows what it says it shows."""

from __future__ import annotations

import nbclient
import nbformat

from conftest import REPO


def test_the_quickstart_notebook_runs_and_compares_the_two_laws():
    path = REPO / "docs" / "quickstart.ipynb"
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(REPO)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "paper: converged at" in text and "mine: converged at" in text, text
    figures = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(figures) == 2, "the y1 plot and the comparison"
