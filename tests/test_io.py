"""Heave CSV reading: every problem named with file, line and column; nothing silently wrong."""

import numpy as np
import pytest
from heavecomp import DataError, read_heave


def test_reads_columns_in_any_order_and_skips_comments(heave_csv):
    p = heave_csv("# a comment\nheave_m, time_s ,other\n0.1,0,x\n\n0.2,0.5,y\n0.3,1.0,z\n")
    t, h = read_heave(p)
    np.testing.assert_array_equal(t, [0.0, 0.5, 1.0])
    np.testing.assert_array_equal(h, [0.1, 0.2, 0.3])


@pytest.mark.parametrize(
    "text, message",
    [
        ("time_s,heave\n0,1\n1,2\n", "missing column heave_m (found: time_s, heave)"),
        ("t,h\n0,1\n", "missing columns time_s, heave_m"),
        ("time_s,heave_m\n0,0.1\n1,nan\n", "line 3: missing sample (heave_m is nan)"),
        ("time_s,heave_m\n0,0.1\n1,abc\n", "line 3: heave_m = 'abc' is not a number"),
        ("time_s,heave_m\n0,0.1\n1,0.2\n1,0.3\n", "line 4: time_s = 1.0 does not increase (previous 1.0)"),
        ("time_s,heave_m\n0,0.1\n", "needs at least 2 samples"),
        ("", "empty file"),
        ("time_s,heave_m\n0,0.1\n1\n", "line 3: no value for heave_m"),
    ],
)
def test_bad_files_are_named(heave_csv, text, message):
    with pytest.raises(DataError) as e:
        read_heave(heave_csv(text))
    assert message in str(e.value)


def test_missing_file():
    with pytest.raises(DataError, match="no such file"):
        read_heave("/nonexistent/heave.csv")


def test_missing_samples_and_gaps_are_errors_unless_interpolation_is_asked(heave_csv):
    flagged = heave_csv("time_s,heave_m,flag_primary\n0,0.1,1\n1,-999.99,9\n2,0.3,1\n3,0.2,1\n")
    with pytest.raises(DataError, match="line 3: missing sample"):
        read_heave(flagged)
    t, h = read_heave(flagged, gaps="interpolate")
    np.testing.assert_array_equal(t, [0, 2, 3])
    gap = heave_csv("time_s,heave_m\n0,0\n1,0\n2,0\n30,0\n31,0\n")
    with pytest.raises(DataError, match="line 5: gap of 28 s"):
        read_heave(gap)
    assert len(read_heave(gap, gaps="interpolate")[0]) == 5
