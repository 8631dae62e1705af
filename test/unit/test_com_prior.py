"""The part-share COM prior (planning.com_prior): the fit, the estimate, the committed priors."""
from __future__ import annotations

import numpy as np
import pytest

from grasp_nodes.planning.com_prior import fit_priors, fit_share, load_com_priors, part_com


def _hammer_like(n_handle=3000, n_head=1000, seed=0):
    """A light 30 cm handle along x (centroid x = 0.15) and a heavy head beyond it (x 0.31-0.35)."""
    rng = np.random.default_rng(seed)
    handle = np.c_[rng.uniform(0.0, 0.30, n_handle), rng.uniform(-0.01, 0.01, n_handle), rng.uniform(0, 0.02, n_handle)]
    head = np.c_[rng.uniform(0.31, 0.35, n_head), rng.uniform(-0.05, 0.05, n_head), rng.uniform(0.03, 0.06, n_head)]
    return handle, head


def test_fit_share_recovers_the_mix_and_part_com_applies_it():
    handle, head = _hammer_like()
    cloud = np.vstack([handle, head])
    on = np.r_[np.ones(len(handle), bool), np.zeros(len(head), bool)]
    true_com = 0.2 * handle.mean(0) + 0.8 * head.mean(0)
    assert fit_share(cloud, on, true_com) == pytest.approx(0.2, abs=1e-6)
    est = part_com(cloud, handle, 0.2)
    assert np.allclose(est[:2], true_com[:2], atol=1e-6)
    assert est[2] == pytest.approx(0.5 * (cloud[:, 2].min() + cloud[:, 2].max()))
    # the footprint centroid is pulled towards the long handle; the prior is not
    assert np.linalg.norm(cloud[:, :2].mean(0) - true_com[:2]) > 0.05
    # no part point in the cloud (or every point the part's): the footprint centroid
    assert np.allclose(part_com(cloud, np.zeros((0, 3)), 0.2)[:2], cloud[:, :2].mean(0))
    assert np.allclose(part_com(handle, handle, 0.2)[:2], handle[:, :2].mean(0))


def test_committed_priors_are_what_the_fit_gives():
    committed = load_com_priors()
    fitted = fit_priors(categories=["hammer", "spatula", "pan"])
    assert committed["hammer"]["handle"] == pytest.approx(fitted["hammer"]["handle"]["share"], abs=1e-3)
    assert committed["spatula"]["handle"] == pytest.approx(fitted["spatula"]["handle"]["share"], abs=1e-3)
    # the hammer's weight is in its head: the handle carries about a tenth of the mix
    assert 0.05 < committed["hammer"]["handle"] < 0.2
    # a pan's footprint centroid is already within 5 mm of its COM: no prior is written
    assert "pan" not in fitted and "pan" not in committed
