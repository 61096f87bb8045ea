"""The command line, through main(argv) and once end to end."""

import subprocess
import sys
from pathlib import Path

from studytool import verify
from studytool.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_demo_prints_the_reference_case(capsys):
    assert main(["demo"]) == 0
    out = capsys.readouterr().out
    assert "Dc" in out and "1.102" in out  # the seed's Table 6 value beside ours
    assert "T_b = 0.5032" in out


def test_verify_passes_and_writes_markdown(tmp_path, capsys):
    target = tmp_path / "verification.md"
    assert main(["verify", "--markdown", str(target)]) == 0
    out = capsys.readouterr().out
    assert "0 failed" in out
    assert "| Table 6 | 48 | 48 |" in target.read_text(encoding="utf-8")


def test_shipped_verification_document_is_current():
    """docs/verification.md says what the code does now (regenerate with `studytool verify --markdown`)."""
    shipped = (ROOT / "docs" / "verification.md").read_text(encoding="utf-8")
    assert shipped == verify.to_markdown(verify.run_all())


def test_no_command_prints_help_and_fails(capsys):
    assert main([]) == 2
    assert "verify" in capsys.readouterr().out


def test_end_to_end_version():
    out = subprocess.run([sys.executable, "-m", "studytool.cli", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.startswith("studytool ")
