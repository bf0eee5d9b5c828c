"""The fits' compiled linear filter against scipy.signal.lfilter, double for double."""

from hypothesis import given, seed, settings, strategies as st
import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core.linear_filter import lfilter

COEFFICIENT = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)


@seed(20261221)
@settings(max_examples=300, deadline=None)
@given(st.lists(COEFFICIENT, min_size=1, max_size=6),
       st.lists(COEFFICIENT, min_size=1, max_size=5), st.floats(0.05, 3.0),
       st.sampled_from([1.0, -1.0]), st.integers(1, 300), st.integers(0, 2**32 - 1),
       st.booleans())
def test_the_filter_is_scipys_double_for_double(b, a_tail, a_scale, sign, samples, data_seed,
                                                with_state):
    a = np.r_[sign * a_scale, 0.3 * np.asarray(a_tail)]
    rng = np.random.default_rng(data_seed)
    x = rng.normal(size=samples)
    if with_state:
        zi = rng.normal(size=max(len(a), len(b)) - 1)
        expected, expected_state = scipy.signal.lfilter(b, a, x, zi=zi)
        got, state = lfilter(b, a, x, zi=zi)
        assert np.array_equal(state, expected_state, equal_nan=True)
    else:
        expected, got = scipy.signal.lfilter(b, a, x), lfilter(b, a, x)
    assert got.shape == expected.shape
    assert np.array_equal(got, expected, equal_nan=True)


def test_a_copy_without_the_extension_filters_with_scipy(monkeypatch):
    from pm_muscle_ident.core import linear_filter
    rng = np.random.default_rng(5)
    x, b, a, zi = rng.normal(size=400), [0.1, 0.2], [1.0, -0.9, 0.2], [0.3, -0.1]
    compiled = lfilter(b, a, x, zi=zi)
    monkeypatch.setattr(linear_filter, 'filter_rows', None)
    fallback = lfilter(b, a, x, zi=zi)
    assert all(np.array_equal(ours, theirs) for ours, theirs in zip(compiled, fallback))


def test_rows_are_filtered_each_on_its_own():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(3, 500))
    b, a = [0.0, 1.5e-5, 2e-6], [1.0, -1.7, 0.72]
    assert np.array_equal(lfilter(b, a, x), scipy.signal.lfilter(b, a, x))
    assert np.array_equal(lfilter(b, a, x)[1], lfilter(b, a, x[1]))


def test_no_samples_leave_the_state_as_it_was():
    # (scipy.signal.lfilter returns a zero state here.)
    y, state = lfilter([1.0, 0.2], [1.0, -0.5], np.zeros(0), zi=[0.25])
    assert y.size == 0 and state.tolist() == [0.25]


def test_the_input_and_the_state_are_left_unchanged():
    x, zi = np.arange(5.0), np.array([0.5])
    lfilter([1.0], [1.0, -0.5], x, zi=zi)
    assert np.array_equal(x, np.arange(5.0)) and zi[0] == 0.5


@pytest.mark.parametrize('b, a, x, zi, match', [
    ([], [1.0], [1.0], None, 'non-empty'),
    ([1.0], [0.0, 1.0], [1.0], None, 'a\\[0\\]'),
    ([1.0], [1.0, 0.5], np.zeros((2, 2, 2)), None, 'one signal'),
    ([1.0], [1.0, 0.5], [1.0, 2.0], [1.0, 2.0], 'shape'),
])
def test_bad_arguments_are_refused(b, a, x, zi, match):
    with pytest.raises(ValueError, match=match):
        lfilter(b, a, x, zi=zi)
