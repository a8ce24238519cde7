"""qs_analysis.fmt.mean_std on qs-eval's summary statistics ({mean, std, n}, std the population
one): known answers, one value, none."""
import math

from qs_analysis.fmt import mean_std


def test_mean_and_std_at_the_digits_asked():
    # [2, 4]: mean 3, population std 1 (as qs-eval computes it, actor/eval/episode_record.cpp).
    assert mean_std({"mean": 3.0, "std": 1.0, "n": 2}, 1) == "3.0 ± 1.0"
    assert mean_std({"mean": 0.0192, "std": 0.06349, "n": 200}, 4, "episode") == "0.0192 ± 0.0635"


def test_one_value_has_no_spread_to_show():
    assert mean_std({"mean": 216.0, "std": 0.0, "n": 1}, 1) == "216.0 (1 success)"
    assert mean_std({"mean": 0.5, "std": 0.0, "n": 1}, 4, "episode") == "0.5000 (1 episode)"


def test_no_values():
    assert mean_std({"mean": None, "std": None, "n": 0}, 1) == "—"  # qs-eval writes null for no values
    assert mean_std({"mean": math.nan, "std": math.nan, "n": 0}, 1) == "—"
    assert mean_std(None, 1) == "—"
    assert mean_std({}, 1) == "—"
