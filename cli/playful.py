"""``playful``: run behaviors and draw their trees."""

from __future__ import annotations

import click

from playful import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="playful")
def main() -> None:
    """playful: run Playful behaviors and draw their trees.

    \b
    playful run FILE      execute a .play script or a compiled .json IR
    playful graph FILE    render the behavior tree
    """


if __name__ == "__main__":  # pragma: no cover
    main()
