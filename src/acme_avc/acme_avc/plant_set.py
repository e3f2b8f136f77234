"""The set of plants the damper's controllers are designed against and judged on.

One structural model is one guess. The set spans what a cell meets: the nose anywhere in the
workspace (the four X-Y corners at full Z, tilted 10 deg either way), every stiffness 10 % off the
thesis' Table 4-3, the stiffnesses the Appendix C tests give (``acme-stiffness-id``), the thesis'
guessed damping halved and tripled, and the damper's casing 20 % lighter or heavier than its
1.5 kg, plus the softest, least damped, heaviest combination. :func:`plant_set` returns them as
named :class:`~acme_avc.closed_loop.CoupledPlant` objects at one loop rate, the nominal one first.
"""
from dataclasses import replace
import math

import acme_kinematics as ak

from .actuator import H2W_NCM01_19_050_2I
from .closed_loop import CoupledPlant
from .structure import StructuralModel, StructureParams
from .structure import identification as idn

__all__ = ['PlantVariant', 'plant_variants', 'plant_set', 'appendix_c_params', 'DESIGN_SET']

#: Appendix C test set -> the StructureParams stiffness it measures.
_APPENDIX_C_FIELDS = {'suction_cups_shear': 'cup_planar_stiffness_n_m', 'suction_cups_normal': 'cup_normal_stiffness_n_m',
                      'x_axis_clamped': 'x_joint_stiffness_n_m', 'y_axis_clamped': 'y_joint_stiffness_n_m'}


class PlantVariant:
    """A named structural variant: pose, parameters and casing mass."""

    def __init__(self, name, q=None, params=None, casing_kg=H2W_NCM01_19_050_2I.casing_mass_kg):
        self.name, self.q, self.params, self.casing_kg = name, q, params or StructureParams(), casing_kg

    def structure(self):
        """The StructuralModel of the variant."""
        return StructuralModel(self.q, extra_nose_mass_kg=self.casing_kg, params=self.params)

    def plant(self, dt_s):
        """The CoupledPlant at the loop period."""
        return CoupledPlant(self.structure().state_space(), dt_s, H2W_NCM01_19_050_2I)


def appendix_c_params(base=None):
    """StructureParams with the stiffnesses identified from Appendix C where a test set gives one."""
    base = base or StructureParams()
    fits = idn.identify(idn.load_appendix_c())
    changes = {_APPENDIX_C_FIELDS[fit.test_set]: fit.pooled.stiffness_n_m for fit in fits
               if fit.test_set in _APPENDIX_C_FIELDS and math.isfinite(fit.pooled.stiffness_n_m)}
    return replace(base, **changes)


def _pose(x_m, y_m, d1_m=0.076, tilt_a_rad=0.0, tilt_b_rad=0.0):
    la, lb = ak.xy_to_motors(x_m, y_m)
    return [d1_m, la, lb, tilt_a_rad, tilt_b_rad]


def plant_variants():
    """Every variant of the set (see the module docstring), the nominal first."""
    limits = ak.JointLimits()
    tilt = limits.tilt_max_rad
    nominal = StructureParams()
    casing = H2W_NCM01_19_050_2I.casing_mass_kg
    variants = [PlantVariant('nominal')]
    for x_name, x in (('x0', limits.x_min_m), ('x1', limits.x_max_m)):
        for y_name, y in (('y0', limits.y_min_m), ('y1', limits.y_max_m)):
            variants.append(PlantVariant(f'corner {x_name}{y_name}', _pose(x, y)))
    centre = ak.JointLimits().centre_q()
    for axis, index in (('B', 3), ('A', 4)):  # theta4 is tilt B, theta5 tilt A (acme_common.joints)
        for sign in (-1.0, 1.0):
            q = list(centre)
            q[index] = sign * tilt
            variants.append(PlantVariant(f'tilt {axis} {sign * math.degrees(tilt):+.0f} deg', q))
    variants += [PlantVariant('stiffness -10 %', params=nominal.scaled(0.9)),
                 PlantVariant('stiffness +10 %', params=nominal.scaled(1.1)),
                 PlantVariant('Appendix C stiffness', params=appendix_c_params()),
                 PlantVariant('damping x0.5', params=nominal.scaled(damping_scale=0.5)),
                 PlantVariant('damping x3', params=nominal.scaled(damping_scale=3.0)),
                 PlantVariant('casing -20 %', casing_kg=0.8 * casing),
                 PlantVariant('casing +20 %', casing_kg=1.2 * casing),
                 PlantVariant('soft, light damping, heavy casing',
                              params=nominal.scaled(0.9, 0.5), casing_kg=1.2 * casing)]
    return variants


#: Names of the variants the velocity feedback's gain search is designed against (the rest only judge
#: it; the feedforward's schedule, a stability check, is designed over the whole set).
DESIGN_SET = ('nominal', 'stiffness -10 %', 'stiffness +10 %', 'damping x0.5', 'damping x3',
              'soft, light damping, heavy casing')


def plant_set(dt_s, names=None):
    """[(name, CoupledPlant)] of the variants called ``names`` (default: all), in the set's order."""
    variants = plant_variants()
    if names is not None:
        unknown = set(names) - {v.name for v in variants}
        if unknown:
            raise ValueError(f'unknown plant variant(s) {sorted(unknown)}')
        variants = [v for v in variants if v.name in names]
    return [(v.name, v.plant(dt_s)) for v in variants]
