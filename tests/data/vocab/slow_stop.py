"""A vocabulary whose ``stop()`` blocks: for the tests of a second signal at shutdown."""

from __future__ import annotations

import sys
import time

from playful import Leaf


class stubborn(Leaf):
    """Runs; told to stop, says so on stdout and then takes a minute to do it."""

    def stop(self) -> None:
        print("stopping", flush=True)
        sys.stdout.flush()
        time.sleep(60)
