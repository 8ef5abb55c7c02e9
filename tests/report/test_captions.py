"""The report's captions say what scene/laws.py holds: they are made from the laws, not restated."""

from __future__ import annotations

import dataclasses

import pytest

from foampile.report.figures import aspect_caption, aspect_laws
from foampile.scene import laws


@pytest.mark.parametrize("kind", ["plane", "slot", "axisymmetric"])
def test_the_aspect_ratio_caption_names_every_law_of_its_kind(kind: str) -> None:
    caption = aspect_caption(kind)
    drawn = [lw for group in aspect_laws(kind).values() for lw in group]
    assert sorted(lw.key for lw in drawn) == sorted(lw.key for lw in laws.laws_for(kind))
    for lw in drawn:
        assert lw.label in caption
        assert (lw.statement() if lw.prefactor is not None else f"slope {lw.exponent:.3g}") in caption


def test_a_law_changed_in_laws_py_changes_the_caption(monkeypatch: pytest.MonkeyPatch) -> None:
    before = aspect_caption("axisymmetric")
    changed = tuple(dataclasses.replace(lw, prefactor=1.3, published="") if lw.key == "lube2004_small_a" else lw
                    for lw in laws.LAWS)
    monkeypatch.setattr(laws, "LAWS", changed)
    after = aspect_caption("axisymmetric")
    assert "1.24 a" in before and "1.24 a" not in after
    assert "(r_inf - r_0)/r_0 = 1.3 a (+/- 20 %) for a <= 1.7" in after


def test_a_slot_is_compared_with_the_channel_laws() -> None:
    assert laws.law_kind("slot") == laws.law_kind("plane") == "plane"
    assert aspect_caption("slot") == aspect_caption("plane")
