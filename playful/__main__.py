"""``python -m playful``: the ``playful`` command, for when its console script is not on PATH."""

from playful.cli.playful import console

if __name__ == "__main__":  # importing the module (a walk of the package) runs nothing
    console()
