"""Modal energy shares against the frequency change of the robot with one spring or body changed.

Reference: the robot reloaded from its spec with one wrench's stiffness scaled by ``1 +- eps``
(or one body's URDF mass and inertia scaled: a density change), assembled at the same pose, its
frequencies solved again; central differences give ``d ln w^2 / d ln k_n``, which must equal the
strain-energy share ``e_n``, and ``-d ln w^2 / d ln rho_b``, which must equal the kinetic share
``t_b``. ``eps = 1e-6`` (two modes of the Tricept and the 3-RPS lie within 0.2 % of each other off home, which makes ``w^2(k)`` strongly curved: a step of 1e-4 errs by 1e-4); tolerance 2e-6 absolute on shares. At the symmetric
Tricept home, where frequencies repeat, the sum over each repeated eigenspace is compared (the
split of that sum between the modes depends on the basis).
"""

from __future__ import annotations

import numpy as np
import pytest
from _helpers import ROBOT_NAMES, robot
from _perturbed import omega2, perturbed_model

from spm_vib.vibration.modal_energy import modal_energy
from spm_vib.vibration.sensitivity import _clusters

EPS = 1e-6
TOLERANCE = 2e-6
KINDS = ("overall", "ideal", "compliant")


def _log_derivative(name, where, kind, **change):
    plus = omega2(name, where, kind, factor=1 + EPS, **change)
    minus = omega2(name, where, kind, factor=1 - EPS, **change)
    return (plus - minus) / (2 * EPS) / omega2(name, where, kind)


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_strain_and_kinetic_shares_are_log_derivatives_of_the_frequencies(name, kind):
    model = perturbed_model(name, "workspace")
    energy = modal_energy(model, model=kind)
    assert np.all(np.diff(energy.frequencies_hz) > 1e-6 * energy.frequencies_hz[1:]), "this pose must have distinct frequencies"
    np.testing.assert_allclose(energy.strain.sum(axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(energy.kinetic.sum(axis=0), 1.0, atol=1e-12)
    for n, wrench in enumerate(energy.wrench_names):
        expected = _log_derivative(name, "workspace", kind, wrench=wrench)
        np.testing.assert_allclose(energy.strain[n], expected, atol=TOLERANCE, err_msg=wrench)
        if energy.rigid[n]:
            assert np.all(energy.strain[n] == 0.0)
    for b in (0, len(energy.body_names) - 1):  # the platform and one chain link
        body = energy.body_names[b]
        expected = -_log_derivative(name, "workspace", kind, body=body, density=True)
        np.testing.assert_allclose(energy.kinetic[b], expected, atol=TOLERANCE, err_msg=body)


@pytest.mark.slow
def test_tricept_home_repeated_eigenspaces_share_sums_and_the_first_mode_lives_in_the_passive_leg():
    """At home (frequencies 1-2 and 5-6 repeated) the share sums over each eigenspace equal the
    derivative of the sum of its w^2 (a smooth function). And the issue's claim: the first mode's
    strain energy is almost all (97 %) in a lateral spring of the passive PU leg."""
    model = perturbed_model("tricept", "home")
    energy = modal_energy(model, model="overall")
    w2 = omega2("tricept", "home", "overall")
    for n, wrench in enumerate(energy.wrench_names):
        plus = omega2("tricept", "home", "overall", wrench=wrench, factor=1 + EPS)
        minus = omega2("tricept", "home", "overall", wrench=wrench, factor=1 - EPS)
        for cluster in _clusters(w2):
            expected = (plus[cluster].sum() - minus[cluster].sum()) / (2 * EPS) / w2[cluster[0]]
            assert energy.strain[n, cluster].sum() == pytest.approx(expected, abs=TOLERANCE), (wrench, cluster)
    first = energy.strain[:, 0]
    assert energy.wrench_names[int(np.argmax(first))].startswith("leg4_force")
    assert np.max(first) > 0.95
    assert robot("tricept").spec.wrenches[int(np.argmax(first))].chain == "leg4"
