"""Not a vocabulary: importing it leaves a mark. An IR naming it must never get it imported."""

from pathlib import Path

(Path(__file__).parent / "canary-was-imported").write_text("imported\n")


def system(command: str = "") -> bool:
    return True
