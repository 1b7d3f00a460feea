"""``python -m playful``: the ``playful`` command, for when its console script is not on PATH."""

from playful.cli.playful import console

console()
