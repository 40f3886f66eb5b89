import warnings

import pytest


@pytest.fixture(autouse=True)
def _no_unclosed_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        yield
