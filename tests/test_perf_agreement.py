"""Alg. 3's count of differing queues is the same on the fast path for big groups."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sass_bt.negotiation import agreement


def _naive(own: tuple, received: tuple) -> int:
    return sum(1 for item in received if item != own)


queues = st.lists(st.integers(1, 4), min_size=1, max_size=5).map(tuple)
items = st.tuples(queues, st.integers(0, 2))


@settings(max_examples=200, deadline=None)
@given(own=items, received=st.lists(items, min_size=0, max_size=150), shared=st.booleans())
def test_agreement_counts_like_pairwise_comparison(
    own: tuple, received: list[tuple], shared: bool
) -> None:
    # Copies that are equal but not identical, and (``shared``) the very same objects.
    pool = [tuple(list(r)) for r in received]
    if shared:
        pool = [own if r == own else r for r in pool]
    got = tuple(pool)
    assert agreement(own, got) == _naive(own, got)
    # Asked again with equal copies (new identities), the answer does not change.
    again = tuple((tuple(q), p) for q, p in got)
    assert agreement((tuple(own[0]), own[1]), again) == _naive(own, again)


def test_agreement_with_unhashable_plans_falls_back() -> None:
    own = ((1, 2), [1])
    received = tuple(((1, 2), [1]) if k % 3 else ((2, 1), [1]) for k in range(100))
    assert agreement(own, received) == 34
