"""Frequency and VRI sensitivities against central finite differences of reloaded or rebuilt robots.

References: the robot reloaded from its spec / URDF with one number changed (tests/_perturbed.py)
or rebuilt with ``build_robot`` (builder parameters), assembled at the same pose, its
frequencies and VRI computed again. Tolerances:

- frequency derivatives w.r.t. stiffness and mass (analytic): central difference with relative
  step 1e-6, agreement 1e-5 of the row's largest derivative;
- within the Tricept's repeated eigenspaces at home: the one-sided derivative against a forward
  difference (step 1e-6), 1e-4 relative;
- VRI (central differences in the code through the linear matrices, relative step 1e-6):
  against the test's central difference through reloaded robots (same step), 1e-4 of the row's
  largest derivative;
- builder parameters (central differences in the code, step 1e-4): against a central
  difference with step 1e-3 written here, 1e-3 relative.
"""

from __future__ import annotations

import numpy as np
import pytest
from _helpers import ROBOT_NAMES
from _perturbed import perturbed_model, target

import spm_vib
from spm_vib.description.builder import build_robot
from spm_vib.vibration.sensitivity import sensitivity

KINDS = ("overall", "ideal", "compliant")


def _frequencies(name, where, kind, **change):
    return perturbed_model(name, where, **change).structural(kind).modes().frequencies_hz


def _vri(name, where, kind, **change):
    return np.array(list(perturbed_model(name, where, **change).structural(kind).vri().values()))


def _central(fn, name, where, kind, value, eps, **change):
    return (fn(name, where, kind, factor=1 + eps, **change) - fn(name, where, kind, factor=1 - eps, **change)) / (2 * eps * value)


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_frequency_derivatives_equal_central_differences(name, kind):
    result = sensitivity(perturbed_model(name, "workspace"), model=kind)
    assert not result.repeated
    for p, row in zip(result.parameters, result.d_frequency_hz):
        what = p.name.split(":", 1)[1]
        if p.kind == "stiffness":
            expected = _central(_frequencies, name, "workspace", kind, p.value, 1e-6, wrench=what)
        elif p.kind == "mass":
            expected = _central(_frequencies, name, "workspace", kind, p.value, 1e-6, body=what)
        else:  # damping: the undamped frequencies do not move
            expected = _central(_frequencies, name, "workspace", kind, p.value, 1e-6, wrench=what, field="damping")
            assert np.all(row == 0.0) and np.max(np.abs(expected)) < 1e-9
            continue
        np.testing.assert_allclose(row, expected, rtol=0, atol=1e-5 * max(np.max(np.abs(expected)), 1e-12), err_msg=p.name)


@pytest.mark.slow
@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_vri_derivatives_equal_central_differences(name):
    result = sensitivity(perturbed_model(name, "workspace"), model="overall")
    for p, row in zip(result.parameters, result.d_vri):
        what = p.name.split(":", 1)[1]
        change = {"wrench": what} if p.kind == "stiffness" else {"wrench": what, "field": "damping"} if p.kind == "damping" else {"body": what}
        expected = _central(_vri, name, "workspace", "overall", p.value, 1e-6, **change)
        np.testing.assert_allclose(row, expected, rtol=0, atol=1e-4 * max(np.max(np.abs(expected)), 1e-9), err_msg=p.name)


def test_repeated_frequencies_get_the_one_sided_derivatives():
    """Tricept at home: modes 1-2 and 5-6 repeated. A forward difference splits each pair; the
    sorted perturbed frequencies move by the eigenvalues of the projected derivative matrix."""
    model = perturbed_model("tricept", "home")
    result = sensitivity(model, model="overall")
    assert result.repeated == ((0, 1), (4, 5))
    base = _frequencies("tricept", "home", "overall")
    for p, row in zip(result.parameters, result.d_frequency_hz):
        if p.kind not in ("stiffness", "mass"):
            continue
        what = p.name.split(":", 1)[1]
        change = {"wrench": what} if p.kind == "stiffness" else {"body": what}
        forward = (_frequencies("tricept", "home", "overall", factor=1 + 1e-6, **change) - base) / (1e-6 * p.value)
        np.testing.assert_allclose(row, forward, rtol=0, atol=1e-4 * max(np.max(np.abs(forward)), 1e-12), err_msg=p.name)
    assert "stiffness:leg4_force_u2" in result.splits
    assert np.all(np.isnan(result.d_vri[result.row("stiffness:leg4_force_u2")]))
    assert np.all(np.isfinite(result.d_vri[result.row("mass:platform")]))  # keeps the symmetry


@pytest.mark.slow
def test_builder_parameter_derivatives_equal_a_wider_central_difference():
    model = spm_vib.vibration_model(spm_vib.load_robot("tricept"))
    result = sensitivity(model, model="overall", builder="tricept", builder_parameters=["platform_radius", "platform.mass"])

    def evaluate(**overrides):
        built = build_robot("tricept", **overrides)
        rebuilt = spm_vib.vibration_model(spm_vib.load_description(built.urdf_xml, built.spec, source="test"), target("tricept", "home"))
        return rebuilt.modes().frequencies_hz, np.array(list(rebuilt.vri().values()))

    r, h = 0.128, 1e-3 * 0.128
    (f_plus, v_plus), (f_minus, v_minus) = evaluate(platform_radius=r + h), evaluate(platform_radius=r - h)
    row = result.row("builder:platform_radius")
    np.testing.assert_allclose(result.d_frequency_hz[row], (f_plus - f_minus) / (2 * h), rtol=1e-3)
    np.testing.assert_allclose(result.d_vri[row], (v_plus - v_minus) / (2 * h), rtol=1e-3)
    platform = {"mass": 4.19, "radius": 0.128, "thickness": 0.02, "com": [0, 0, 0]}
    m, h = 4.19, 1e-3 * 4.19
    (f_plus, _), (f_minus, _) = evaluate(platform={**platform, "mass": m + h}), evaluate(platform={**platform, "mass": m - h})
    np.testing.assert_allclose(result.d_frequency_hz[result.row("builder:platform.mass")], (f_plus - f_minus) / (2 * h), rtol=1e-3, atol=1e-9)
