# pre-commit hooks of this repository (https://pre-commit.com), for other repositories to use:
#
#   repos:
#     - repo: <this repository's URL>
#       rev: <a tag or commit>
#       hooks:
#         - id: playc-check
#           args: [-I, nao]        # optional: vocabularies, as `playc check -I`
#
# The hook runs `playc check` on the staged .play files (each checked as its own program);
# a commit is refused when one has an error (warnings too, with args: [--warnings-as-errors]).
- id: playc-check
  name: playc check
  description: Check Playful behavior scripts (.play) with the Playful static checker.
  entry: playc check
  language: python
  files: \.play$
  types: [file]
