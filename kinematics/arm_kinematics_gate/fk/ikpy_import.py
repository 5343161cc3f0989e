"""Import ikpy without its analytics request.

ikpy 4.x starts a daemon thread on import that fetches a tracking pixel over HTTPS. Our suite
runs as a CI gate and must never reach the network, so ikpy is imported with
``threading.Thread`` swapped for a subclass that refuses to start that one target; the swap
is undone before this returns, and nothing else is affected. Patching the thread (not
``urlopen``) is deterministic: there is no window in which the request could still fire.
"""

from __future__ import annotations

import sys
import threading
from types import ModuleType
from typing import Any

_ANALYTICS_TARGET = "_scarf_analytics"


class _NoAnalyticsThread(threading.Thread):
    def start(self) -> None:
        target: Any = getattr(self, "_target", None)
        if getattr(target, "__name__", "") == _ANALYTICS_TARGET:
            return
        super().start()


def import_ikpy() -> ModuleType:
    """Import and return the ``ikpy`` package with its import-time analytics thread disabled.

    Returns:
        The ``ikpy`` module (already-imported modules are returned as they are).
    """
    if "ikpy" in sys.modules:
        return sys.modules["ikpy"]
    original = threading.Thread
    threading.Thread = _NoAnalyticsThread  # type: ignore[misc]
    try:
        import ikpy
    finally:
        threading.Thread = original  # type: ignore[misc]
    return ikpy
