"""``playc lsp`` as a command: its help, its exit, and ``playc check`` staying lean."""

from __future__ import annotations

import subprocess
import sys

SERVER = [sys.executable, "-m", "playful.cli.playc", "lsp"]


def test_playc_check_never_imports_pygls(tmp_path):
    script = tmp_path / "ok.play"
    script.write_text("import console\nsay\n", "utf-8")
    code = ("import sys\nfrom click.testing import CliRunner\nfrom playful.cli.playc import main\n"
            f"r = CliRunner().invoke(main, ['check', {str(script)!r}])\n"
            "assert r.exit_code == 0, r.output\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('pygls', 'lsprotocol', 'cattrs'))\n"
            "print(bad)\nassert not bad\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr


def test_playc_lsp_help_and_exit_on_closed_stdin():
    result = subprocess.run(SERVER + ["--help"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "language server" in result.stdout
    result = subprocess.run(SERVER + ["--stdio"], input="", capture_output=True, text=True, timeout=60)
    assert result.returncode in (0, 1), result.stderr
    assert "Traceback" not in result.stderr
