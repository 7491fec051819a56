"""The contact tires calibrated to the parameter set's linear tire law (MuJoCo's solref per tire)."""

import mujoco

from .bump import BumpModel, exact_constraint_solver

PROBE_PENETRATION_M = 1e-2
PROBE_RATE_M_S = 1.0
PROBE_LIFT_M = 0.2            # the other wheel is held this far above the deck while one tire is probed


def calibrate_tires(bump: BumpModel) -> dict[str, tuple[float, float]]:
    """Direct solref (-k', -b') per contact tire whose force is k_a penetration + c_a rate [N].

    The contact force is linear in solref's stiffness and damping entries (the solver's
    a0 term cancels in differences), so two probes per tire each give the force per unit
    entry at the actual inverse mass and impedance of the contact (Newton's exact forces).
    The other wheel is lifted clear of the deck while one tire is probed.
    """
    with exact_constraint_solver(bump.model):
        return _probed_solrefs(bump)


def _probed_solrefs(bump: BumpModel) -> dict[str, tuple[float, float]]:
    m, d = bump.model, bump.data
    saved_qpos, saved_flags = d.qpos.copy(), m.opt.disableflags
    saved_stiffness = m.tendon_stiffness.copy()
    bump.set_contact(True)
    m.tendon_stiffness[list(bump.tendon.values())] = 0.0
    v = bump.params.vehicle
    targets = {"front": (v.front_tire_stiffness_N_m, v.front_tire_damping_N_s_m),
               "rear": (v.rear_tire_stiffness_N_m, v.rear_tire_damping_N_s_m)}
    solrefs = {}
    for tire in bump.contact_tires:
        pair = bump.pair[tire]
        d.qpos[:] = 0.0
        for other, joint in bump.wheel_z.items():
            d.qpos[joint] = -PROBE_PENETRATION_M if other == tire else PROBE_LIFT_M
        dof = m.joint(f"{tire}_wheel_z").dofadr[0]

        def force(stiffness, damping, rate):
            m.pair_solref[pair] = [-stiffness, -damping]
            d.qvel[:] = 0.0
            d.qvel[dof] = -rate
            mujoco.mj_forward(m, d)
            return bump.tire_forces_N()[tire]

        per_stiffness = (force(2.0, 0.0, 0.0) - force(1.0, 0.0, 0.0)) / PROBE_PENETRATION_M
        per_damping = (force(1.0, 2.0, PROBE_RATE_M_S) - force(1.0, 1.0, PROBE_RATE_M_S)) / PROBE_RATE_M_S
        stiffness, damping = targets[tire]
        solrefs[tire] = (float(-stiffness / per_stiffness), float(-damping / per_damping))
        m.pair_solref[pair] = solrefs[tire]
    m.tendon_stiffness[:] = saved_stiffness
    m.opt.disableflags = saved_flags
    d.qpos[:] = saved_qpos
    d.qvel[:] = 0.0
    return solrefs
