"""Keep numba's on-disk cache honest across edits of the physics sources.

numba's ``cache=True`` checks only the source file of the cached function itself, so a kernel whose
callee lives in another module (the integrator calls the muscle, valve and arm code) would keep running
stale machine code after that callee is edited. Before any kernel is compiled, this hashes every
source file of :mod:`pam_gym.sim` and, when the hash differs from the one stored beside the cache,
deletes the cached kernels so numba compiles them afresh.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

_SIM_DIR = Path(__file__).resolve().parent
_STAMP_NAME = "pam_gym_sources.sha256"


def sources_digest() -> str:
    """SHA-256 over the names and bytes of every ``*.py`` file of pam_gym.sim."""
    h = hashlib.sha256()
    for path in sorted(_SIM_DIR.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def drop_stale_numba_cache() -> None:
    """Delete pam_gym.sim's numba cache files when the sources changed since they were written."""
    cache_dir = _SIM_DIR / "__pycache__"
    stamp = cache_dir / _STAMP_NAME
    digest = sources_digest()
    try:
        if stamp.read_text() == digest:
            return
    except OSError:
        pass
    try:
        cache_dir.mkdir(exist_ok=True)
        for path in list(cache_dir.glob("*.nbi")) + list(cache_dir.glob("*.nbc")):
            path.unlink(missing_ok=True)
        stamp.write_text(digest)
    except OSError:
        return  # a read-only install: numba then keeps no cache there either
