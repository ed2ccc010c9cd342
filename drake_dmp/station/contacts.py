"""Who touches whom in the station, by readable names, from the plant's ``ContactResults``.

Labels: a cube by its model instance (``cube_<name>``: every cube body is called ``cube``), the
table and other world-fixed geometry as ``world``, any other body by its name (Baxter's links,
e.g. ``left_lower_forearm``, ``l_gripper_l_finger_tip``).  Pairs are sorted tuples, so
``("cube_red", "l_gripper_l_finger_tip")`` is the one key of that contact.  Hydroelastic surfaces
and point pairs (the fallback for Baxter's links, the point-contact option) are both counted.
"""

from __future__ import annotations

import numpy as np


def body_label(plant, body) -> str:
    """Readable label of a body (see the module docstring)."""
    if body is None or body.index() == plant.world_body().index():
        return "world"
    if body.name() == "cube":
        return plant.GetModelInstanceName(body.model_instance())
    return body.name()


def contact_forces(plant, contact_results, inspector) -> dict[tuple[str, str], float]:
    """|force| [N] summed per touching pair of labels, now.

    ``contact_results`` is the plant's ``contact_results`` output value, ``inspector`` SceneGraph's
    model inspector (``scene_graph.model_inspector()`` or ``query_object.inspector()``).
    """
    def label_of(geometry_id):
        return body_label(plant, plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id)))

    forces: dict[tuple[str, str], float] = {}
    for i in range(contact_results.num_hydroelastic_contacts()):
        info = contact_results.hydroelastic_contact_info(i)
        key = tuple(sorted((label_of(info.contact_surface().id_M()), label_of(info.contact_surface().id_N()))))
        forces[key] = forces.get(key, 0.0) + float(np.linalg.norm(info.F_Ac_W().translational()))
    for i in range(contact_results.num_point_pair_contacts()):
        info = contact_results.point_pair_contact_info(i)
        key = tuple(sorted((body_label(plant, plant.get_body(info.bodyA_index())),
                            body_label(plant, plant.get_body(info.bodyB_index())))))
        forces[key] = forces.get(key, 0.0) + float(np.linalg.norm(info.contact_force()))
    return forces


def contact_pairs(plant, contact_results, inspector) -> set[tuple[str, str]]:
    """The sorted label pairs in contact now (the keys of :func:`contact_forces`)."""
    return set(contact_forces(plant, contact_results, inspector))
