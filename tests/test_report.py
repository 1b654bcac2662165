"""The committed paper reproduction report agrees with the code."""

from pathlib import Path

from origami_sim.paper.report import build_report

ROOT = Path(__file__).resolve().parent.parent


def test_report_is_current() -> None:
    committed = (ROOT / "docs" / "paper_reproduction.md").read_text()
    fresh = build_report()
    assert committed == fresh, "docs/paper_reproduction.md is stale: run scripts/reproduce_paper.py"


def test_report_headlines() -> None:
    text = (ROOT / "docs" / "paper_reproduction.md").read_text()
    assert "| Eq. (1): m = 2^(n-1) folding patterns | n = 2..10 |" in text
    assert (
        "2, 4, 8, 16, 32, 64, 128, 256, 512; by the first-order proof, "
        "2^(n-1) for n = 2..20 | holds |" in text
    )
    assert "29×30; null space 1 folded" in text
    assert "F meets H at θ = 21.79°" in text
