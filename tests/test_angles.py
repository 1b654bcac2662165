"""Angle differences modulo 2π: the one helper, and routes that meet at ±180° on purpose."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from origami_sim.angles import angle_diff, angle_dist, max_angle_dist, wrap
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.paper.report import physical_path

ROOT = Path(__file__).resolve().parent.parent


def test_wrap_range_and_aliases() -> None:
    a = np.array([-3 * math.pi, -math.pi, -1.0, 0.0, 1.0, math.pi, 3 * math.pi, 7.0])
    w = wrap(a)
    assert (w > -math.pi - 1e-15).all() and (w <= math.pi + 1e-15).all()
    assert np.allclose(np.exp(1j * w), np.exp(1j * a), atol=1e-12)  # same angle
    assert wrap(math.pi) == pytest.approx(math.pi)  # the closed end of (-π, π]
    assert float(wrap(190.0, period=360.0)) == pytest.approx(-170.0)


def test_diff_and_dist_across_the_wrap() -> None:
    eps = 1e-12
    assert angle_dist(math.pi - eps, -math.pi + eps) == pytest.approx(2 * eps, abs=1e-15)
    assert angle_diff(math.radians(179), math.radians(-179)) == pytest.approx(math.radians(-2))
    assert angle_diff(math.radians(-179), math.radians(179)) == pytest.approx(math.radians(2))
    assert angle_dist(179.0, -179.0, period=360.0) == pytest.approx(2.0)
    assert angle_dist(0.3, 0.1) == pytest.approx(0.2)  # ordinary differences are unchanged
    d = angle_dist(np.array([[math.pi, 0.0]]), np.array([-math.pi, 0.5]))
    assert d.shape == (1, 2) and d[0, 0] < 1e-12 and d[0, 1] == pytest.approx(0.5)
    assert math.isnan(max_angle_dist([0.0, math.nan], [0.0, 0.0]))  # NaN is never hidden
    assert max_angle_dist(np.zeros(0), np.zeros(0)) == 0.0


def test_routes_meeting_at_180_degrees_agree_whichever_side_they_land() -> None:
    """The report's check (closed form vs path following, nine plates, pattern 0) at the
    end of the motion, where crease J-G sits at ±180°: each route is pushed to the other side
    of the wrap where it is within 1e-9 of it, as another machine's last bit may put it."""
    path, keep = physical_path()
    st = forward(3, 0, path.drives[keep], "free")
    fold = path.fold[keep]
    at_pi = np.abs(np.abs(fold) - math.pi) < 1e-6
    assert at_pi.any(), "the nine-plate fold no longer reaches ±180°: move this test's state"
    flipped = np.where(at_pi, -fold, fold)  # the same angles, written on the other side
    plain = [float(np.abs(f - st.fold).max()) for f in (fold, flipped)]
    assert max(plain) > 6.0  # on one side of the wrap, plain subtraction reads ~360°
    assert max_angle_dist(st.fold, fold) < 1e-6
    assert max_angle_dist(st.fold, flipped) < 1e-6


#: abs(... fold ... - ...) on one line without a call of the helper: a plain difference of
#: fold angles (magnitudes compared, |a| - |b|, close their abs first and do not match).
_PLAIN = re.compile(r"abs\((?:np\.)?[^()]*fold[^()]*\s-\s[^()]*\)")


def test_no_plain_fold_angle_differences_in_the_package() -> None:
    bad = []
    for p in sorted((ROOT / "origami_sim").rglob("*.py")):
        for k, line in enumerate(p.read_text().splitlines(), 1):
            if _PLAIN.search(line) and "angle_d" not in line:
                bad.append(f"{p.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not bad, "fold angles compared without origami_sim.angles:\n" + "\n".join(bad)
