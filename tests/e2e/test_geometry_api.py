"""Geometry behind the API: shapes validated on arrival, stored reoriented, mass properties filled
from the shape, against a real qstrrd."""

import pytest

import qstrr

BOX = ((1.0, 2.0, 0.0), (3.0, 3.0, 4.0))  # 2 x 1 x 4 m


def test_mass_properties_are_filled_from_the_shape(kb):
    e = kb.create_entity("Box", id="crate-1", shape=qstrr.box(*BOX), mass=24.0)
    a = e.attributes
    assert a.mass == 24.0
    assert a.center_of_mass == pytest.approx((2.0, 2.5, 2.0))
    # A solid box: I_xx = m (b^2 + c^2) / 12 with sides a, b, c along x, y, z.
    expected = [24 * (1 + 16) / 12, 0, 0, 0, 24 * (4 + 16) / 12, 0, 0, 0, 24 * (4 + 1) / 12]
    assert list(a.inertia) == pytest.approx(expected, abs=1e-9)
    assert kb.get_entity("crate-1").attributes == a


def test_given_attributes_are_kept(kb):
    e = kb.create_entity("Box", id="crate-2", shape=qstrr.box(*BOX), mass=24.0,
                         center_of_mass=(2.0, 2.5, 1.0))
    assert e.attributes.center_of_mass == (2.0, 2.5, 1.0)
    assert len(e.attributes.inertia) == 9  # still filled
    e = kb.create_entity("Box", id="crate-3", shape=qstrr.box(*BOX))
    assert e.attributes.center_of_mass is None and not e.attributes.inertia  # no mass, no fill


def test_an_inside_out_mesh_is_stored_reoriented(kb):
    vertices = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    outward = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    inward = [(a, c, b) for a, b, c in outward]
    e = kb.create_entity("Box", id="tet-1", shape=qstrr.mesh(vertices, inward))
    assert qstrr.triangles(e.shape) == outward
    assert qstrr.triangles(kb.get_entity("tet-1").shape) == outward


def test_an_invalid_shape_update_changes_nothing(kb):
    kb.create_entity("Box", id="crate-4", shape=qstrr.box(*BOX))
    vertices = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    open_mesh = qstrr.mesh(vertices, [(0, 2, 1), (0, 1, 3), (0, 3, 2)])
    with pytest.raises(qstrr.QstrrError) as info:
        kb.update_entity("crate-4", shape=open_mesh)
    assert "entity.shape.mesh: not closed" in str(info.value)
    assert kb.get_entity("crate-4").shape == qstrr.box(*BOX)
    assert len(list(kb.entity_history("crate-4"))) == 1
