"""Suite-wide setup. Under pytest-xdist every worker gets its own Numba cache directory (set
before anything imports numba): workers compiling the same kernel into one shared cache raced,
and a process loading a kernel another was writing died of a segfault (seen once in CI's 2
workers). Subprocesses a test starts inherit their worker's directory."""

import os
import tempfile

_worker = os.environ.get("PYTEST_XDIST_WORKER")
if _worker and "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(tempfile.gettempdir(), f"wingbeat-numba-cache-{_worker}")
