"""drake_smc.metrics on hand-checkable signals."""

import numpy as np
import pytest

from drake_smc import metrics


def test_windowed_averages_use_only_the_samples_from_t_start():
    t = np.linspace(0.0, 2.0, 201)
    e = np.where(t < 1.0, 5.0, 1.0)  # 5 until 1 s, then 1
    assert metrics.rmse(t, e, 1.0)[0] == pytest.approx(1.0)
    assert metrics.mean_abs(t, -e, 1.0)[0] == pytest.approx(1.0)
    # over the whole run the trapezoid sees the step between samples 0.99 and 1.0
    assert metrics.mean_abs(t, e)[0] == pytest.approx(3.0, abs=0.03)
    assert np.isnan(metrics.rmse(t, e, 2.0)[0])  # one sample left: no average
