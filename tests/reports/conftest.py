"""Fixtures of the report tests; the synthetic data (known numbers) and its builders live in report_helpers.py
(imported here, so the fixtures and test_method_studies.py, which loads this file by path, keep their names)."""
import pytest

from report_helpers import (RES, SCALING_T, SCENES, STABILITY, TARGETS, TARGETS_SCALING, VARIANTS,  # noqa: F401
                            synthetic_anticlump, synthetic_budget, synthetic_centreline, synthetic_errors,
                            synthetic_ledger, synthetic_profiles, synthetic_scaling, synthetic_scaling_attrs,
                            write_synthetic_report)


def pytest_configure(config):
    config.addinivalue_line("markers", "browser: renders the report in headless Chromium")


@pytest.fixture
def targets():
    return dict(TARGETS)


@pytest.fixture
def errors():
    return synthetic_errors()


@pytest.fixture
def orders(errors):
    from analysis.validation_tables import fit_orders

    return fit_orders(errors)


@pytest.fixture
def details(errors):
    out = []
    for _, r in errors[errors["scene"].isin(["couette", "poiseuille"])].iterrows():
        out.append({"scene": r["scene"], "variant": r["variant"], "resolution": int(r["resolution"]),
                    "profile_errors": [[0.0225, r["error"] / 2], [0.045, r["error"]], [0.1125, r["error"] / 3]]})
    return out


@pytest.fixture
def profiles():
    return synthetic_profiles("couette")


@pytest.fixture
def centreline():
    return synthetic_centreline()


@pytest.fixture
def scaling_data():
    return synthetic_scaling()


@pytest.fixture
def stability_records():
    return [dict(r) for r in STABILITY]


@pytest.fixture(scope="session")
def synthetic_report(tmp_path_factory):
    return write_synthetic_report(tmp_path_factory.mktemp("report"))
