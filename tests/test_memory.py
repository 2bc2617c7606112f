"""The huge-page switch around linework's big array passes restores numpy's setting."""

import numpy as np
import pytest

from linework.memory import _hugepage_switch, ordinary_pages


def _advice():
    return np._core.multiarray._get_madvise_hugepage()


@pytest.mark.skipif(_hugepage_switch() is None, reason="numpy without the huge-page switch")
@pytest.mark.parametrize("before", [True, False])
def test_ordinary_pages_turns_the_advice_off_and_restores_it(before):
    setter = _hugepage_switch()
    old = setter(before)
    try:
        with ordinary_pages():
            assert _advice() is False
        assert _advice() is before
        with pytest.raises(KeyError), ordinary_pages():
            raise KeyError("an error inside the block")
        assert _advice() is before
    finally:
        setter(old)


def _thp_disabled():
    from linework.memory import _PR_GET_THP_DISABLE, _prctl

    prctl = _prctl()
    return None if prctl is None else prctl(_PR_GET_THP_DISABLE, 0, 0, 0, 0)


@pytest.mark.skipif(_thp_disabled() is None, reason="no prctl here")
def test_ordinary_pages_disables_the_process_huge_pages_and_restores_them():
    before = _thp_disabled()
    with ordinary_pages():
        assert _thp_disabled() == 1
    assert _thp_disabled() == before


def test_building_a_view_map_leaves_the_advice_as_it_was():
    from linework.scene.load import load_scene
    from linework.viewmap.build import build_viewmap

    before = _advice()
    vm = build_viewmap(load_scene())
    assert vm.n_viewedges > 0 and _advice() is before
