"""The committed paper reproduction report says what it should. That it agrees with the code
(built afresh, byte for byte) is checked once, by ``scripts/reproduce_paper.py --check`` run as
the README gives it (``tests/test_hygiene.py``): building it costs seconds."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_report_headlines() -> None:
    text = (ROOT / "docs" / "paper_reproduction.md").read_text()
    assert "| Eq. (1): m = 2^(n-1) folding patterns | n = 2..10 |" in text
    assert (
        "2, 4, 8, 16, 32, 64, 128, 256, 512; by the first-order proof, "
        "2^(n-1) for n = 2..20 | holds |" in text
    )
    assert "29×30; null space 1 folded" in text
    assert "F meets H at θ = 21.79°" in text
