"""Execute a notebook top to bottom in WORK_DIR with the python3 kernel of this interpreter and report its images
(run by crates/cli/tests/notebook.rs): python execute_notebook.py NOTEBOOK WORK_DIR. Any cell that raises fails it."""
import sys

import nbclient
import nbformat

nb = nbformat.read(sys.argv[1], as_version=4)
nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": sys.argv[2]}}).execute()
images = sum("image/png" in o.get("data", {}) for c in nb.cells for o in c.get("outputs", []))
code = sum(c.cell_type == "code" for c in nb.cells)
print(f"executed {code} code cells, {images} images")
